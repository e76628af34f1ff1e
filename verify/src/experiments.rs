//! The papers' published results (docs/experiments.md) set against our runs.

use serde::Serialize;

use crate::closed_loop::LoopCheck;

/// A claim of a paper checked against our run, for the "paper vs ours" table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PaperComparison {
    /// Experiment id, e.g. `Y1`.
    pub id: String,
    /// What is compared.
    pub quantity: String,
    /// The paper's statement.
    pub paper: String,
    /// Our number.
    pub ours: String,
    /// Whether ours agrees with the claim.
    pub agrees: bool,
}

/// Settling band for the radial error in the Y1 comparison: 0.1 mm, 0.25 % of the
/// 4 cm radius (the thesis gives no band; its figure shows the error at zero
/// after about 60 ms).
pub const Y1_SETTLE_BAND: f64 = 1e-4;

/// Longest radial settling time we accept as "about 60 ms" (docs/experiments.md Y1).
pub const Y1_SETTLE_LIMIT: f64 = 0.1;

/// docs/experiments.md Y1 ([Y97] 5.2, stiff tendons, computed torque, wn = 125.6 rad/s,
/// zeta = 0.707, N = 0.055, 4 cm circle at 5 rad/s): the radial error converges to
/// zero in about 60 ms, all torques stay positive, all voltages stay below 24 V.
///
/// `main` is the design's run; `step` the same design started at rest at the
/// circle's centre (a 4 cm radial step), the start the thesis's 60 ms suggests.
/// The settling claim is read from `step` when given (a run that starts on the
/// circle has almost no radial error to settle); the torque and voltage claims
/// from both.
pub fn y1_comparison(main: &LoopCheck, step: Option<&LoopCheck>) -> Vec<PaperComparison> {
    let s = &main.summary;
    let settle_src = step.unwrap_or(main);
    let settle = settle_src.summary.radial_settle_time;
    let from = if step.is_some() {
        "from the centre"
    } else {
        "design start"
    };
    let mut rows = vec![
        PaperComparison {
            id: "Y1".into(),
            quantity: format!(
                "radial error settles (band {} mm, {from})",
                1e3 * settle_src.summary.settle_band
            ),
            paper: "converges to zero in about 60 ms".into(),
            ours: match settle {
                Some(t) => format!("{:.1} ms", 1e3 * t),
                None => "does not settle".into(),
            },
            agrees: settle.is_some_and(|t| t <= Y1_SETTLE_LIMIT),
        },
        PaperComparison {
            id: "Y1".into(),
            quantity: "smallest motor torque (design start)".into(),
            paper: "all torques positive".into(),
            ours: format!("{:.4} N m", s.torque_range[0]),
            agrees: s.torque_range[0] > 0.0,
        },
        PaperComparison {
            id: "Y1".into(),
            quantity: "largest |motor voltage| (design start)".into(),
            paper: "all voltages below 24 V".into(),
            ours: format!("{:.2} V", s.max_abs_voltage),
            agrees: s.max_abs_voltage < 24.0,
        },
        PaperComparison {
            id: "Y1".into(),
            quantity: "mean radius, second half of the run".into(),
            paper: "tracks the 4 cm circle".into(),
            ours: format!("{:.4} cm", 1e2 * s.steady_radius),
            agrees: (s.steady_radius - 0.04).abs() < 1e-4,
        },
    ];
    if let Some(st) = step {
        let t = &st.summary;
        rows.push(PaperComparison {
            id: "Y1".into(),
            quantity: "smallest motor torque applied (from the centre)".into(),
            paper: "all torques positive".into(),
            ours: format!("{:.4} N m", t.torque_range[0]),
            agrees: t.torque_range[0] > 0.0,
        });
        rows.push(PaperComparison {
            id: "Y1".into(),
            quantity: "smallest torque of the thesis's bias allocation [Y97 (3.6)] for the same wrenches (from the centre)".into(),
            paper: "all torques positive".into(),
            ours: format!(
                "{:.4} N m{}",
                t.bias_torque_range[0],
                if t.bias_torque_range[0] < 0.0 {
                    ": the bias method goes negative in the first instant of the step"
                } else {
                    ""
                }
            ),
            agrees: t.bias_torque_range[0] > 0.0,
        });
        rows.push(PaperComparison {
            id: "Y1".into(),
            quantity: "largest |motor voltage| (from the centre)".into(),
            paper: "all voltages below 24 V".into(),
            ours: format!("{:.2} V", t.max_abs_voltage),
            agrees: t.max_abs_voltage < 24.0,
        });
    }
    rows
}
