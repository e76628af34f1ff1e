//! Checks and figures of merit of a simulated closed loop.

use crate::run::{ClosedLoopRun, LoopSample};
use serde::Serialize;

/// One checked property of a run, with its worst sample as the counterexample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PropertyCheck {
    /// Short name, e.g. `tensions_positive`.
    pub name: String,
    /// The property in words, with its bound.
    pub statement: String,
    /// Whether it holds at every sample.
    pub holds: bool,
    /// The worst value over the run (the smallest margin).
    pub worst: f64,
    /// Time of the worst sample (s).
    pub at_t: f64,
    /// Which motor or tendon (0-based) the worst value belongs to.
    pub index: usize,
    /// Workpiece position at the worst sample (m).
    pub at_q: [f64; 2],
}

/// Figures of merit of a tracking run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrackingSummary {
    /// Samples in the run.
    pub samples: usize,
    /// Simulated time reached (s).
    pub duration: f64,
    /// The band used for settling (m).
    pub settle_band: f64,
    /// First time after which `|radial error|` stays inside the band (s), if it does.
    pub radial_settle_time: Option<f64>,
    /// First time after which the tracking error `|q - q_d|` stays inside the band (s).
    pub tracking_settle_time: Option<f64>,
    /// Largest `|radial error|` (m).
    pub max_radial_error: f64,
    /// Largest `|radial error|` over the second half of the run (m).
    pub steady_radial_error: f64,
    /// Mean distance from the circle's centre over the second half of the run (m);
    /// NaN for a reference that is not a circle.
    pub steady_radius: f64,
    /// Largest tracking error over the second half of the run (m).
    pub steady_tracking_error: f64,
    /// Smallest and largest motor torque (N m).
    pub torque_range: [f64; 2],
    /// Smallest and largest torque the thesis's bias allocation [Y97 (3.6)] would
    /// have given for the same wrenches at the same states (N m).
    pub bias_torque_range: [f64; 2],
    /// Smallest tendon tension (N).
    pub min_tension: f64,
    /// Largest `|voltage|` (V).
    pub max_abs_voltage: f64,
}

/// Result of checking a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoopCheck {
    /// Figures of merit.
    pub summary: TrackingSummary,
    /// Properties: torques within bounds, tensions positive, voltages within the limit,
    /// and the run completing.
    pub properties: Vec<PropertyCheck>,
}

impl LoopCheck {
    /// Whether every property holds.
    pub fn all_hold(&self) -> bool {
        self.properties.iter().all(|p| p.holds)
    }
}

fn settle_time(samples: &[LoopSample], band: f64, err: impl Fn(&LoopSample) -> f64) -> Option<f64> {
    match samples.iter().rposition(|s| err(s).abs() > band) {
        None => samples.first().map(|s| s.t),
        Some(i) if i + 1 < samples.len() => Some(samples[i + 1].t),
        Some(_) => None,
    }
}

/// The worst of `value(sample, k)` over samples and components (smallest), as a check
/// that holds when it is `>= 0`.
fn worst_margin(
    samples: &[LoopSample],
    name: &str,
    statement: String,
    n: impl Fn(&LoopSample) -> usize,
    margin: impl Fn(&LoopSample, usize) -> f64,
    report: impl Fn(&LoopSample, usize) -> f64,
) -> PropertyCheck {
    let mut worst = (f64::INFINITY, 0.0, 0, [0.0; 2], f64::NAN);
    for s in samples {
        for k in 0..n(s) {
            let m = margin(s, k);
            if m < worst.0 {
                worst = (m, s.t, k, s.q, report(s, k));
            }
        }
    }
    PropertyCheck {
        name: name.into(),
        statement,
        holds: worst.0 >= 0.0,
        worst: worst.4,
        at_t: worst.1,
        index: worst.2,
        at_q: worst.3,
    }
}

