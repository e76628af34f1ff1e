//! Running a checked design: the one place that picks the closed-loop runner for the
//! design's plant kind and controller.

use agon_verify::{Simulation, VerifyError};

use crate::design::Design;
use crate::plan::Plan;

/// Simulates the design's closed loop and summarizes it for `agon simulate`.
///
/// # Errors
/// The runner's errors (a law that fails, a plant it cannot run).
pub fn simulate(design: &Design) -> Result<Simulation, VerifyError> {
    match &design.plan {
        Plan::Stiff => agon_verify::simulate_stiff(&design.setup),
        // The design's torque bounds: decentralized control neither allocates to them
        // nor clips, the figure shows where its torques go against them.
        Plan::Decentralized(s) => agon_verify::simulate_decentralized(s).map(|sim| {
            sim.with_torque_bounds(
                design.setup.controller.torque_bounds,
                "design bound, not enforced",
            )
        }),
        Plan::Elastic(s) => agon_verify::simulate_elastic(s),
        Plan::Arm(p) => agon_verify::simulate_arm(&p.setup()?),
    }
}

/// The target pose of an arm design ([`agon_verify::arm_target_pose`]): the design is
/// run once for the final `q` the damped-least-squares iteration starts from. `None`
/// for a plan that is not a chain's.
///
/// # Errors
/// The run's errors; the iteration's refusal of its inputs.
pub fn arm_target_pose(design: &Design) -> Result<Option<agon_verify::ArmTargetPose>, VerifyError> {
    let Plan::Arm(p) = &design.plan else {
        return Ok(None);
    };
    let setup = p.setup()?;
    let run = agon_verify::run_arm(&setup)?;
    agon_verify::arm_target_pose(&setup, &run).map(Some)
}

/// `agon verify` on a design: the stiff rig's properties ([`agon_verify::verify_setup`])
/// for a stiff design; for the other plans the model's properties and the `lyapunov`
/// property along the design's own run, from the runner's Lyapunov function
/// (decentralized control: the largest per-motor rise; the elastic rig: the slow and
/// boundary-layer function; a chain: the law's own `V`).
///
/// # Errors
/// A property that does not apply to the plan; the runs' errors.
pub fn verify(
    design: &Design,
    forces: Option<&agon_synth::WrenchSet>,
    o: &agon_verify::SuiteOptions,
) -> Result<Vec<agon_verify::PropertyReport>, VerifyError> {
    // The properties of the model alone (no design's law or allocation).
    let model_props = agon_verify::suite::applicable(&design.setup.plant, false);
    if matches!(design.plan, Plan::Stiff) {
        return agon_verify::verify_setup(&design.setup, forces, o);
    }
    for name in &o.only {
        if !model_props.contains(&name.as_str()) && name != "lyapunov" {
            return Err(VerifyError::InvalidOption {
                what: format!("property \"{name}\""),
                reason: format!(
                    "does not apply to {} designs: expected one of {}, lyapunov",
                    design.plan.name(),
                    model_props.join(", ")
                ),
            });
        }
    }
    let mut model_only = o.clone();
    model_only.only = if o.only.is_empty() {
        // observer-certificate only when asked for (it synthesizes or checks a gain).
        model_props
            .iter()
            .filter(|s| **s != "observer-certificate")
            .map(|s| (*s).to_string())
            .collect()
    } else {
        o.only
            .iter()
            .filter(|n| *n != "lyapunov")
            .cloned()
            .collect()
    };
    // An elastic design with an observer in the loop: the certificate is checked for the
    // design's own gain, not a freshly synthesized one.
    let design_gain = match &design.plan {
        Plan::Elastic(s) => match &s.observer {
            Some(obs) => Some(obs.gain(&s.plant)?),
            None => None,
        },
        _ => None,
    };
    let own_certificate =
        design_gain.is_some() && model_only.only.iter().any(|n| n == "observer-certificate");
    if own_certificate {
        model_only.only.retain(|n| n != "observer-certificate");
    }
    let mut out = if model_only.only.is_empty() {
        Vec::new()
    } else {
        agon_verify::verify_model(&design.setup.plant, &model_only)?
    };
    if let (true, Some(l), Plan::Elastic(s)) = (own_certificate, &design_gain, &design.plan) {
        let region = agon_verify::suite::observer_region(o.region.as_deref())?;
        out.push(
            agon_verify::property::observer_certificate::verify_observer_certificate(
                &s.plant,
                &region,
                Some(l),
                &o.sample,
            )?,
        );
    }
    if o.only.is_empty() || o.only.iter().any(|n| n == "lyapunov") {
        let tol = 1e-6;
        let report = match &design.plan {
            Plan::Stiff => return agon_verify::verify_setup(&design.setup, forces, o),
            Plan::Decentralized(s) => {
                let run = agon_verify::run_decentralized(s)?;
                let t: Vec<f64> = run.samples.iter().map(|x| x.t).collect();
                // The motor whose V rises most, relative to its start.
                let n = run.samples.first().map_or(0, |x| x.lyapunov.len());
                let mut worst: Option<agon_verify::PropertyReport> = None;
                for i in 0..n {
                    let v: Vec<f64> = run.samples.iter().map(|x| x.lyapunov[i]).collect();
                    let r = agon_verify::lyapunov_along_design_run(
                        &format!(
                            "motor {}'s V = z^T P z (F^T P + P F = -I, docs/models.md 4.5)",
                            i + 1
                        ),
                        &t,
                        &v,
                        tol,
                    );
                    let replace = match &worst {
                        None => true,
                        Some(w) => r.worst_value > w.worst_value,
                    };
                    if replace {
                        worst = Some(r);
                    }
                }
                match worst {
                    Some(w) => w,
                    None => agon_verify::lyapunov_along_design_run("V", &t, &[], tol),
                }
            }
            Plan::Elastic(s) => {
                let run = agon_verify::run_elastic(s)?;
                let t: Vec<f64> = run.samples.iter().map(|x| x.t).collect();
                let v: Vec<f64> = run.samples.iter().map(|x| x.lyapunov.v).collect();
                agon_verify::lyapunov_along_design_run(
                    "the composite law's V = V_s + V_f (docs/models.md 4.4)",
                    &t,
                    &v,
                    tol,
                )
            }
            Plan::Arm(p) => {
                let setup = p.setup()?;
                let run = agon_verify::run_arm(&setup)?;
                let t: Vec<f64> = run.samples.iter().map(|x| x.t).collect();
                let v: Vec<f64> = run.samples.iter().map(|x| x.v).collect();
                agon_verify::lyapunov_along_design_run(
                    &format!("the {} law's V (docs/models.md 4.1-4.2)", setup.law.name()),
                    &t,
                    &v,
                    tol,
                )
            }
        };
        out.push(report);
    }
    Ok(out)
}
