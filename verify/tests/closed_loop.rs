//! `check_run` and `y1_comparison` on hand-made runs whose every figure of merit
//! and counterexample is known in advance (the reference values are worked out in
//! the comments from the sample values written here).

use agon_verify::experiments::{Y1_SETTLE_BAND, Y1_SETTLE_LIMIT};
use agon_verify::{check_run, y1_comparison, LoopCheck, PropertyCheck};
use agon_verify::{ClosedLoopRun, LoopSample, RunEnd};

struct Row {
    t: f64,
    radial: f64,
    tracking: f64,
    torques: [f64; 2],
    bias: [f64; 2],
    tensions: [f64; 2],
    voltages: [f64; 2],
}

fn run(rows: &[Row], violations: usize, completed: bool) -> ClosedLoopRun {
    let samples = rows
        .iter()
        .enumerate()
        .map(|(i, r)| LoopSample {
            t: r.t,
            q: [0.04 + i as f64 * 1e-3, -(i as f64) * 1e-3],
            qd: [0.0, 0.2],
            q_ref: [0.04, 0.0],
            radial_error: r.radial,
            tracking_error: r.tracking,
            torques: r.torques.to_vec(),
            bias_torques: r.bias.to_vec(),
            tensions: r.tensions.to_vec(),
            voltages: r.voltages.to_vec(),
        })
        .collect();
    ClosedLoopRun {
        samples,
        end: RunEnd {
            completed,
            reason: if completed {
                "completed".into()
            } else {
                "stopped at t = 0.4000 s: left the workspace".into()
            },
        },
        allocation_calls: 100,
        allocation_violations: violations,
        torque_bounds: [0.005, 1.13],
        voltage_limit: 24.0,
        rhs_evals: 400,
        circle_radius: Some(0.04),
    }
}

/// Five samples 0.1 s apart. Radial errors 10, 2, 0.05, -0.02, 0.01 mm: the last
/// one outside the 0.1 mm band is at 0.1 s, so the radial error settles at 0.2 s;
/// tracking errors 10, 3, 0.2, 0.05, 0 mm settle at 0.3 s. Motor 2's torque at
/// 0.2 s is 0.004 N m < T_min = 0.005 N m: the counterexample. The smallest
/// tension is 0.3 N (tendon 1 at 0.3 s), the largest |voltage| 23.5 V (motor 2 at
/// 0.4 s), one allocation of 100 infeasible.
fn rows() -> Vec<Row> {
    let r = |t, radial, tracking, torques, tensions, voltages| Row {
        t,
        radial,
        tracking,
        torques,
        bias: [torques[0] - 0.01, torques[1] + 0.01],
        tensions,
        voltages,
    };
    vec![
        r(0.0, 1e-2, 1e-2, [0.05, 0.06], [5.0, 6.0], [1.0, -2.0]),
        r(0.1, 2e-3, 3e-3, [0.5, 0.02], [50.0, 2.0], [3.0, 4.0]),
        r(0.2, 5e-5, 2e-4, [0.03, 0.004], [3.0, 0.4], [-5.0, 6.0]),
        r(0.3, -2e-5, 5e-5, [0.01, 0.04], [0.3, 4.0], [7.0, 8.0]),
        r(0.4, 1e-5, 0.0, [0.02, 0.03], [2.0, 3.0], [9.0, -23.5]),
    ]
}

fn property<'a>(c: &'a LoopCheck, name: &str) -> &'a PropertyCheck {
    c.properties
        .iter()
        .find(|p| p.name == name)
        .unwrap_or_else(|| panic!("no property {name}"))
}