/// Checks a run: motor torques within `[T_min, T_max]` (a tendon can only pull),
/// tensions positive (every tendon taut), `|u_V| <= u_max`, and that the run
/// completed; and computes its figures of merit with settling band `settle_band` (m).
///
/// Tensions are `f = (T - J thetadd) / r` (docs/models.md 2.1) and voltages
/// `u_V = (R / k_t) T + k_e thetad` (docs/models.md 2.4), evaluated at every output sample.
///
/// # References
/// docs/models.md 2.1, 2.4, 4.3; docs/experiments.md Y1.
pub fn check_run(run: &ClosedLoopRun, settle_band: f64) -> LoopCheck {
    let s = &run.samples;
    let half = s.len() / 2;
    let second = &s[half..];
    let [t_min, t_max] = run.torque_bounds;
    let mut torque_range = [f64::INFINITY, f64::NEG_INFINITY];
    let mut bias_torque_range = [f64::INFINITY, f64::NEG_INFINITY];
    let mut min_tension = f64::INFINITY;
    let mut max_abs_voltage: f64 = 0.0;
    for x in s {
        for &t in &x.torques {
            torque_range[0] = torque_range[0].min(t);
            torque_range[1] = torque_range[1].max(t);
        }
        for &t in &x.bias_torques {
            bias_torque_range[0] = bias_torque_range[0].min(t);
            bias_torque_range[1] = bias_torque_range[1].max(t);
        }
        for &f in &x.tensions {
            min_tension = min_tension.min(f);
        }
        for &v in &x.voltages {
            max_abs_voltage = max_abs_voltage.max(v.abs());
        }
    }
    let summary = TrackingSummary {
        samples: s.len(),
        duration: s.last().map(|x| x.t).unwrap_or(0.0),
        settle_band,
        radial_settle_time: settle_time(s, settle_band, |x| x.radial_error),
        tracking_settle_time: settle_time(s, settle_band, |x| x.tracking_error),
        max_radial_error: s.iter().map(|x| x.radial_error.abs()).fold(0.0, f64::max),
        steady_radial_error: second
            .iter()
            .map(|x| x.radial_error.abs())
            .fold(0.0, f64::max),
        // |q - c| = R + radial error.
        steady_radius: match run.circle_radius {
            Some(r) if !second.is_empty() => {
                r + second.iter().map(|x| x.radial_error).sum::<f64>() / second.len() as f64
            }
            _ => f64::NAN,
        },
        steady_tracking_error: second.iter().map(|x| x.tracking_error).fold(0.0, f64::max),
        torque_range,
        bias_torque_range,
        min_tension,
        max_abs_voltage,
    };
    let mut properties = vec![
        worst_margin(
            s,
            "torques_at_least_min",
            format!("every motor torque T_i >= T_min = {t_min} N m"),
            |x| x.torques.len(),
            |x, k| x.torques[k] - t_min,
            |x, k| x.torques[k],
        ),
        worst_margin(
            s,
            "tensions_positive",
            "every tendon tension f_i > 0 (taut)".into(),
            |x| x.tensions.len(),
            // Strictly positive: a zero margin fails.
            |x, k| {
                if x.tensions[k] > 0.0 {
                    x.tensions[k]
                } else {
                    -1.0
                }
            },
            |x, k| x.tensions[k],
        ),
        worst_margin(
            s,
            "voltages_within_limit",
            format!("every motor voltage |u_V| <= {} V", run.voltage_limit),
            |x| x.voltages.len(),
            |x, k| run.voltage_limit - x.voltages[k].abs(),
            |x, k| x.voltages[k],
        ),
    ];
    if t_max.is_finite() {
        properties.push(worst_margin(
            s,
            "torques_at_most_max",
            format!("every motor torque T_i <= T_max = {t_max} N m"),
            |x| x.torques.len(),
            |x, k| t_max - x.torques[k],
            |x, k| x.torques[k],
        ));
    }
    properties.push(PropertyCheck {
        name: "allocation_feasible".into(),
        statement: format!(
            "every allocation produced the law's wrench within [T_min, T_max] ({} of {} calls did not)",
            run.allocation_violations, run.allocation_calls
        ),
        holds: run.allocation_violations == 0,
        worst: run.allocation_violations as f64,
        at_t: f64::NAN,
        index: 0,
        at_q: [f64::NAN; 2],
    });
    let last = s.last();
    properties.push(PropertyCheck {
        name: "run_completed".into(),
        statement: format!("the run reaches its end time ({})", run.end.reason),
        holds: run.end.completed,
        worst: summary.duration,
        at_t: summary.duration,
        index: 0,
        at_q: last.map(|x| x.q).unwrap_or([f64::NAN; 2]),
    });
    LoopCheck {
        summary,
        properties,
    }
}
