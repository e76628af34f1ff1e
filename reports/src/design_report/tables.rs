//! The tables of a design report: a scenario's summary and checked properties, the
//! paper comparison and the samples.

use agon_verify::{ClosedLoopRun, LoopCheck};

use super::{PaperComparison, Scenario};
use crate::error::ReportError;
use crate::table::{Cell, Table};

pub(super) fn summary_table(sc: &Scenario) -> Result<Table, ReportError> {
    let s = &sc.check.summary;
    let opt = |v: Option<f64>| match v {
        Some(x) => Cell::Number(x),
        None => Cell::Text("not settled".into()),
    };
    let rows = vec![
        vec![
            Cell::from("samples"),
            Cell::Integer(s.samples as i64),
            Cell::from(""),
        ],
        vec![
            Cell::from("duration"),
            Cell::Number(s.duration),
            Cell::from("s"),
        ],
        vec![
            Cell::from("settling band"),
            Cell::Number(s.settle_band),
            Cell::from("m"),
        ],
        vec![
            Cell::from("radial error settles (inside band) at"),
            opt(s.radial_settle_time),
            Cell::from("s"),
        ],
        vec![
            Cell::from("tracking error settles (inside band) at"),
            opt(s.tracking_settle_time),
            Cell::from("s"),
        ],
        vec![
            Cell::from("max |radial error|"),
            Cell::Number(s.max_radial_error),
            Cell::from("m"),
        ],
        vec![
            Cell::from("max |radial error|, second half"),
            Cell::Number(s.steady_radial_error),
            Cell::from("m"),
        ],
        vec![
            Cell::from("mean radius, second half"),
            // A reference that is not a circle has no radius.
            if s.steady_radius.is_finite() {
                Cell::Number(s.steady_radius)
            } else {
                Cell::from("not a circle")
            },
            Cell::from("m"),
        ],
        vec![
            Cell::from("max tracking error, second half"),
            Cell::Number(s.steady_tracking_error),
            Cell::from("m"),
        ],
        vec![
            Cell::from("min motor torque"),
            Cell::Number(s.torque_range[0]),
            Cell::from("N m"),
        ],
        vec![
            Cell::from("max motor torque"),
            Cell::Number(s.torque_range[1]),
            Cell::from("N m"),
        ],
        vec![
            Cell::from("min tendon tension"),
            Cell::Number(s.min_tension),
            Cell::from("N"),
        ],
        vec![
            Cell::from("max |motor voltage|"),
            Cell::Number(s.max_abs_voltage),
            Cell::from("V"),
        ],
        vec![
            Cell::from("allocation calls with a torque out of bounds"),
            Cell::Text(format!(
                "{} of {}",
                sc.run.allocation_violations, sc.run.allocation_calls
            )),
            Cell::from(""),
        ],
        vec![
            Cell::from("right-hand-side evaluations"),
            Cell::Integer(sc.run.rhs_evals as i64),
            Cell::from(""),
        ],
    ];
    Table::from_rows(
        format!("Summary: {}", sc.title),
        ["quantity", "value", "unit"],
        rows,
    )
}

pub(super) fn property_table(check: &LoopCheck) -> Result<Table, ReportError> {
    let rows = check
        .properties
        .iter()
        .map(|p| {
            // A property with no sample to evaluate has no worst sample: say so
            // rather than print NaN.
            let none = || Cell::from("none");
            let sampled = p.at_t.is_finite();
            vec![
                Cell::from(p.name.as_str()),
                Cell::from(p.statement.as_str()),
                Cell::from(if p.holds { "holds" } else { "FAILS" }),
                if p.worst.is_finite() {
                    Cell::Number(p.worst)
                } else {
                    none()
                },
                if sampled {
                    Cell::Number(p.at_t)
                } else {
                    none()
                },
                if sampled {
                    Cell::Integer(p.index as i64 + 1)
                } else {
                    none()
                },
                if sampled {
                    Cell::Text(format!("({:.5}, {:.5})", p.at_q[0], p.at_q[1]))
                } else {
                    none()
                },
            ]
        })
        .collect();
    Table::from_rows(
        "Checked properties (worst sample is the counterexample when a property fails)",
        [
            "property",
            "statement",
            "result",
            "worst value",
            "at t [s]",
            "motor/tendon",
            "at q [m]",
        ],
        rows,
    )
}

pub(super) fn comparison_table(rows: &[PaperComparison]) -> Result<Table, ReportError> {
    Table::from_rows(
        "Paper vs ours",
        ["id", "quantity", "paper", "ours", "agrees"],
        rows.iter()
            .map(|c| {
                vec![
                    Cell::from(c.id.as_str()),
                    Cell::from(c.quantity.as_str()),
                    Cell::from(c.paper.as_str()),
                    Cell::from(c.ours.as_str()),
                    Cell::from(if c.agrees { "yes" } else { "no" }),
                ]
            })
            .collect(),
    )
}

/// Every sample of `run`: time, state, reference, errors, torques, tensions,
/// voltages, then the law's Lyapunov function `lyapunov` (`v`, one per sample).
pub(super) fn samples_table(run: &ClosedLoopRun, v: &[f64]) -> Result<Table, ReportError> {
    if v.len() != run.samples.len() {
        return Err(ReportError::invalid(
            "samples table",
            format!(
                "{} Lyapunov values for {} samples",
                v.len(),
                run.samples.len()
            ),
        ));
    }
    let n = run.samples.first().map(|s| s.torques.len()).unwrap_or(0);
    let mut cols: Vec<String> = [
        "t",
        "x",
        "y",
        "xd",
        "yd",
        "x_ref",
        "y_ref",
        "radial_error",
        "tracking_error",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for prefix in ["torque", "tension", "voltage"] {
        for i in 1..=n {
            cols.push(format!("{prefix}_{i}"));
        }
    }
    cols.push("lyapunov".into());
    let rows = run
        .samples
        .iter()
        .zip(v)
        .map(|(s, &v)| {
            let mut r: Vec<Cell> = [
                s.t,
                s.q[0],
                s.q[1],
                s.qd[0],
                s.qd[1],
                s.q_ref[0],
                s.q_ref[1],
                s.radial_error,
                s.tracking_error,
            ]
            .into_iter()
            .map(Cell::Number)
            .collect();
            r.extend(
                s.torques
                    .iter()
                    .chain(&s.tensions)
                    .chain(&s.voltages)
                    .map(|&v| Cell::Number(v)),
            );
            r.push(Cell::Number(v));
            r
        })
        .collect();
    Table::from_rows("Samples", cols, rows)
}
