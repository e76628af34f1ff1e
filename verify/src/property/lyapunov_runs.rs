//! `lyapunov` along simulated runs: from sampled initial states, the law's Lyapunov
//! function never rises along the simulated closed loop by more than the integrator's
//! tolerance.

use agon_plant::PlantModel;
use agon_synth::{LawInput, StiffTendonController};

use super::{Counterexample, PropertyReport, Status};
use crate::error::Result;
use crate::run::run_closed_loop;
use crate::sampling::{Domain, Sampler};
use crate::setup::Setup;

/// The largest rise of `V` (relative to `V(t_0)`) seen: where and from which start.
struct Rise {
    rise: f64,
    t: f64,
    q0: Vec<f64>,
    qd0: Vec<f64>,
    q: [f64; 2],
    qd: [f64; 2],
}

/// Runs `setup` from `runs` initial states `(q0, qd0)` drawn (scrambled Sobol, `seed`)
/// from `q` and `qd` for `horizon` seconds, evaluates the law's `V(t, q, qd)` at every
/// output sample, and checks `V(t_k+1) <= V(t_k) + tol`, `tol = 1e-6 V(t_0)` (RK4's
/// local error at the design's step is far below it for a decrease that holds).
/// The worst rise is the counterexample: the run's start, the time and state.
///
/// # Errors
/// The runs' errors (a bad setup).
pub fn lyapunov_along_runs(
    setup: &Setup,
    domain: &Domain,
    runs: u64,
    horizon: f64,
    seed: u64,
) -> Result<Option<PropertyReport>> {
    let PlantModel::TendonStiff(plant) = &setup.plant else {
        return Ok(None);
    };
    let d = domain.dim();
    let (mut u, mut x) = (vec![0.0; d], vec![0.0; d]);
    let mut worst: Option<Rise> = None;
    let (mut evaluated, mut skipped) = (0u64, 0u64);
    let start = std::time::Instant::now();
    let mut samples = 0u64;
    for i in 0..runs.max(1) {
        Sampler::Sobol.unit_point(i, runs.max(1), seed, &mut u);
        domain.map_unit(&u, &mut x);
        if !domain.contains(&x) {
            skipped += 1;
            continue;
        }
        let mut s = setup.clone();
        s.q0 = x[..2].to_vec();
        s.qd0 = x[2..4].to_vec();
        s.simulation.duration = horizon.min(setup.simulation.duration);
        let run = run_closed_loop(&s)?;
        let ctrl = StiffTendonController::new(plant, &s.controller, &s.reference)?;
        let mut ws = ctrl.law().workspace();
        let mut prev: Option<f64> = None;
        let mut v0 = f64::NAN;
        for smp in &run.samples {
            let r = s.reference.at(smp.t);
            let input = LawInput {
                sys: plant,
                q: &smp.q,
                qd: &smp.qd,
                r: &r,
            };
            let Ok(l) = ctrl.law().lyapunov(&input, &mut ws) else {
                break;
            };
            samples += 1;
            if prev.is_none() {
                v0 = l.v;
            }
            if let Some(p) = prev {
                let rise = (l.v - p) / v0.abs().max(f64::MIN_POSITIVE);
                let larger = match &worst {
                    None => true,
                    Some(w) => rise > w.rise,
                };
                if larger {
                    worst = Some(Rise {
                        rise,
                        t: smp.t,
                        q0: s.q0.clone(),
                        qd0: s.qd0.clone(),
                        q: smp.q,
                        qd: smp.qd,
                    });
                }
            }
            prev = Some(l.v);
        }
        evaluated += 1;
    }
    let elapsed = start.elapsed().as_secs_f64();
    let tol = 1e-6;
    let mut details = serde_json::Map::new();
    details.insert("mode".into(), "along runs".into());
    details.insert("runs".into(), evaluated.into());
    details.insert(
        "horizon_s".into(),
        horizon.min(setup.simulation.duration).into(),
    );
    let mut report = PropertyReport {
        property: "lyapunov".into(),
        statement: format!(
            "along {evaluated} simulated runs from sampled initial states, the {} law's V never rises by more than {tol:e} V(0) between output samples",
            setup.controller.law.key()
        ),
        status: Status::Undecided,
        samples,
        skipped,
        worst_value: f64::NAN,
        margin: f64::NAN,
        counterexample: None,
        bounds: serde_json::Map::new(),
        seed,
        sampler: Sampler::Sobol,
        throughput_states_per_s: if elapsed > 0.0 { samples as f64 / elapsed } else { f64::NAN },
        worst_index: None,
        sample_margin: None,
        drawn: runs,
        shard: (0, 1),
        reason: None,
        details,
        map: None,
    };
    match worst {
        None => {
            report.reason = Some("no run produced two output samples".into());
        }
        Some(Rise {
            rise,
            t,
            q0,
            qd0,
            q,
            qd,
        }) => {
            report.status = if rise <= tol {
                Status::Holds
            } else {
                Status::Fails
            };
            report.worst_value = rise;
            report.margin = tol - rise;
            let mut point = serde_json::Map::new();
            point.insert("q0".into(), q0.into());
            point.insert("qd0".into(), qd0.into());
            point.insert("t".into(), t.into());
            point.insert("q".into(), q.to_vec().into());
            point.insert("qd".into(), qd.to_vec().into());
            report.counterexample = Some(Counterexample {
                point,
                margin: tol - rise,
                value: rise,
                index: None,
                component: None,
                rechecked: false,
            });
        }
    }
    Ok(Some(report))
}