#[test]
fn check_run_finds_the_figures_of_merit_and_the_counterexamples() {
    let c = check_run(&run(&rows(), 1, true), Y1_SETTLE_BAND);
    let s = &c.summary;
    assert_eq!(s.samples, 5);
    assert_eq!(s.duration, 0.4);
    assert_eq!(s.radial_settle_time, Some(0.2));
    assert_eq!(s.tracking_settle_time, Some(0.3));
    assert_eq!(s.max_radial_error, 1e-2);
    // Second half: samples 2..5 (5 / 2 = 2).
    assert_eq!(s.steady_radial_error, 5e-5);
    assert_eq!(s.steady_tracking_error, 2e-4);
    // R + mean radial error = 0.04 + (5e-5 - 2e-5 + 1e-5) / 3.
    assert!((s.steady_radius - (0.04 + 4e-5 / 3.0)).abs() < 1e-15);
    assert_eq!(s.torque_range, [0.004, 0.5]);
    assert_eq!(s.bias_torque_range, [0.0, 0.49]);
    assert_eq!(s.min_tension, 0.3);
    assert_eq!(s.max_abs_voltage, 23.5);

    let low = property(&c, "torques_at_least_min");
    assert!(!low.holds);
    assert_eq!((low.worst, low.at_t, low.index), (0.004, 0.2, 1));
    assert_eq!(low.at_q, [0.042, -0.002]);
    let taut = property(&c, "tensions_positive");
    assert!(taut.holds);
    assert_eq!((taut.worst, taut.at_t, taut.index), (0.3, 0.3, 0));
    let volts = property(&c, "voltages_within_limit");
    assert!(volts.holds);
    assert_eq!((volts.worst, volts.at_t, volts.index), (-23.5, 0.4, 1));
    let high = property(&c, "torques_at_most_max");
    assert!(high.holds);
    assert_eq!((high.worst, high.at_t, high.index), (0.5, 0.1, 0));
    let alloc = property(&c, "allocation_feasible");
    assert!(!alloc.holds);
    assert!(
        alloc.statement.contains("(1 of 100 calls did not)"),
        "{}",
        alloc.statement
    );
    assert!(property(&c, "run_completed").holds);
    assert!(!c.all_hold());
}

#[test]
fn a_zero_tension_an_unsettled_error_and_an_early_stop_fail() {
    let mut rows = rows();
    rows[3].tensions[1] = 0.0;
    rows[4].radial = 2e-4;
    rows[4].tracking = 2e-4;
    rows[0].voltages[0] = -24.5;
    let c = check_run(&run(&rows, 0, false), Y1_SETTLE_BAND);
    // A zero tension is slack: the check is strict.
    let taut = property(&c, "tensions_positive");
    assert!(!taut.holds);
    assert_eq!((taut.worst, taut.at_t, taut.index), (0.0, 0.3, 1));
    assert_eq!(c.summary.radial_settle_time, None);
    assert_eq!(c.summary.tracking_settle_time, None);
    let volts = property(&c, "voltages_within_limit");
    assert!(!volts.holds);
    assert_eq!((volts.worst, volts.at_t, volts.index), (-24.5, 0.0, 0));
    assert!(property(&c, "allocation_feasible").holds);
    let done = property(&c, "run_completed");
    assert!(!done.holds);
    assert!(
        done.statement.contains("left the workspace"),
        "{}",
        done.statement
    );
}

#[test]
fn y1_comparison_reads_settling_from_the_step_and_torques_from_both() {
    let main = check_run(&run(&rows(), 0, true), Y1_SETTLE_BAND);
    // Alone: the design start settles at 200 ms > 100 ms (Y1_SETTLE_LIMIT).
    let alone = y1_comparison(&main, None);
    assert_eq!(alone.len(), 4);
    assert!(alone.iter().all(|r| r.id == "Y1"));
    assert_eq!(
        alone[0].quantity,
        "radial error settles (band 0.1 mm, design start)"
    );
    assert_eq!(
        (alone[0].ours.as_str(), alone[0].agrees),
        ("200.0 ms", false)
    );
    const { assert!(0.2 > Y1_SETTLE_LIMIT) };
    assert_eq!(
        (alone[1].ours.as_str(), alone[1].agrees),
        ("0.0040 N m", true)
    );
    assert_eq!((alone[2].ours.as_str(), alone[2].agrees), ("23.50 V", true));
    // 0.04 + 1.33e-5 m = 4.0013 cm, within 0.1 mm of 4 cm.
    assert_eq!(
        (alone[3].ours.as_str(), alone[3].agrees),
        ("4.0013 cm", true)
    );

    // A step run that settles at 50 ms and whose bias baseline goes negative.
    let mut step = rows();
    for (i, r) in step.iter_mut().enumerate() {
        r.t = 0.05 * i as f64;
        r.radial = if i == 0 { 0.04 } else { 0.0 };
        r.bias[0] = -0.02;
    }
    let step = check_run(&run(&step, 0, true), Y1_SETTLE_BAND);
    let rows = y1_comparison(&main, Some(&step));
    assert_eq!(rows.len(), 7);
    assert_eq!(
        rows[0].quantity,
        "radial error settles (band 0.1 mm, from the centre)"
    );
    assert_eq!((rows[0].ours.as_str(), rows[0].agrees), ("50.0 ms", true));
    assert_eq!(
        (rows[4].ours.as_str(), rows[4].agrees),
        ("0.0040 N m", true)
    );
    assert!(rows[5]
        .ours
        .starts_with("-0.0200 N m: the bias method goes negative"));
    assert!(!rows[5].agrees);
    assert_eq!((rows[6].ours.as_str(), rows[6].agrees), ("23.50 V", true));
}
