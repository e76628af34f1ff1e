//! The simulation section of `agon report` for one design of each plan (issue 12):
//! the columns added after the old ones (`lyapunov` of every plan, the decentralized
//! truth `df1..n` and per-motor `lyapunov1..n`, the elastic `radial_error` and
//! composite `V`, the arm's `task_error`) parse back to the values the runners
//! computed, every figure of the section exists, is a PNG of its stated size and is
//! not blank, and the Lyapunov figure's scale follows the one rule
//! (`agon_verify::spans_decades`). Also the arm's target pose: damped least squares
//! on t1-task-pd's chain reaches a reachable target to 1e-9 and reports
//! non-convergence for the design's own, unreachable one.
//!
//! Each design is the shipped one with a shorter run (the columns' meaning does not
//! depend on the duration), so that the report and the library's recomputation stay
//! fast in a debug build. The CSVs hold Rust's shortest round-trip form, read back
//! correctly rounded: the values must be equal to the runners' (bit for bit; NaN
//! matches NaN).

use std::path::{Path, PathBuf};

use agon_design::{Design, Plan};
use agon_plant::OutputMap;
use agon_tests::cli::{run_in, scratch, shipped_design};
use agon_tests::report_check::{check_figures, Csv};

/// `name` from designs/ with `from` replaced by `to` (a shorter run), written into a
/// fresh folder; `agon report` on it; returns (folder, report folder, design).
fn report(name: &str, from: &str, to: &str) -> (PathBuf, PathBuf, Design) {
    let text = shipped_design(name);
    assert!(text.contains(from), "{name} has no {from:?}");
    let text = text.replacen(from, to, 1);
    let cwd = scratch("report-simulation", name);
    let file = cwd.join(name);
    std::fs::write(&file, &text).unwrap();
    let run = run_in(
        &cwd,
        &[
            "report".into(),
            "--design".into(),
            name.into(),
            "--out".into(),
            "out".into(),
        ],
        None,
    );
    assert_eq!(
        run.status.code(),
        Some(0),
        "agon report --design {name}: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    let design = Design::from_file(&file).unwrap();
    let out = cwd.join("out");
    (cwd, out, design)
}

/// Every figure of the page exists, has its stated size and is not blank
/// (`check_figures`), and the page shows each of `files`.
fn figures_present(dir: &Path, files: &[&str]) {
    let checked = check_figures(dir).unwrap_or_else(|p| panic!("{}", p.join("\n")));
    for f in files {
        assert!(
            checked.iter().any(|c| c.tag.src == *f),
            "{f} is not among the checked figures of {}",
            dir.display()
        );
    }
}

/// Bit-for-bit equality, NaN matching NaN.
fn same(what: &str, got: &[f64], want: &[f64]) {
    assert_eq!(got.len(), want.len(), "{what}: lengths");
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            g.to_bits() == w.to_bits() || (g.is_nan() && w.is_nan()),
            "{what}, row {k}: CSV {g:e}, runner {w:e}"
        );
    }
}

/// The caption of `file` in index.md says log scale exactly when the rule says so.
fn scale_follows_rule(dir: &Path, file: &str, values: &[f64]) {
    let md = std::fs::read_to_string(dir.join("index.md")).unwrap();
    let line = md
        .lines()
        .find(|l| l.starts_with("![") && l.contains(&format!("]({file})")))
        .unwrap_or_else(|| panic!("no image {file} in index.md"));
    let log = agon_verify::spans_decades(values.iter().copied());
    assert_eq!(
        line.contains("log scale") || line.contains("log10"),
        log,
        "{file}: caption {line:?}; spans_decades = {log}"
    );
}

