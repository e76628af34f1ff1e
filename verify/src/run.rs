//! Closed-loop runs of a tendon-positioner setup: its law and allocation on its plant,
//! simulated, and the per-sample record the checks and a report read.

use agon_plant::sim::{simulate, Method, SimOptions, SimStatus};
use agon_plant::tendon::{StiffTendonDynamics, LEFT_WORKSPACE};
use agon_plant::{DcMotor, NaturalSystem, PlantError, PlantModel, StiffTendonPositioner};
use agon_synth::{Reference, StiffTendonController, VelocityFilter};
use serde::Serialize;

use crate::error::{Result, VerifyError};
use crate::filtered::{FilteredController, FilteredDynamics};
use crate::setup::{IntegratorKind, Setup};

/// One output sample of a closed-loop run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoopSample {
    /// Time (s).
    pub t: f64,
    /// Workpiece position (m).
    pub q: [f64; 2],
    /// Workpiece velocity (m/s).
    pub qd: [f64; 2],
    /// Reference position (m).
    pub q_ref: [f64; 2],
    /// Radial error `|q - c| - R` (m) for a circle, else `|q - q_ref|`.
    pub radial_error: f64,
    /// Tracking error `|q - q_ref|` (m).
    pub tracking_error: f64,
    /// Motor torques (N m), from the design's allocation.
    pub torques: Vec<f64>,
    /// The thesis's bias allocation [Y97 (3.6)] of the same wrench at the same
    /// state (N m): the baseline, not applied to the plant.
    pub bias_torques: Vec<f64>,
    /// Tendon tensions (N).
    pub tensions: Vec<f64>,
    /// Motor voltages (V).
    pub voltages: Vec<f64>,
}

/// How a closed-loop run ended, in words a report can print.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunEnd {
    /// Whether the run reached the end time.
    pub completed: bool,
    /// What happened otherwise.
    pub reason: String,
}

/// A simulated closed loop.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClosedLoopRun {
    /// Samples on the output grid.
    pub samples: Vec<LoopSample>,
    /// How it ended.
    pub end: RunEnd,
    /// Allocation calls (at every integrator stage).
    pub allocation_calls: usize,
    /// Allocation calls that could not produce the wrench within the bounds
    /// (reported, never clipped silently).
    pub allocation_violations: usize,
    /// Torque bounds `[T_min, T_max]` (N m).
    pub torque_bounds: [f64; 2],
    /// Motor voltage limit (V).
    pub voltage_limit: f64,
    /// Right-hand-side evaluations.
    pub rhs_evals: usize,
    /// Radius of the reference circle (m), when the reference is one.
    pub circle_radius: Option<f64>,
}

/// Simulates a stiff-tendon setup: its law and allocation on its plant, from its
/// initial state, with its integrator (docs/models.md 2.1, 4.3).
///
/// # Errors
/// [`PlantError::InvalidOptions`] for a plant that is not a stiff tendon rig; the
/// law's, the allocation's, the model's and the simulator's errors for malformed
/// input, each as its own type.
pub fn run_closed_loop(setup: &Setup) -> Result<ClosedLoopRun> {
    run_with(setup, None)
}

/// [`run_closed_loop`] with the law fed the filtered velocities
/// `vhat = b s / (s + a) q` of [`VelocityFilter`] [Y97 (4.9)-(4.13)] instead of the
/// true `qd` (docs/models.md 4.6): the filter's states are integrated with the plant
/// from `vhat(0) = qd0`, and the record shows the true motion (docs/experiments.md Y3).
///
/// # Errors
/// As [`run_closed_loop`].
pub fn run_closed_loop_filtered(setup: &Setup, filter: &VelocityFilter) -> Result<ClosedLoopRun> {
    run_with(setup, Some(filter))
}

