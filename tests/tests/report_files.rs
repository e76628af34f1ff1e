//! The report folder as a reviewer receives it (issue 12's acceptance): every figure
//! that `index.html` references exists, is a valid PNG of the size its `<img>` states
//! and is not blank; `index.md` shows the same figures; every table (CSV, JSON)
//! parses; and the tables hold the numbers the library computes for the same design.
//!
//! The real `agon` binary writes the folder (the README's `agon report`); the test
//! recomputes the runs with the library (`agon_verify::review` for the stiff default
//! design, `agon_design::simulate` for a decentralized one) and compares.
//!
//! Numbers: the CSVs are written in Rust's shortest round-trip form and read back with
//! `str::parse::<f64>` (correctly rounded), so their values must be *equal* to the
//! library's. `summary.json` goes through serde_json, whose default float parser is
//! not guaranteed correctly rounded (its `float_roundtrip` feature is off), so JSON
//! numbers are compared within 4 ulp.

use std::path::{Path, PathBuf};

use agon_tests::report_check::{
    check_figures, check_tables, copy_dir, img_tags, md_images, percent_decode, read_json,
    run_report, table_file, workspace_file, CheckedFigure, Csv,
};
use serde_json::Value;

/// `agon report args...` in a fresh folder (exit 0); returns the report folder.
fn report(name: &str, extra: &[&str]) -> PathBuf {
    run_report("report-files", name, extra, &[0])
}

/// The folder-level checks every report must pass, whatever its design.
fn check_folder(dir: &Path) -> usize {
    let figures = check_figures(dir)
        .unwrap_or_else(|p| panic!("figures of {}:\n  {}", dir.display(), p.join("\n  ")));
    let range = |v: &dyn Fn(&CheckedFigure) -> f64| {
        let it = figures.iter().map(v);
        let lo = it.clone().fold(f64::INFINITY, f64::min);
        (lo, it.fold(0.0, f64::max))
    };
    let (var, ink) = (range(&|c| c.variance), range(&|c| 100.0 * c.ink));
    println!(
        "{}: {} figures, luma variance {:.0} to {:.0}, ink {:.1} % to {:.1} %",
        dir.display(),
        figures.len(),
        var.0,
        var.1,
        ink.0,
        ink.1
    );
    let (csv, json) = check_tables(dir)
        .unwrap_or_else(|p| panic!("tables of {}:\n  {}", dir.display(), p.join("\n  ")));
    assert!(csv >= 1 && json >= 1, "{csv} CSV and {json} JSON files");
    // index.md shows the same figures, in the same order, with the same paths.
    let md = std::fs::read_to_string(dir.join("index.md")).unwrap();
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    let html_srcs: Vec<String> = img_tags(&html)
        .unwrap()
        .into_iter()
        .map(|t| t.src)
        .collect();
    assert_eq!(md_images(&md), html_srcs, "index.md and index.html figures");
    figures.len()
}

/// `a` and `b` within 4 units in the last place of the larger.
fn close(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 4.0 * f64::EPSILON * a.abs().max(b.abs())
}

/// `got` (read from summary.json) against `want` (the library's value, serialized
/// by the same serde_json): equal, numbers within [`close`], in every nested place.
fn same_json(path: &str, got: &Value, want: &Value, problems: &mut Vec<String>) {
    match (got, want) {
        (Value::Number(g), Value::Number(w)) => {
            let (g, w) = (g.as_f64().unwrap(), w.as_f64().unwrap());
            if !close(g, w) {
                problems.push(format!("{path}: report {g:e}, library {w:e}"));
            }
        }
        (Value::Array(g), Value::Array(w)) if g.len() == w.len() => {
            for (i, (g, w)) in g.iter().zip(w).enumerate() {
                same_json(&format!("{path}[{i}]"), g, w, problems);
            }
        }
        (Value::Object(g), Value::Object(w)) => {
            for (k, w) in w {
                match g.get(k) {
                    Some(g) => same_json(&format!("{path}.{k}"), g, w, problems),
                    None => problems.push(format!("{path}.{k}: missing from the report")),
                }
            }
        }
        (g, w) if g == w => {}
        (g, w) => problems.push(format!("{path}: report {g}, library {w}")),
    }
}