#[test]
fn stiff_rig_samples_carry_the_laws_lyapunov_function() {
    let (_cwd, dir, design) = report("thesis-rig.toml", "duration = 1.26", "duration = 0.3");
    figures_present(
        &dir,
        &[
            "lyapunov.png",
            "radial_error.png",
            "torques.png",
            "voltages.png",
            "step-start-lyapunov.png",
        ],
    );
    let review = agon_verify::review(&design.setup).unwrap();
    for (sc, file) in [(&review.main, "samples.csv")]
        .into_iter()
        .chain(review.extra.iter().map(|s| (s, "step-start-samples.csv")))
    {
        let csv = Csv::read(&dir.join(file)).unwrap();
        // The old columns keep their place: `lyapunov` is the last.
        assert_eq!(csv.header.last().map(String::as_str), Some("lyapunov"));
        assert_eq!(
            csv.header[..9],
            [
                "t",
                "x",
                "y",
                "xd",
                "yd",
                "x_ref",
                "y_ref",
                "radial_error",
                "tracking_error"
            ]
        );
        let v = csv.numbers("lyapunov").unwrap();
        same(file, &v, &sc.lyapunov.values);
        // V of computed torque is a sum of squares: never negative.
        assert!(v.iter().all(|x| *x >= 0.0), "{file}: a negative V");
    }
    scale_follows_rule(&dir, "lyapunov.png", &review.main.lyapunov.values);
    // The default run's V falls from its start by far more than two decades (the
    // radial error settles from 1 cm to micrometres), so its figure is log scale.
    assert!(agon_verify::spans_decades(
        review.main.lyapunov.values.iter().copied()
    ));
}

#[test]
fn decentralized_columns_are_the_runners_truth_and_certificates() {
    let (_cwd, dir, design) = report("y8-decentralized.toml", "duration = 3.0", "duration = 0.5");
    figures_present(
        &dir,
        &[
            "lyapunov.png",
            "disturbance.png",
            "radial-error.png",
            "torques.png",
        ],
    );
    let Plan::Decentralized(setup) = &design.plan else {
        panic!("y8 is not decentralized");
    };
    let run = agon_verify::run_decentralized(setup).unwrap();
    let csv = Csv::read(&dir.join("timeseries.csv")).unwrap();
    let n = run.samples[0].torques.len();
    for i in 0..n {
        let col = |f: &dyn Fn(&agon_verify::DecentralizedSample) -> f64| -> Vec<f64> {
            run.samples.iter().map(f).collect()
        };
        same(
            &format!("df{}", i + 1),
            &csv.numbers(&format!("df{}", i + 1)).unwrap(),
            &col(&|s| s.disturbance_true[i]),
        );
        same(
            &format!("lyapunov{}", i + 1),
            &csv.numbers(&format!("lyapunov{}", i + 1)).unwrap(),
            &col(&|s| s.lyapunov[i]),
        );
    }
    // The new columns come after the old ones (dfhat1..n was the last).
    let k = csv.header.iter().position(|h| h == "df1").unwrap();
    assert_eq!(csv.header[k - 1], format!("dfhat{n}"));
    let all: Vec<f64> = (1..=n)
        .flat_map(|i| csv.numbers(&format!("lyapunov{i}")).unwrap())
        .collect();
    scale_follows_rule(&dir, "lyapunov.png", &all);
}

#[test]
fn elastic_columns_are_the_runners_radial_error_and_composite_lyapunov() {
    let (_cwd, dir, design) = report("y5-composite.toml", "duration = 3.0", "duration = 0.5");
    figures_present(
        &dir,
        &[
            "lyapunov.png",
            "radial-error.png",
            "torques.png",
            "voltages.png",
        ],
    );
    let Plan::Elastic(setup) = &design.plan else {
        panic!("y5 is not elastic");
    };
    let run = agon_verify::run_elastic(setup).unwrap();
    let csv = Csv::read(&dir.join("timeseries.csv")).unwrap();
    let col = |f: &dyn Fn(&agon_verify::ElasticSample) -> f64| -> Vec<f64> {
        run.samples.iter().map(f).collect()
    };
    same(
        "radial_error",
        &csv.numbers("radial_error").unwrap(),
        &col(&|s| s.radial_error),
    );
    same(
        "lyapunov",
        &csv.numbers("lyapunov").unwrap(),
        &col(&|s| s.lyapunov.v),
    );
    same(
        "lyapunov_slow",
        &csv.numbers("lyapunov_slow").unwrap(),
        &col(&|s| s.lyapunov.v_slow),
    );
    same(
        "lyapunov_fast",
        &csv.numbers("lyapunov_fast").unwrap(),
        &col(&|s| s.lyapunov.v_fast),
    );
    // The run's own columns first, unchanged.
    assert_eq!(csv.header[..csv.header.len() - 4], run.columns()[..]);
    let v = csv.numbers("lyapunov_slow").unwrap();
    let mut all = v.clone();
    all.extend(csv.numbers("lyapunov_fast").unwrap());
    all.extend(csv.numbers("lyapunov").unwrap());
    scale_follows_rule(&dir, "lyapunov.png", &all);
}

