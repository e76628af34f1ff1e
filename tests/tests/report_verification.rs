//! `agon report`'s verification section (issue 12): its verdict table is what
//! `agon_design::verify` returns for the design's own `[verify]` options (the options
//! `agon verify DESIGN` runs with no flag), row for row: property, allocation, mode,
//! baseline flag, status, samples and worst value; every margin map it names is a
//! figure of the page that exists and is not blank; every failing property has its
//! counterexample table with the library's worst value.
//!
//! Numbers: the CSV is written in Rust's shortest round-trip form and read back with
//! `str::parse::<f64>` (correctly rounded), so its worst values must *equal* the
//! library's; the JSON goes through serde_json (not guaranteed correctly rounded), so
//! there within 4 ulp. The library is run without maps: a margin map is computed after
//! each verdict and does not change it (verify/src/suite.rs, `SuiteOptions::check`).

use std::path::{Path, PathBuf};

use agon_tests::report_check::{
    check_figures, img_tags, read_json, run_report, table_file, workspace_file, Csv,
};
use serde_json::Value;

/// `agon report args...` in a fresh folder (exit 0); returns the report folder.
fn report(name: &str, extra: &[&str]) -> PathBuf {
    run_report("report-verification", name, extra, &[0])
}

/// `a` and `b` within 4 units in the last place of the larger (both NaN: equal).
fn close(a: f64, b: f64) -> bool {
    a == b
        || (a.is_nan() && b.is_nan())
        || (a - b).abs() <= 4.0 * f64::EPSILON * a.abs().max(b.abs())
}

fn detail(r: &agon_verify::PropertyReport, k: &str) -> String {
    match r.details.get(k) {
        Some(Value::String(v)) => v.clone(),
        _ => String::new(),
    }
}