/// CSV column `name` equals `want` exactly (both NaN counts as equal).
fn same_column(csv: &Csv, file: &str, name: &str, want: &[f64], problems: &mut Vec<String>) {
    let got = match csv.numbers(name) {
        Ok(v) => v,
        Err(e) => return problems.push(format!("{file}: {e}")),
    };
    if got.len() != want.len() {
        return problems.push(format!(
            "{file}: {} rows, the library's run has {}",
            got.len(),
            want.len()
        ));
    }
    if let Some(i) =
        (0..got.len()).find(|&i| !(got[i] == want[i] || (got[i].is_nan() && want[i].is_nan())))
    {
        problems.push(format!(
            "{file}, column {name}, row {}: {:e}, the library's {:e}",
            i + 1,
            got[i],
            want[i]
        ));
    }
}

#[test]
fn the_default_report_is_complete_and_holds_the_librarys_numbers() {
    let dir = report("default", &[]);
    let figures = check_folder(&dir);
    // Five figures per scenario (path, radial error, torques, tensions, voltages) for
    // the design run and the step from the centre, and the workspace map: today's
    // report; more sections may add figures, none may go.
    assert!(figures >= 11, "{figures} figures");
    the_checks_catch_a_broken_copy_of(&dir);

    let design = agon_design::Design::thesis_rig().unwrap();
    let review = agon_verify::review(&design.setup).unwrap();
    let summary = read_json(&table_file(&dir, "summary.json")).unwrap();
    let mut problems = Vec::new();
    let scenarios: Vec<&agon_verify::Scenario> =
        std::iter::once(&review.main).chain(&review.extra).collect();
    let written = summary["scenarios"].as_array().cloned().unwrap_or_default();
    assert_eq!(written.len(), scenarios.len(), "scenarios in summary.json");
    for (sc, got) in scenarios.iter().zip(&written) {
        let at = format!("scenarios[{:?}]", sc.slug);
        // The figures of merit and every property's verdict, worst value and where.
        let want_summary = serde_json::to_value(&sc.check.summary).unwrap();
        same_json(
            &format!("{at}.summary"),
            &got["summary"],
            &want_summary,
            &mut problems,
        );
        let want_props = serde_json::to_value(&sc.check.properties).unwrap();
        same_json(
            &format!("{at}.properties"),
            &got["properties"],
            &want_props,
            &mut problems,
        );
        assert_eq!(got["all_properties_hold"], Value::Bool(sc.check.all_hold()));

        // The samples table: one row per output sample, columns equal to the run's.
        let file = if sc.slug.is_empty() {
            "samples.csv".to_string()
        } else {
            format!("{}-samples.csv", sc.slug)
        };
        let csv = Csv::read(&table_file(&dir, &file)).unwrap();
        assert_eq!(csv.rows.len(), sc.run.samples.len(), "{file} rows");
        assert_eq!(csv.rows.len(), sc.check.summary.samples, "{file} rows");
        let s = &sc.run.samples;
        let col = |f: &dyn Fn(&agon_verify::LoopSample) -> f64| s.iter().map(f).collect::<Vec<_>>();
        same_column(&csv, &file, "t", &col(&|p| p.t), &mut problems);
        same_column(&csv, &file, "x", &col(&|p| p.q[0]), &mut problems);
        same_column(&csv, &file, "y", &col(&|p| p.q[1]), &mut problems);
        same_column(
            &csv,
            &file,
            "radial_error",
            &col(&|p| p.radial_error),
            &mut problems,
        );
        for i in 0..s[0].torques.len() {
            let k = i + 1;
            same_column(
                &csv,
                &file,
                &format!("torque_{k}"),
                &col(&|p| p.torques[i]),
                &mut problems,
            );
            same_column(
                &csv,
                &file,
                &format!("tension_{k}"),
                &col(&|p| p.tensions[i]),
                &mut problems,
            );
            same_column(
                &csv,
                &file,
                &format!("voltage_{k}"),
                &col(&|p| p.voltages[i]),
                &mut problems,
            );
        }
        // And the CSV agrees with the summary it sits beside.
        if let Ok(r) = csv.numbers("radial_error") {
            let max = r.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            if !close(max, sc.check.summary.max_radial_error) {
                problems.push(format!(
                    "{file}: max |radial_error| {max:e}, summary {:e}",
                    sc.check.summary.max_radial_error
                ));
            }
        }
    }
    // The paper-vs-ours rows.
    let want_rows = serde_json::to_value(&review.comparisons).unwrap();
    same_json(
        "paper_vs_ours",
        &summary["paper_vs_ours"],
        &want_rows,
        &mut problems,
    );
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    // Kept for inspection when a check fails.
    let _ = std::fs::remove_dir_all(dir.parent().unwrap());
}

