//! A report whose design loads but one stage fails at run time (issue 12: "a stage
//! that fails is shown in the report as failed, with its error, the command exits
//! non-zero, and the stages that succeeded stay"; "an existing folder is replaced
//! whole").
//!
//! The design: the thesis rig (run shortened to 0.1 s) with `[verify] region` outside
//! its workspace. The loader accepts it (four finite increasing bounds, the form it
//! checks); the verification stage fails when the region is cut with the rig's
//! workspace and nothing is left (verify/src/suite.rs `configuration_block`), as
//! `agon verify` on it does. The plant, simulation, workspace and reproduction
//! stages do not use the region and succeed. No hook in the binary: the real design
//! path.

use agon_tests::cli::{run_in, scratch, short_rig};
use agon_tests::report_check::{check_figures, img_tags};

#[test]
fn a_failed_stage_is_a_section_the_rest_stays_and_the_folder_is_replaced() {
    let work = scratch("report-failed-stage", "verify-region");
    let good = short_rig();
    let bad = format!("{good}\n[verify]\nregion = [0.5, 0.6, 0.5, 0.6]\n");
    std::fs::write(work.join("good.toml"), &good).unwrap();
    std::fs::write(work.join("bad.toml"), &bad).unwrap();
    let args = |design: &str| -> Vec<String> {
        ["report", "--design", design, "--out", "out"]
            .iter()
            .map(|s| (*s).to_string())
            .collect()
    };

    // The loader takes the design: `agon simulate` runs it (exit 0).
    let sim = run_in(
        &work,
        &[
            "simulate".into(),
            "bad.toml".into(),
            "--out".into(),
            "sim".into(),
        ],
        None,
    );
    assert_eq!(
        sim.status.code(),
        Some(0),
        "agon simulate bad.toml: {}",
        String::from_utf8_lossy(&sim.stderr)
    );

    // A folder agon wrote, with a file the new report will not have.
    let first = run_in(&work, &args("good.toml"), None);
    assert_eq!(
        first.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let out = work.join("out");
    std::fs::write(out.join("left-from-before.txt"), "old").unwrap();
    assert!(
        out.join("verification").is_dir(),
        "the good report has margin maps"
    );

    let run = run_in(&work, &args("bad.toml"), None);
    let (stdout, stderr) = (
        String::from_utf8_lossy(&run.stdout),
        String::from_utf8_lossy(&run.stderr),
    );
    assert_eq!(
        run.status.code(),
        Some(3),
        "stdout:\n{stdout}\nstderr:\n{stderr}"
    );
    assert!(stdout.contains("failed stages: verification"), "{stdout}");
    assert!(
        stderr.contains("agon: stage verification failed:"),
        "{stderr}"
    );

    // Replaced whole: the old file and the old margin maps are gone.
    assert!(!out.join("left-from-before.txt").exists());
    assert!(!out.join("verification").exists());

    // The failed section with its error, in both pages.
    let md = std::fs::read_to_string(out.join("index.md")).unwrap();
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    let error = "region";
    assert!(md.contains("\n## verification: failed\n"), "{md}");
    let failed_md = md.split("\n## verification: failed\n").nth(1).unwrap();
    assert!(
        failed_md.contains("The verification stage failed:") && failed_md.contains(error),
        "{failed_md}"
    );
    assert!(html.contains("verification: failed"), "index.html");
    assert!(
        html.contains("The verification stage failed:"),
        "index.html"
    );

    // The other stages' sections and figures stay.
    for heading in [
        "## Title",
        "## Plant",
        "## Design run",
        "## Wrench-feasible workspace",
    ] {
        assert!(
            md.contains(&format!("\n{heading}\n")),
            "index.md lacks {heading}"
        );
    }
    let srcs: Vec<String> = img_tags(&html)
        .unwrap()
        .into_iter()
        .map(|t| t.src)
        .collect();
    for fig in ["plant.png", "path.png", "torques.png", "workspace.png"] {
        assert!(
            srcs.iter().any(|s| s == fig),
            "index.html lacks {fig}: {srcs:?}"
        );
    }
    let figures = check_figures(&out).unwrap_or_else(|p| panic!("{}", p.join("\n")));
    assert!(figures.len() >= srcs.len());

    // run-info.json: that stage ok = false, every other true.
    let info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run-info.json")).unwrap()).unwrap();
    let stages = info["stages"].as_array().unwrap();
    let names: Vec<&str> = stages
        .iter()
        .map(|s| s["stage"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "plant",
            "synthesis",
            "simulation",
            "verification",
            "workspace",
            "reproduction"
        ]
    );
    for s in stages {
        let failed = s["stage"] == "verification";
        assert_eq!(s["ok"], serde_json::Value::Bool(!failed), "{s}");
    }
    let _ = std::fs::remove_dir_all(&work);
}
