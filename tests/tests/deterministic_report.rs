//! `agon report` is deterministic (issue 12): two runs of one design write
//! byte-identical tables (CSV, JSON) and figures (PNG); only the title block's date and
//! stage-time lines and `run-info.json` may differ. Also checks the title block's
//! fields and that every table of the index has its CSV and JSON file.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use agon_tests::cli::{run_in, scratch};

/// The title block's lines that depend on the clock (cli/src/commands/report.rs's
/// `DATE_PREFIX` and `TIMES_PREFIX`).
const CLOCK_LINES: [&str; 2] = ["Date (UTC): ", "Stage wall times: "];

/// Every file under `root`, by its path relative to `root`.
fn files(root: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<String, Vec<u8>>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                let rel = p.strip_prefix(root).unwrap().to_string_lossy().into_owned();
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(root, root, &mut out);
    out
}

/// `text` without the lines that hold the date or the stage times.
fn without_clock(text: &[u8]) -> String {
    String::from_utf8_lossy(text)
        .lines()
        .filter(|l| !CLOCK_LINES.iter().any(|c| l.contains(c)))
        .collect::<Vec<_>>()
        .join("\n")
}

fn report(cwd: &Path, design: &Path, out: &str) -> PathBuf {
    let run = run_in(
        cwd,
        &[
            "report".into(),
            "--design".into(),
            design.display().to_string(),
            "--out".into(),
            out.into(),
        ],
        None,
    );
    assert_eq!(
        run.status.code(),
        Some(0),
        "agon report: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    cwd.join(out)
}

#[test]
fn two_reports_of_one_design_are_byte_identical_but_for_the_clock() {
    // y13-step: a 0.5 s stiff-rig run with a workspace map, the shortest shipped
    // design that runs every stage of the stiff plan.
    let design = Path::new(env!("CARGO_MANIFEST_DIR")).join("../designs/y13-step.toml");
    let cwd = scratch("determinism", "y13-step");
    let (a, b) = (report(&cwd, &design, "a"), report(&cwd, &design, "b"));
    let (fa, fb) = (files(&a), files(&b));
    assert_eq!(
        fa.keys().collect::<Vec<_>>(),
        fb.keys().collect::<Vec<_>>(),
        "the two runs wrote different files"
    );
    for (name, bytes) in &fa {
        if name == "run-info.json" {
            continue;
        }
        if name.starts_with("index.") {
            assert_eq!(
                without_clock(bytes),
                without_clock(&fb[name]),
                "{name} differs outside the title block's date and timing lines"
            );
        } else {
            assert!(bytes == &fb[name], "{name} differs between two runs");
        }
    }
    for kind in ["png", "csv", "json"] {
        assert!(
            fa.keys().any(|n| n.ends_with(kind) && n != "run-info.json"),
            "no .{kind} file was compared"
        );
    }

    // The title block and run-info.json: the design, its digest, version, seed, times.
    let md = String::from_utf8_lossy(&fa["index.md"]).into_owned();
    let title = md.split("\n## ").nth(1).unwrap_or_default();
    assert!(
        title.starts_with("Title"),
        "the first section is the title block"
    );
    for line in [
        format!("Design file: {}", design.display()),
        "Toolkit: agon ".into(),
        // y13-step.toml's [verify] gives no seed: the verify default, 1.
        "Seed of the samplers: 1".into(),
    ] {
        assert!(
            title.contains(&line),
            "title block lacks {line:?}:\n{title}"
        );
    }
    let info: serde_json::Value = serde_json::from_slice(&fa["run-info.json"]).unwrap();
    for key in ["tool", "version", "written_utc"] {
        assert!(info[key].is_string(), "run-info.json lacks {key}");
    }
    let digest = info["design_sha256"].as_str().unwrap();
    assert!(
        digest.len() == 64 && digest.bytes().all(|c| c.is_ascii_hexdigit()),
        "{digest}"
    );
    assert!(
        title.contains(digest),
        "the title block gives the digest of run-info.json"
    );
    let info_b: serde_json::Value = serde_json::from_slice(&fb["run-info.json"]).unwrap();
    assert_eq!(info_b["design_sha256"], info["design_sha256"]);
    let stages: Vec<&str> = info["stages"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            assert!(s["wall_time_s"].as_f64().is_some_and(|t| t >= 0.0));
            assert_eq!(s["ok"], true);
            s["stage"].as_str().unwrap()
        })
        .collect();
    assert_eq!(
        stages,
        [
            "plant",
            "synthesis",
            "simulation",
            "verification",
            "workspace",
            "reproduction"
        ]
    );

    // Every table of the index has its CSV and JSON file, and the index names them.
    let tables: Vec<&String> = fa.keys().filter(|n| n.starts_with("tables/")).collect();
    let bold_titles = md.lines().filter(|l| l.starts_with("**")).count();
    assert_eq!(tables.len(), 2 * bold_titles, "{tables:?}");
    for t in tables {
        assert!(md.contains(t.as_str()), "index.md does not name {t}");
        if t.ends_with(".json") {
            let rows: serde_json::Value = serde_json::from_slice(&fa[t]).unwrap();
            assert!(
                rows.as_array().is_some_and(|r| !r.is_empty()),
                "{t} is not a non-empty array of rows"
            );
        }
    }
}