#[test]
fn a_decentralized_report_is_complete_and_holds_the_librarys_numbers() {
    // Y8, decentralized control on the stiff rig with per-motor observers (3 s, 3 000
    // samples): a plan other than the stiff one, written by the simulation page.
    let path = workspace_file("designs/y8-decentralized.toml");
    let path_s = path.to_str().unwrap();
    let dir = report("decentralized", &["--design", path_s]);
    let figures = check_folder(&dir);
    assert!(figures >= 1);

    let design = agon_design::Design::from_file(&path).unwrap();
    let sim = agon_design::simulate(&design).unwrap();
    let mut problems = Vec::new();
    let summary = read_json(&table_file(&dir, "summary.json")).unwrap();
    same_json(
        "summary",
        &summary,
        &Value::Object(sim.summary.clone()),
        &mut problems,
    );

    let file = "timeseries.csv";
    let csv = Csv::read(&table_file(&dir, file)).unwrap();
    assert_eq!(csv.header, sim.timeseries.columns(), "{file} columns");
    assert_eq!(csv.rows.len(), sim.timeseries.rows().len(), "{file} rows");
    for name in sim.timeseries.columns() {
        let want = sim.timeseries.column(name).unwrap();
        same_column(&csv, file, name, &want, &mut problems);
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    // Kept for inspection when a check fails.
    let _ = std::fs::remove_dir_all(dir.parent().unwrap());
}

/// The checks are not vacuous: on a copy of a good report with one figure missing,
/// one truncated, one blank (white, of its size), one size attribute wrong and one
/// CSV row cut short, each problem is reported.
fn the_checks_catch_a_broken_copy_of(good: &Path) {
    let bad = good.with_file_name("broken-copy");
    let _ = std::fs::remove_dir_all(&bad);
    copy_dir(good, &bad);
    let html = std::fs::read_to_string(bad.join("index.html")).unwrap();
    let tags = img_tags(&html).unwrap();
    assert!(tags.len() >= 4);
    let file = |k: usize| bad.join(percent_decode(&tags[k].src));
    std::fs::remove_file(file(0)).unwrap();
    let bytes = std::fs::read(file(1)).unwrap();
    std::fs::write(file(1), &bytes[..bytes.len() / 2]).unwrap();
    let (w, h) = (tags[2].width.unwrap(), tags[2].height.unwrap());
    let mut white = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut white, w, h);
        enc.set_color(png::ColorType::Rgb);
        let mut wr = enc.write_header().unwrap();
        wr.write_image_data(&vec![255; (w * h * 3) as usize])
            .unwrap();
    }
    std::fs::write(file(2), white).unwrap();
    let tag3 = format!(
        "src=\"{}\" width=\"{}\"",
        tags[3].src,
        tags[3].width.unwrap()
    );
    let wrong = html.replacen(&tag3, &format!("src=\"{}\" width=\"7\"", tags[3].src), 1);
    assert_ne!(wrong, html);
    std::fs::write(bad.join("index.html"), wrong).unwrap();
    let problems = check_figures(&bad).unwrap_err().join("\n");
    for (k, what) in [
        (0, "No such file"),
        (1, "not a valid PNG"),
        (2, "blank"),
        (3, "states width"),
    ] {
        let line = problems
            .lines()
            .find(|l| l.contains(&format!("{:?}", tags[k].src)))
            .unwrap_or_else(|| panic!("no problem reported for {}:\n{problems}", tags[k].src));
        assert!(line.contains(what), "{line}");
    }
    let csv = table_file(&bad, "samples.csv");
    let mut text = std::fs::read_to_string(&csv).unwrap();
    text.push_str("1,2\r\n");
    std::fs::write(&csv, text).unwrap();
    let problems = check_tables(&bad).unwrap_err().join("\n");
    assert!(
        problems.contains("samples.csv") && problems.contains("fields"),
        "{problems}"
    );
    std::fs::remove_dir_all(&bad).unwrap();
}