/// Checks the verification section of `dir` against the library's verdicts for
/// `design`; returns the number of margin maps.
fn check_verification(dir: &Path, design: &agon_design::Design) -> usize {
    let want = agon_design::verify(
        design,
        Some(&design.workspace.wrench),
        &design.verify.suite_options(),
    )
    .unwrap();
    assert!(!want.is_empty());
    let csv_path = table_file(dir, "verification-verdicts.csv");
    let csv = Csv::read(&csv_path).unwrap();
    assert_eq!(
        csv.header,
        agon_reports::VERDICT_COLUMNS,
        "{}",
        csv_path.display()
    );
    assert_eq!(csv.rows.len(), want.len(), "verdict rows");
    let json = read_json(&table_file(dir, "verification-verdicts.json")).unwrap();
    let json = json.as_array().cloned().unwrap();
    assert_eq!(json.len(), want.len(), "verdict objects");
    let col = |name: &str| csv.header.iter().position(|h| h == name).unwrap();
    let worst = csv.numbers("worst_value").unwrap();
    let samples = csv.numbers("samples").unwrap();

    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    let srcs: Vec<String> = img_tags(&html)
        .unwrap()
        .into_iter()
        .map(|t| t.src)
        .collect();
    let mut problems = Vec::new();
    let mut maps = 0;
    for (k, r) in want.iter().enumerate() {
        let row = &csv.rows[k];
        let at = format!("row {} ({})", k + 1, r.property);
        let base = if agon_reports::is_baseline(r) {
            "yes"
        } else {
            "no"
        };
        let texts = [
            ("property", r.property.clone()),
            ("allocation", detail(r, "allocation")),
            ("mode", detail(r, "mode")),
            ("baseline", base.to_string()),
            ("status", r.status.key().to_string()),
        ];
        for (name, v) in &texts {
            if &row[col(name)] != v {
                problems.push(format!(
                    "CSV {at}: {name} {:?}, library {v:?}",
                    row[col(name)]
                ));
            }
            if json[k][*name] != Value::String(v.clone()) {
                problems.push(format!(
                    "JSON {at}: {name} {}, library {v:?}",
                    json[k][*name]
                ));
            }
        }
        if !(worst[k] == r.worst_value || (worst[k].is_nan() && r.worst_value.is_nan())) {
            problems.push(format!(
                "CSV {at}: worst value {:e}, library {:e}",
                worst[k], r.worst_value
            ));
        }
        let jw = json[k]["worst_value"].as_f64().unwrap_or(f64::NAN);
        if !close(jw, r.worst_value) {
            problems.push(format!(
                "JSON {at}: worst value {jw:e}, library {:e}",
                r.worst_value
            ));
        }
        if samples[k] != r.samples as f64 || json[k]["samples"].as_u64() != Some(r.samples) {
            problems.push(format!(
                "{at}: samples {} / {}, library {}",
                samples[k], json[k]["samples"], r.samples
            ));
        }
        let map = &row[col("margin_map")];
        if !map.is_empty() {
            maps += 1;
            if !dir.join(map).is_file() || !srcs.contains(map) {
                problems.push(format!("{at}: margin map {map} missing or not on the page"));
            }
        }
    }
    // Every figure on the page (the margin maps among them) is a PNG of its stated
    // size and not blank.
    if let Err(p) = check_figures(dir) {
        problems.extend(p);
    }
    // One counterexample table per failing property, holding the library's value.
    let failing: Vec<&agon_verify::PropertyReport> = want
        .iter()
        .filter(|r| r.fails() && r.counterexample.is_some())
        .collect();
    let mut used: Vec<String> = Vec::new();
    for r in &failing {
        let base = agon_reports::table_slug(&format!(
            "Counterexample: {}",
            agon_reports::property_label(r)
        ));
        let mut slug = base.clone();
        let mut n = 2;
        while used.contains(&slug) {
            slug = format!("{base}-{n}");
            n += 1;
        }
        used.push(slug.clone());
        let file = table_file(dir, &format!("{slug}.csv"));
        let t = match Csv::read(&file) {
            Ok(t) => t,
            Err(e) => {
                problems.push(e);
                continue;
            }
        };
        let value = t
            .rows
            .iter()
            .find(|row| row[0] == "worst value")
            .and_then(|row| agon_tests::report_check::parse_number(&row[1]));
        let c = r.counterexample.as_ref().unwrap();
        if !matches!(value, Some(v) if v == c.value || (v.is_nan() && c.value.is_nan())) {
            problems.push(format!(
                "{}: worst value {value:?}, library {:e}",
                file.display(),
                c.value
            ));
        }
    }
    let md = std::fs::read_to_string(dir.join("index.md")).unwrap();
    assert!(
        md.contains("\n## Verification\n"),
        "index.md has no Verification section"
    );
    assert!(
        md.contains("is the CI gate"),
        "the section says which command gates"
    );
    if !failing.is_empty() {
        assert!(md.contains("\n## Verification: counterexamples\n"));
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    maps
}

#[test]
fn the_default_reports_verdicts_are_agon_verifys() {
    let dir = report("default", &[]);
    let design = agon_design::Design::thesis_rig().unwrap();
    let maps = check_verification(&dir, &design);
    // The thesis rig samples mass-matrix, skew, identities and lyapunov over (x, y),
    // and torque-bounds, tension-positivity and voltage statically for its QP and the
    // bias baseline: 4 + 3 x 2 maps (the runs' checks and feasibility have no plane).
    assert_eq!(maps, 10, "margin maps of the default design");
    let _ = std::fs::remove_dir_all(dir.parent().unwrap());
}

#[test]
fn an_elastic_reports_verdicts_are_agon_verifys() {
    // Y5, the elastic rig's composite law: its configuration is (x, y, theta_1..4),
    // the model's properties are sampled over all six coordinates and mapped over
    // (x, y), and lyapunov is checked along the design's run (no map).
    let path = workspace_file("designs/y5-composite.toml");
    let dir = report("elastic", &["--design", path.to_str().unwrap()]);
    let design = agon_design::Design::from_file(&path).unwrap();
    let maps = check_verification(&dir, &design);
    assert_eq!(maps, 3, "mass-matrix, skew and identities");
    let _ = std::fs::remove_dir_all(dir.parent().unwrap());
}
