//! Bad-input cases: where results are written (`--out`, `--force`, staging folders).
//! agon replaces only a folder it wrote itself (it holds `run-info.json`), an empty
//! folder, or nothing; a file or device is never replaced, a foreign folder only with
//! `--force` (issue 7, "Data loss").

use agon_tests::cli::{short_rig, Case};

/// A report folder as agon leaves it: its marker.
const MARKER: &str = r#"{"tool": "agon", "version": "0.1.0"}"#;

/// The table.
pub fn cases() -> Vec<Case> {
    // A pid above Linux's pid_max (4194304): never alive.
    let dead = ".w.tmp-4294967294-0";
    let dead_old = ".w.old-4294967294-7";
    vec![
        Case::new(
            "workspace-out-is-a-file",
            "workspace --out {dir}/notes.txt",
            2,
        )
        .file("notes.txt", "x\n")
        .says("notes.txt: is a file")
        .says("never replaces"),
        Case::new(
            "workspace-out-is-a-file-even-with-force",
            "workspace --force --out {dir}/notes.txt",
            2,
        )
        .file("notes.txt", "x\n")
        .says("is a file"),
        Case::new(
            "report-out-is-the-design-file",
            "report --design {dir}/victim.toml --out {dir}/victim.toml",
            2,
        )
        .file("victim.toml", short_rig())
        .says("victim.toml: is a file"),
        Case::new(
            "report-out-is-a-file-with-force",
            "report --force --out {dir}/notes.txt",
            2,
        )
        .file("notes.txt", "x\n")
        .says("is a file"),
        Case::new("workspace-out-is-a-device", "workspace --out /dev/null", 2)
            .says("/dev/null: is not a folder"),
        Case::new(
            "workspace-out-is-a-device-with-force",
            "workspace --force --out /dev/null",
            2,
        )
        .says("never replaces it"),
        Case::new("report-out-is-a-device", "report --out /dev/zero", 2).says("/dev/zero"),
        Case::new(
            "workspace-out-foreign-folder",
            "workspace --out {dir}/thesis",
            2,
        )
        .file("thesis/ch1.tex", "\\chapter{One}\n")
        .says("did not write")
        .says("--force"),
        Case::new("report-out-foreign-folder", "report --out {dir}/thesis", 2)
            .file("thesis/ch1.tex", "\\chapter{One}\n")
            .says("thesis: is a folder that agon did not write"),
        Case::new("workspace-out-foreign-marker", "workspace --out {dir}/w", 2)
            .file("w/run-info.json", r#"{"tool": "other"}"#)
            .says("did not write"),
        Case::new("workspace-out-broken-marker", "workspace --out {dir}/w", 2)
            .file("w/run-info.json", "{not json")
            .says("did not write"),
        Case::new(
            "workspace-out-foreign-folder-forced",
            "workspace --force --out {dir}/thesis",
            0,
        )
        .file("thesis/ch1.tex", "x")
        .leaves_no("thesis/ch1.tex")
        .leaves("thesis/run-info.json")
        .leaves("thesis/workspace.csv"),
        Case::new(
            "workspace-out-agon-folder-replaced",
            "workspace --out {dir}/w",
            0,
        )
        .file("w/run-info.json", MARKER)
        .file("w/old.csv", "stale")
        .leaves_no("w/old.csv")
        .leaves("w/workspace.png"),
        Case::new(
            "workspace-out-dotfile-folder-forced",
            "workspace --out {dir}/empty",
            0,
        )
        .file("empty/.keep", "")
        .leaves("empty/workspace.csv")
        .leaves_no("empty/.keep")
        .arg("--force"),
        Case::new("workspace-out-new-nested", "workspace --out {dir}/a/b/w", 0)
            .leaves("a/b/w/run-info.json"),
        Case::new("workspace-out-dot", "workspace --out .", 2).says("not a folder name"),
        Case::new("workspace-out-dotdot", "workspace --out {dir}/..", 2).says("not a folder name"),
        Case::new("workspace-out-root", "workspace --out /", 2).says("not a folder name"),
        Case::new(
            "workspace-out-under-a-file",
            "workspace --out {dir}/notes.txt/w",
            2,
        )
        .file("notes.txt", "x")
        .says("notes.txt")
        .never("os error")
        .never(".tmp-"),
        Case::new(
            "workspace-stale-staging-removed",
            "workspace --out {dir}/w",
            0,
        )
        .file(&format!("{dead}/workspace.csv"), "half")
        .file(&format!("{dead_old}/index.md"), "old")
        .file(".w.tmp-notes", "not agon's")
        .leaves_no(dead)
        .leaves_no(dead_old)
        .leaves(".w.tmp-notes")
        .leaves("w/index.html"),
        Case::new(
            "report-bad-design-leaves-no-output",
            "report --design {dir}/d.toml --out {dir}/r",
            2,
        )
        .file("d.toml", short_rig().replace("mass = 0.01", "mass = -0.01"))
        .says("plant.mass")
        .leaves_no("r"),
        Case::new(
            "report-bad-design-keeps-old-report",
            "report --design {dir}/d.toml --out {dir}/r",
            2,
        )
        .file(
            "d.toml",
            short_rig().replace("mass = 0.01", "mass = \"heavy\""),
        )
        .file("r/run-info.json", MARKER)
        .file("r/index.md", "previous report")
        .leaves("r/index.md"),
        Case::new(
            "report-missing-design-leaves-no-output",
            "report --design {dir}/none.toml --out {dir}/r",
            2,
        )
        .says("none.toml")
        .leaves_no("r"),
        Case::new(
            "workspace-refused-before-any-work",
            "workspace --design {dir}/d.toml --out {dir}/notes.txt",
            2,
        )
        .file("d.toml", "this is not toml = = =")
        .file("notes.txt", "x")
        .says("--out"),
        Case::new(
            "workspace-force-is-a-flag",
            "workspace --force=yes --out {dir}/w",
            2,
        )
        .says("--force")
        .leaves_no("w"),
    ]
}
