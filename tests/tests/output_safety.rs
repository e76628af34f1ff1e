//! Output safety that a table row cannot express (issue 7, "Data loss" and
//! "Exit codes and messages"): a signal during the write phase leaves no staging
//! folder, a SIGKILLed run's staging folder is removed by the next run, and a failed
//! standard output is named as such.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use agon_tests::cli::{agon_bin, run_in, scratch};

/// Hidden staging names beside `out` (`.r.tmp-PID-N`).
fn staging(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(".r.tmp-") || n.starts_with(".r.old-"))
        .collect()
}

/// Starts `agon report --out r` in `dir`, waits until its staging folder exists,
/// sends `signal` and returns the exit status, or None if the run ended before its
/// write phase could be caught.
fn signal_during_write(dir: &Path, signal: &str) -> Option<std::process::ExitStatus> {
    let mut child = Command::new(agon_bin())
        .args(["report", "--out", "r"])
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(300) {
        if child.try_wait().unwrap().is_some() {
            let _ = child.wait();
            return None;
        }
        if !staging(dir).is_empty() {
            let ok = Command::new("kill")
                .args([signal, &child.id().to_string()])
                .status()
                .unwrap()
                .success();
            assert!(ok, "kill {signal}");
            return Some(child.wait().unwrap());
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    let _ = child.kill();
    let _ = child.wait();
    panic!("report did not reach its write phase in 300 s");
}

#[test]
fn sigterm_during_the_write_phase_removes_the_staging_folder() {
    for attempt in 0..3 {
        let dir = scratch("sigterm", &attempt.to_string());
        let Some(status) = signal_during_write(&dir, "-TERM") else {
            continue;
        };
        // 128 + SIGTERM (15), as a shell reports a process killed by it.
        assert_eq!(status.code(), Some(143), "{status:?}");
        assert!(staging(&dir).is_empty(), "{:?}", staging(&dir));
        assert!(!dir.join("r").exists(), "no partial report");
        return;
    }
    panic!("three runs finished before their write phase could be interrupted");
}

#[test]
fn a_killed_runs_staging_folder_is_removed_by_the_next_run() {
    for attempt in 0..3 {
        let dir = scratch("sigkill", &attempt.to_string());
        if signal_during_write(&dir, "-KILL").is_none() {
            continue;
        }
        assert!(!staging(&dir).is_empty(), "SIGKILL cannot be handled");
        let out = run_in(
            &dir,
            &["workspace".into(), "--out".into(), "r".into()],
            None,
        );
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(staging(&dir).is_empty(), "{:?}", staging(&dir));
        return;
    }
    panic!("three runs finished before their write phase could be interrupted");
}

#[test]
fn a_full_standard_output_is_named_as_such() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        return; // not Linux
    };
    let out = Command::new(agon_bin())
        .args(["gains", "pd", "--wn", "10", "--zeta", "0.7"])
        .stdout(full)
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.starts_with("agon: error: standard output"), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
}
