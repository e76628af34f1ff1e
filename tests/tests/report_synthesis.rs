//! The report's synthesis section (issue 12): for one design of each plan the gain
//! tables and the pole table the `agon` binary writes parse back to exactly what
//! `agon_design::synthesis` computes (CSV numbers in Rust's shortest round-trip form,
//! read with the correctly rounded `str::parse`, so equal), each pole map's figure is a
//! non-blank PNG, and the numbers agree with independent closed forms:
//!
//! - computed torque: the closed-loop poles are the roots of `s^2 + k_v s + k_p`,
//!   `wn (-zeta +- j sqrt(1 - zeta^2))` ([K87 6], [Y97 (3.3)]), twice;
//! - decentralized control: the disturbance observer's poles are the thesis's
//!   -20, -30, -50 1/s for `k = (100, 3100, -3)` ([Y97] 3.2, docs/models.md 4.5);
//! - the LMI observer design: `L` equals the design's gain, and every frozen pole of the
//!   observer at the region's centre has a negative real part.

use std::path::{Path, PathBuf};

use agon_design::synthesis::{GainTable, PoleMap};
use agon_design::{Design, Synthesis};
use agon_tests::report_check::{check_figures, run_report, table_file, workspace_file, Csv};

/// `agon report --design designs/<name>.toml` in a fresh folder, with the library's
/// synthesis of the same design.
fn report(name: &str) -> (PathBuf, Synthesis) {
    let file = workspace_file(&format!("designs/{name}.toml"));
    let dir = run_report(
        "report-synthesis",
        name,
        &["--design", &file.display().to_string()],
        &[0, 1],
    );
    let design = Design::from_file(&file).unwrap();
    let s = agon_design::synthesis(&design).unwrap();
    (dir, s)
}

fn slug(title: &str) -> String {
    agon_reports::table_slug(title)
}

/// Every gain table's CSV holds the rows of the library's table, numbers equal.
fn check_gain_table(dir: &Path, t: &GainTable) {
    let csv = Csv::read(&table_file(dir, &format!("{}.csv", slug(&t.title)))).unwrap();
    assert_eq!(
        csv.header,
        ["item", "value", "unit", "source"],
        "{}",
        t.title
    );
    assert_eq!(csv.rows.len(), t.rows.len(), "{}", t.title);
    for (row, want) in csv.rows.iter().zip(&t.rows) {
        assert_eq!(row[0], want.item, "{}", t.title);
        match want.value {
            Some(v) => {
                let got: f64 = row[1].parse().unwrap();
                assert!(
                    got == v || (got.is_nan() && v.is_nan()),
                    "{}: {} = {got}, library {v}",
                    t.title,
                    want.item
                );
            }
            None => assert_eq!(row[1], want.text, "{}: {}", t.title, want.item),
        }
        assert_eq!(row[2], want.unit);
    }
}

/// The pole table holds every pole of every map, in order, equal to the library's.
fn check_poles(dir: &Path, maps: &[PoleMap]) -> Vec<(String, f64, f64)> {
    let csv = Csv::read(&table_file(dir, "poles.csv")).unwrap();
    let (re, im) = (
        csv.numbers("re [1/s]").unwrap(),
        csv.numbers("im [rad/s]").unwrap(),
    );
    let want: Vec<(String, f64, f64)> = maps
        .iter()
        .flat_map(|m| {
            m.sets
                .iter()
                .flat_map(move |s| s.poles.iter().map(move |p| (s.name.clone(), p.0, p.1)))
        })
        .collect();
    assert_eq!(re.len(), want.len());
    for (k, (name, r, i)) in want.iter().enumerate() {
        assert_eq!(csv.rows[k][1], *name);
        assert_eq!((re[k], im[k]), (*r, *i), "pole {k} of {name}");
    }
    let figures = check_figures(dir)
        .unwrap_or_else(|p| panic!("figures of {}:\n  {}", dir.display(), p.join("\n  ")));
    for m in maps {
        assert!(
            figures
                .iter()
                .any(|f| f.path.file_name() == Some(std::ffi::OsStr::new(&m.file))),
            "{} is not among the checked figures",
            m.file
        );
    }
    want
}

