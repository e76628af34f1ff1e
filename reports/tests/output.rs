//! Atomic output: write_atomic and the ReportDir stager.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::{Path, PathBuf};

use agon_reports::{write_atomic, Destination, LinePlot, ReportDir, ReportError, Series};

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("agon-reports-output")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn write_atomic_replaces_and_leaves_no_temp() {
    let dir = scratch("atomic");
    let f = dir.join("a.json");
    write_atomic(&f, b"old").unwrap();
    write_atomic(&f, b"new").unwrap();
    assert_eq!(std::fs::read(&f).unwrap(), b"new");
    assert_eq!(names(&dir), ["a.json"]);
    let err = write_atomic(dir.join("missing").join("b"), b"x").unwrap_err();
    assert!(matches!(err, ReportError::Io { .. }), "{err:?}");
    assert_eq!(names(&dir), ["a.json"]);
}

#[test]
fn commit_replaces_old_report() {
    let parent = scratch("commit");
    let out = parent.join("report");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("stale.txt"), "old run").unwrap();
    // The old report is agon's own (it has the marker), so no force is needed.
    std::fs::write(out.join("run-info.json"), r#"{"tool": "agon"}"#).unwrap();

    let dir = ReportDir::create(&Destination::new(&out, false).unwrap()).unwrap();
    assert!(dir.path().starts_with(&parent));
    assert_ne!(dir.path(), out.as_path());
    dir.write("summary.md", b"# new\n").unwrap();
    dir.write("data/gains.csv", b"a\r\n").unwrap();
    let plot = LinePlot::new("p")
        .series(Series::new("", vec![0.0, 1.0], vec![1.0, 0.0]))
        .size(120, 90);
    let png = dir
        .write_png_with("fig/p.png", |p| plot.write_png(p))
        .unwrap();
    assert!(png.starts_with(dir.path()));
    // Nothing is visible at the final path before commit.
    assert_eq!(names(&out), ["run-info.json", "stale.txt"]);
    let final_path = dir.commit().unwrap();

    assert_eq!(final_path, out);
    assert_eq!(names(&out), ["data", "fig", "run-info.json", "summary.md"]);
    assert_eq!(
        std::fs::read_to_string(out.join("summary.md")).unwrap(),
        "# new\n"
    );
    assert!(out.join("fig/p.png").is_file());
    // No staging or backup directories are left beside it.
    assert_eq!(names(&parent), ["report"]);
}

#[test]
fn commit_into_fresh_location_creates_parents() {
    let parent = scratch("fresh");
    let out = parent.join("a").join("b").join("report");
    let dir = ReportDir::create(&Destination::new(&out, false).unwrap()).unwrap();
    dir.write("x.txt", b"x").unwrap();
    dir.commit().unwrap();
    assert_eq!(std::fs::read(out.join("x.txt")).unwrap(), b"x");
    assert_eq!(names(&parent.join("a").join("b")), ["report"]);
}

#[test]
fn drop_without_commit_keeps_old_report_and_removes_staging() {
    let parent = scratch("drop");
    let out = parent.join("report");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("keep.txt"), "previous").unwrap();

    let result: Result<(), ReportError> = (|| {
        // A folder agon did not write: replaced only with force.
        let dir = ReportDir::create(&Destination::new(&out, true)?)?;
        dir.write("half.md", b"partial")?;
        // A failing step: the series is malformed.
        dir.write_png_with("bad.png", |p| {
            LinePlot::new("bad")
                .series(Series::new("s", vec![0.0], vec![]))
                .write_png(p)
        })?;
        dir.commit()?;
        Ok(())
    })();
    assert!(
        matches!(result, Err(ReportError::DimensionMismatch { .. })),
        "{result:?}"
    );
    assert_eq!(names(&parent), ["report"]);
    assert_eq!(names(&out), ["keep.txt"]);
    assert_eq!(
        std::fs::read_to_string(out.join("keep.txt")).unwrap(),
        "previous"
    );
}

#[test]
fn file_names_must_stay_inside_the_report() {
    let parent = scratch("names");
    let dir = ReportDir::create(&Destination::new(parent.join("report"), false).unwrap()).unwrap();
    for bad in ["", "../escape.txt", "/abs.txt", "a/../../b"] {
        let err = dir.write(bad, b"x").unwrap_err();
        assert!(
            matches!(err, ReportError::InvalidInput { .. }),
            "{bad:?}: {err:?}"
        );
    }
    drop(dir);
    assert!(names(&parent).is_empty());
}
