//! Tests of the output module: what a destination refuses, staging and its removal,
//! error paths and timestamps.

use std::path::PathBuf;

use super::destination::is_agon_folder;
use super::names::alive;
use super::registry::active;
use super::report_dir::utc_timestamp;
use super::*;
use crate::error::ReportError;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("agon-output-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn a_file_is_never_replaced_even_with_force() {
    let d = scratch("file");
    let f = d.join("notes.txt");
    std::fs::write(&f, b"x").unwrap();
    for force in [false, true] {
        let e = Destination::new(&f, force).unwrap_err();
        assert!(e.to_string().contains("is a file"), "{e}");
    }
    assert_eq!(std::fs::read(&f).unwrap(), b"x");
}

#[test]
fn a_device_is_never_replaced() {
    let e = Destination::new("/dev/null", true).unwrap_err();
    assert!(e.to_string().contains("not a folder"), "{e}");
}

#[test]
fn a_foreign_folder_needs_force_and_an_agon_folder_does_not() {
    let d = scratch("foreign");
    let thesis = d.join("thesis");
    std::fs::create_dir_all(&thesis).unwrap();
    std::fs::write(thesis.join("ch1.tex"), b"x").unwrap();
    let e = Destination::new(&thesis, false).unwrap_err();
    assert!(e.to_string().contains("--force"), "{e}");
    assert!(thesis.join("ch1.tex").exists());
    // Forced: replaced whole, and now carries the marker.
    let dir = ReportDir::create(&Destination::new(&thesis, true).unwrap()).unwrap();
    dir.write("a.txt", b"a").unwrap();
    dir.commit().unwrap();
    assert!(!thesis.join("ch1.tex").exists());
    assert!(is_agon_folder(&thesis));
    assert!(Destination::new(&thesis, false).is_ok());
}

#[test]
fn an_empty_folder_may_be_used() {
    let d = scratch("empty");
    let e = d.join("out");
    std::fs::create_dir_all(&e).unwrap();
    assert!(Destination::new(&e, false).is_ok());
}

#[test]
fn a_path_that_became_a_file_is_refused_at_commit() {
    let d = scratch("race");
    let out = d.join("r");
    let dir = ReportDir::create(&Destination::new(&out, false).unwrap()).unwrap();
    std::fs::write(&out, b"precious").unwrap();
    assert!(dir.commit().is_err());
    assert_eq!(std::fs::read(&out).unwrap(), b"precious");
    let left: Vec<_> = std::fs::read_dir(&d).unwrap().flatten().collect();
    assert_eq!(left.len(), 1, "staging folder removed");
}

#[test]
fn stale_staging_of_dead_runs_is_removed() {
    let d = scratch("stale");
    let out = d.join("r");
    // pid 0 is never a user process; u32::MAX - 1 is above Linux's pid_max.
    let dead = d.join(format!(".r.tmp-{}-0", u32::MAX - 1));
    std::fs::create_dir_all(dead.join("sub")).unwrap();
    let dead_old = d.join(format!(".r.old-{}-3", u32::MAX - 1));
    std::fs::create_dir_all(&dead_old).unwrap();
    let foreign = d.join(".r.tmp-notes");
    std::fs::write(&foreign, b"x").unwrap();
    let dir = ReportDir::create(&Destination::new(&out, false).unwrap()).unwrap();
    dir.commit().unwrap();
    if alive(1) == Some(true) {
        assert!(!dead.exists());
        assert!(!dead_old.exists());
    }
    assert!(foreign.exists(), "a name agon did not make is left alone");
}

#[test]
fn errors_name_the_users_path_once() {
    let d = scratch("names");
    let out = d.join("r");
    let dir = ReportDir::create(&Destination::new(&out, false).unwrap()).unwrap();
    let e = dir
        .write_png_with("x.png", |p| {
            Err(ReportError::io(p, std::io::Error::from_raw_os_error(1)))
        })
        .unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains(&out.join("x.png").display().to_string()),
        "{text}"
    );
    assert!(!text.contains(".tmp-"), "{text}");
    assert!(!text.contains("os error"), "{text}");
}

#[test]
fn abandoning_removes_registered_staging() {
    // Only the registry is exercised here: abandon_staging keeps the lock and
    // would block every later test in this process.
    let d = scratch("abandon");
    let out = d.join("r");
    let dir = ReportDir::create(&Destination::new(&out, false).unwrap()).unwrap();
    assert!(active().contains(&dir.path().to_path_buf()));
    let staging = dir.path().to_path_buf();
    drop(dir);
    assert!(!active().contains(&staging));
    assert!(!staging.exists());
}

#[test]
fn timestamps_are_utc_civil_dates() {
    // 2026-12-16T15:08:39Z is 1797433719 s after the epoch (`date -u -d @1797433719`).
    assert_eq!(utc_timestamp(0), "1970-01-01T00:00:00Z");
    assert_eq!(utc_timestamp(951_782_400), "2000-02-29T00:00:00Z");
    assert_eq!(utc_timestamp(1_797_433_719), "2026-12-16T15:08:39Z");
}