fn check_all(dir: &Path, s: &Synthesis) -> Vec<(String, f64, f64)> {
    assert!(!s.tables.is_empty() && !s.pole_maps.is_empty());
    for t in &s.tables {
        check_gain_table(dir, t);
    }
    check_poles(dir, &s.pole_maps)
}

#[test]
fn computed_torque_poles_in_the_default_design_report() {
    let (dir, s) = report("thesis-rig");
    let poles = check_all(&dir, &s);
    // The thesis's gains, wn = 125.6 rad/s, zeta = 0.707 (designs/thesis-rig.toml).
    let (wn, zeta) = (125.6f64, 0.707f64);
    let (re, im) = (-zeta * wn, wn * (1.0 - zeta * zeta).sqrt());
    let closed: Vec<_> = poles.iter().filter(|p| p.0 == "closed loop").collect();
    assert_eq!(closed.len(), 4);
    for p in closed {
        assert!((p.1 - re).abs() < 1e-6 * wn, "{p:?}");
        assert!((p.2.abs() - im).abs() < 1e-6 * wn, "{p:?}");
    }
    // A planar rig without gravity: the open loop is a double integrator.
    assert!(poles
        .iter()
        .filter(|p| p.0 == "open loop")
        .all(|p| p.1.abs() < 1e-6 && p.2.abs() < 1e-6));
}

#[test]
fn decentralized_observer_poles_are_the_thesis_poles() {
    let (dir, s) = report("y8-decentralized");
    let poles = check_all(&dir, &s);
    let mut obs: Vec<f64> = poles
        .iter()
        .filter(|p| p.0 == "disturbance observer")
        .map(|p| {
            assert!(p.2.abs() < 1e-6, "{p:?}");
            p.1
        })
        .collect();
    obs.sort_by(f64::total_cmp);
    for (got, want) in obs.iter().zip([-50.0, -30.0, -20.0]) {
        assert!((got - want).abs() < 1e-6 * 50.0, "{obs:?}");
    }
}

#[test]
fn lmi_observer_gain_and_certificate_rows() {
    let (dir, s) = report("y7-observer-lmi");
    let poles = check_all(&dir, &s);
    let l = &s.matrices[0];
    let csv = Csv::read(&table_file(
        dir.as_path(),
        &format!("{}.csv", slug(&l.title)),
    ))
    .unwrap();
    assert_eq!(csv.header[1..], l.columns[..]);
    for (i, name) in l.rows.iter().enumerate() {
        assert_eq!(&csv.rows[i][0], name);
        for j in 0..l.values.ncols() {
            assert_eq!(csv.rows[i][j + 1].parse::<f64>().unwrap(), l.values[(i, j)]);
        }
    }
    let design = Design::from_file(&workspace_file("designs/y7-observer-lmi.toml")).unwrap();
    let agon_design::Plan::Elastic(e) = &design.plan else {
        panic!("an elastic plan")
    };
    let gain = e.observer.as_ref().unwrap().gain(&e.plant).unwrap();
    assert_eq!(gain, l.values);
    assert!(poles
        .iter()
        .filter(|p| p.0 == "F(q) - L H (observer)")
        .all(|p| p.1 < 0.0));
    let cert = s
        .tables
        .iter()
        .find(|t| t.title == "Observer and its certificate")
        .unwrap();
    assert!(cert
        .rows
        .iter()
        .any(|r| r.item == "decay rate imposed at the LMI points" && r.value == Some(20.0)));
}

#[test]
fn a_chain_gets_its_poles_about_the_start() {
    let (dir, s) = report("t1-task-pd");
    let poles = check_all(&dir, &s);
    // The [TA81] arm under gravity is unstable open loop and stable closed loop.
    assert!(poles.iter().any(|p| p.0 == "open loop" && p.1 > 1e-3));
    assert!(poles
        .iter()
        .filter(|p| p.0 == "closed loop")
        .all(|p| p.1 < 0.0));
}