#[test]
fn arm_columns_are_the_task_error_and_the_laws_v_and_the_target_pose_is_drawn() {
    let (_cwd, dir, design) = report(
        "t1-task-pd-reachable.toml",
        "duration = 3.0",
        "duration = 1.0",
    );
    figures_present(
        &dir,
        &["task-error.png", "lyapunov.png", "torques.png", "plant.png"],
    );
    let Plan::Arm(plan) = &design.plan else {
        panic!("t1-task-pd-reachable is not an arm");
    };
    let run = agon_verify::run_arm(&plan.setup().unwrap()).unwrap();
    let csv = Csv::read(&dir.join("timeseries.csv")).unwrap();
    // |y - y_d| from the runner's samples, summed here in the same order.
    let e: Vec<f64> = run
        .samples
        .iter()
        .map(|s| {
            s.y.iter()
                .zip(&s.y_d)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt()
        })
        .collect();
    same("task_error", &csv.numbers("task_error").unwrap(), &e);
    let v: Vec<f64> = run.samples.iter().map(|s| s.v).collect();
    same("lyapunov", &csv.numbers("lyapunov").unwrap(), &v);
    let k = csv.header.iter().position(|h| h == "task_error").unwrap();
    assert_eq!(csv.header[k - 1], format!("tau{}", run.samples[0].q.len()));
    scale_follows_rule(&dir, "task-error.png", &e);
    scale_follows_rule(&dir, "lyapunov.png", &v);
    let md = std::fs::read_to_string(dir.join("index.md")).unwrap();
    assert!(
        md.contains("Dashed: the links at the target pose q = ("),
        "the plant drawing's caption names no target pose"
    );
}

/// t1-task-pd's chain (the [TA81] arm with its task map `(x, y, z, phi_4)`).
fn t1_plan() -> Box<agon_design::plan::ArmPlan> {
    let text = shipped_design("t1-task-pd.toml");
    let design = Design::from_toml_str(&text, "t1-task-pd.toml", Path::new(".")).unwrap();
    match design.plan {
        Plan::Arm(p) => p,
        _ => panic!("t1-task-pd is not an arm"),
    }
}

#[test]
fn damped_least_squares_reaches_a_reachable_target_and_reports_an_unreachable_one() {
    let plan = t1_plan();
    let map = &plan.output;
    let o = agon_verify::DlsOptions {
        angles: vec![3],
        ..agon_verify::DlsOptions::default()
    };
    // Reachable by construction: the output at a configuration away from the start.
    let q_star = [0.3, -0.4, 1.1, 0.5];
    let mut y = nalgebra::DVector::zeros(map.ny());
    map.output(&q_star, &mut y).unwrap();
    let target: Vec<f64> = y.iter().copied().collect();
    let out = agon_verify::damped_least_squares(map, &target, &plan.q0, &o).unwrap();
    let pose = out.pose().expect("a reachable target converges");
    map.output(&pose.q, &mut y).unwrap();
    for (k, (a, b)) in y.iter().zip(&target).enumerate() {
        assert!((a - b).abs() <= 1e-9, "component {k}: tip {a}, target {b}");
    }
    // t1-task-pd's own target, y(q0) + (0.4, 0.3, 0.2, 0): 6.7 mm beyond the reach
    // (docs/experiments.md T1, the design file's comment).
    let reach = match &plan.reference {
        agon_verify::ArmReference::SetPoint { y } => y.clone(),
        other => panic!("t1-task-pd's reference is {other:?}"),
    };
    let out = agon_verify::damped_least_squares(map, &reach, &plan.q0, &o).unwrap();
    match out {
        agon_verify::IkOutcome::NotConverged { residual, .. } => {
            assert!(residual > 1e-3, "residual {residual}");
        }
        agon_verify::IkOutcome::Converged(p) => panic!("an unreachable target converged: {p:?}"),
    }
    // Inputs of the wrong length are refused, not iterated.
    assert!(agon_verify::damped_least_squares(map, &reach[..3], &plan.q0, &o).is_err());
}