fn run_with(setup: &Setup, filter: Option<&VelocityFilter>) -> Result<ClosedLoopRun> {
    let PlantModel::TendonStiff(model) = &setup.plant else {
        return Err(VerifyError::Plant(PlantError::InvalidOptions {
            what: "plant.kind".into(),
            reason: "closed loops are simulated for stiff tendon rigs (kind = \"tendon-stiff\"); elastic rigs and chains are models only (agon plant eval) in this version".into(),
        }));
    };
    let truth =
        match &setup.truth {
            None => model,
            Some(PlantModel::TendonStiff(t)) if t.n_tendons() == model.n_tendons() => t,
            Some(_) => return Err(VerifyError::Plant(PlantError::InvalidOptions {
                what: "truth".into(),
                reason:
                    "the simulated plant must be a stiff tendon rig with the model's tendon count"
                        .into(),
            })),
        };
    let c = &setup.controller;
    let mut ctrl = StiffTendonController::new(model, c, &setup.reference)?;
    let dynamics = StiffTendonDynamics { model: truth };
    let s = &setup.simulation;
    let method = match s.integrator {
        IntegratorKind::Rk4 { step } => Method::Rk4 { h: step },
        IntegratorKind::Dopri5 { rtol, atol } => {
            let mut o = agon_plant::sim::Dopri5Options::new(rtol, atol);
            // A design run is short but fast (20 Hz loops): allow many steps.
            o.max_steps = 10_000_000;
            Method::Dopri5(o)
        }
    };
    let mut opts = SimOptions::new(0.0, s.duration, s.output_step, method);
    opts.control = s.control;
    let mut x0: Vec<f64> = setup.q0.iter().chain(&setup.qd0).copied().collect();
    let simulated = match filter {
        None => simulate(&dynamics, &mut ctrl, &x0, &opts),
        Some(&filter) => {
            let nq = model.nq();
            for k in 0..nq {
                x0.push(filter.initial_state(setup.q0[k], setup.qd0[k]));
            }
            let fd = FilteredDynamics {
                inner: &dynamics,
                nq,
                filter,
            };
            let mut fc = FilteredController {
                inner: &mut ctrl,
                nq,
                filter,
                seen: vec![0.0; 2 * nq],
            };
            simulate(&fd, &mut fc, &x0, &opts)
        }
    };
    let traj = match simulated {
        Ok(traj) => traj,
        // The law's or allocation's own error, not the simulator's word for it.
        Err(e) => {
            return Err(ctrl
                .take_failure()
                .map_or(VerifyError::Plant(e), VerifyError::Synth))
        }
    };
    let end = match &traj.status {
        SimStatus::Completed => RunEnd {
            completed: true,
            reason: "completed".into(),
        },
        SimStatus::StoppedByEvent { name, t, .. } => RunEnd {
            completed: false,
            reason: format!("stopped at t = {t:.4} s: {name}"),
        },
        SimStatus::NonFinite { t } => RunEnd {
            completed: false,
            reason: diverged_at(*t, traj.x_final()),
        },
        other => RunEnd {
            completed: false,
            reason: format!("{other:?}"),
        },
    };
    let (calls, violations) = (ctrl.calls, ctrl.bound_violations);
    let samples = record(
        truth,
        &setup.motor,
        &setup.reference,
        &traj,
        &mut ctrl,
        end.completed,
    )?;
    Ok(ClosedLoopRun {
        samples,
        end,
        allocation_calls: calls,
        allocation_violations: violations,
        torque_bounds: c.torque_bounds,
        voltage_limit: setup.motor.voltage_limit,
        rhs_evals: traj.stats.rhs_evals,
        circle_radius: match setup.reference {
            Reference::Circle { radius, .. } => Some(radius),
            _ => None,
        },
    })
}

/// How a diverged run ended: the time of the last finite state, and that state.
fn diverged_at(t: f64, x: Option<&[f64]>) -> String {
    match x {
        Some([q0, q1, v0, v1, ..]) => format!(
            "diverged at t = {t:.4} s: the state became non-finite after q = ({q0:.4e}, {q1:.4e}) m, qd = ({v0:.4e}, {v1:.4e}) m/s (gains, friction or initial speed too large for the step, or the workpiece {LEFT_WORKSPACE})"
        ),
        _ => format!("diverged at t = {t:.4} s: the state became non-finite"),
    }
}

/// The samples of a run. A run that did not complete is recorded up to the first
/// sample that can no longer be evaluated (its state had begun to diverge).
fn record(
    model: &StiffTendonPositioner,
    motor: &DcMotor,
    reference: &Reference,
    traj: &agon_plant::sim::Trajectory,
    ctrl: &mut StiffTendonController<'_>,
    completed: bool,
) -> Result<Vec<LoopSample>> {
    let mut out = Vec::with_capacity(traj.len());
    for i in 0..traj.len() {
        match sample(model, motor, reference, traj, ctrl, i) {
            Ok(Some(s)) => out.push(s),
            Ok(None) => break,
            Err(_) if !completed => break,
            Err(e) => return Err(e),
        }
    }
    Ok(out)
}

fn sample(
    model: &StiffTendonPositioner,
    motor: &DcMotor,
    reference: &Reference,
    traj: &agon_plant::sim::Trajectory,
    ctrl: &mut StiffTendonController<'_>,
    i: usize,
) -> Result<Option<LoopSample>> {
    let (Some(x), Some(u)) = (traj.x_at(i), traj.u_at(i)) else {
        return Ok(None);
    };
    // x = (q, qd[, xi]) with nq = 2 entries each: the rig is planar, and a sample's
    // position fields are planar points.
    let (q, qd) = (&x[..2], &x[2..4]);
    if x.iter().chain(u).any(|v| !v.is_finite()) || model.check_configuration(q).is_err() {
        return Ok(None);
    }
    let t = traj.t[i];
    let qdd = model.acceleration(q, qd, u)?;
    let tensions = model.tensions(q, qd, qdd.as_slice(), u)?;
    let speeds = model.pulley_speeds(q, qd)?;
    let voltages = u
        .iter()
        .zip(&speeds)
        .map(|(&ti, &wi)| motor.voltage(ti, wi))
        .collect();
    let r = reference.at(t);
    let tracking_error = ((q[0] - r.q[0]).powi(2) + (q[1] - r.q[1]).powi(2)).sqrt();
    let radial_error = match reference {
        Reference::Circle { .. } => reference.radial_error(q),
        _ => tracking_error,
    };
    // The baseline the controller recorded when the simulator asked for this
    // sample's command; computed again only where it was not (sampled control).
    let bias_torques = match ctrl.recorded_baseline(i, t) {
        Some(b) if b.iter().all(|v| v.is_finite()) => b.to_vec(),
        _ => ctrl.bias_baseline(t, q, qd)?,
    };
    Ok(Some(LoopSample {
        t,
        q: [q[0], q[1]],
        qd: [qd[0], qd[1]],
        q_ref: [r.q[0], r.q[1]],
        radial_error,
        tracking_error,
        torques: u.to_vec(),
        bias_torques,
        tensions,
        voltages,
    }))
}
