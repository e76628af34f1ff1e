//! Closed-loop runs of a tendon-positioner design: control law, allocation,
//! simulation, and the per-sample record a report and the checks read.

use agon_plant::sim::{simulate, Controller, Method, SimOptions, SimStatus};
use agon_plant::tendon::{StiffTendonDynamics, LEFT_WORKSPACE};
use agon_plant::{DcMotor, NaturalSystem, PlantError, StiffTendonPositioner};
use nalgebra::DVector;
use serde::Serialize;

use crate::bias_allocation::bias_allocation;
use crate::design::{AllocationKind, Design, IntegratorKind, LawKind, PlantModel};
use crate::error::{Result, SynthError};
use crate::gains::{scale_gains, PdGains, ScaledGains};
use crate::laws::{computed_torque, mass_matrix_at, pd_plus, LawWorkspace};
use crate::trajectory::Trajectory;

/// The stiff-tendon controller: a law for the generalized force `w`, then the
/// allocation `r W(q) T = w`.
#[derive(Debug)]
pub struct StiffTendonController<'a> {
    model: &'a StiffTendonPositioner,
    law: LawKind,
    gains: PdGains,
    scaled: ScaledGains,
    trajectory: &'a Trajectory,
    allocation: AllocationKind,
    bounds: [f64; 2],
    ws: LawWorkspace,
    w: DVector<f64>,
    /// Allocation calls whose torques left `[T_min, T_max]` (never clipped).
    pub bound_violations: usize,
    /// Allocation calls.
    pub calls: usize,
}

impl<'a> StiffTendonController<'a> {
    /// A controller for `model` tracking `trajectory`; PD+ gains are scaled by
    /// `M(q_d(0))` [Y97 (3.17)].
    ///
    /// # Errors
    /// The model's errors at `q_d(0)`.
    pub fn new(
        model: &'a StiffTendonPositioner,
        law: LawKind,
        gains: PdGains,
        trajectory: &'a Trajectory,
        allocation: AllocationKind,
        bounds: [f64; 2],
    ) -> Result<Self> {
        let m0 = mass_matrix_at(model, &trajectory.at(0.0).q)?;
        Ok(Self {
            model,
            law,
            gains,
            scaled: scale_gains(&gains, &m0),
            trajectory,
            allocation,
            bounds,
            ws: LawWorkspace::new(2),
            w: DVector::zeros(2),
            bound_violations: 0,
            calls: 0,
        })
    }

    /// The generalized force and motor torques at `(t, q, qd)`.
    ///
    /// # Errors
    /// The model's errors for a bad state.
    pub fn torques(&mut self, t: f64, q: &[f64], qd: &[f64]) -> Result<(Vec<f64>, bool)> {
        let r = self.trajectory.at(t);
        match self.law {
            LawKind::ComputedTorque => computed_torque(
                self.model,
                q,
                qd,
                &r,
                &self.gains,
                &mut self.ws,
                &mut self.w,
            )?,
            LawKind::PdPlus => pd_plus(
                self.model,
                q,
                qd,
                &r,
                &self.scaled,
                &mut self.ws,
                &mut self.w,
            )?,
        }
        let b = self.model.geometry.structure_matrix(q)? * self.model.params.pulley_radius;
        match self.allocation {
            AllocationKind::Bias { bias_torque } => {
                let bias = vec![bias_torque; self.model.n_tendons()];
                let a =
                    bias_allocation(&b, self.w.as_slice(), &bias, self.bounds[0], self.bounds[1])?;
                Ok((a.torques, a.violations.is_empty()))
            }
        }
    }
}

impl Controller for StiffTendonController<'_> {
    fn nu(&self) -> usize {
        self.model.n_tendons()
    }

    fn control(&mut self, t: f64, x: &[f64], u: &mut [f64]) -> agon_plant::Result<()> {
        match self.torques(t, &x[..2], &x[2..]) {
            Ok((torques, ok)) => {
                self.calls += 1;
                if !ok {
                    self.bound_violations += 1;
                }
                u.copy_from_slice(&torques);
                Ok(())
            }
            // Outside the workspace the law is undefined: a non-finite command
            // ends the run as an outcome (the workspace event says why).
            Err(SynthError::Plant(PlantError::OutsideWorkspace { .. })) => {
                u.fill(f64::NAN);
                Ok(())
            }
            Err(SynthError::Plant(e)) => Err(e),
            Err(e) => Err(PlantError::Numerical {
                what: "controller".into(),
                reason: e.to_string(),
            }),
        }
    }
}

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
    /// Motor torques (N m).
    pub torques: Vec<f64>,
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
    /// Allocation calls whose torques left the bounds (reported, not clipped).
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

/// Simulates a stiff-tendon design: its law and allocation on its plant, from its
/// initial state, with its integrator (MODELS.md 2.1, 4.3).
///
/// # Errors
/// [`SynthError::OutOfRange`] for a design that is not a stiff tendon rig; the
/// model's and the simulator's errors for malformed input.
pub fn run_stiff_design(design: &Design) -> Result<ClosedLoopRun> {
    let PlantModel::TendonStiff(model) = &design.plant else {
        return Err(SynthError::OutOfRange {
            what: "plant.kind".into(),
            expected: "\"tendon-stiff\": closed loops are simulated for stiff tendon rigs; elastic rigs and chains are models only (agon plant eval) in this version".into(),
            got: f64::NAN,
        });
    };
    let c = &design.controller;
    let mut ctrl = StiffTendonController::new(
        model,
        c.law,
        c.gains,
        &design.trajectory,
        c.allocation,
        c.torque_bounds,
    )?;
    let dynamics = StiffTendonDynamics { model };
    let s = &design.simulation;
    let method = match s.integrator {
        IntegratorKind::Rk4 { step } => Method::Rk4 { h: step },
        IntegratorKind::Dopri5 { rtol, atol } => {
            let mut o = agon_plant::sim::Dopri5Options::new(rtol, atol);
            // A design run is short but fast (20 Hz loops): allow many steps.
            o.max_steps = 10_000_000;
            Method::Dopri5(o)
        }
    };
    let opts = SimOptions::new(0.0, s.duration, s.output_step, method);
    let x0: Vec<f64> = design.q0.iter().chain(&design.qd0).copied().collect();
    let traj = simulate(&dynamics, &mut ctrl, &x0, &opts)?;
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
            reason: format!("stopped at t = {t:.4} s: non-finite state ({LEFT_WORKSPACE}?)"),
        },
        other => RunEnd {
            completed: false,
            reason: format!("{other:?}"),
        },
    };
    let samples = record(model, &design.motor, &design.trajectory, &traj)?;
    Ok(ClosedLoopRun {
        samples,
        end,
        allocation_calls: ctrl.calls,
        allocation_violations: ctrl.bound_violations,
        torque_bounds: c.torque_bounds,
        voltage_limit: design.motor.voltage_limit,
        rhs_evals: traj.stats.rhs_evals,
        circle_radius: match design.trajectory {
            Trajectory::Circle { radius, .. } => Some(radius),
            _ => None,
        },
    })
}

fn record(
    model: &StiffTendonPositioner,
    motor: &DcMotor,
    reference: &Trajectory,
    traj: &agon_plant::sim::Trajectory,
) -> Result<Vec<LoopSample>> {
    let mut out = Vec::with_capacity(traj.len());
    for i in 0..traj.len() {
        let (Some(x), Some(u)) = (traj.x_at(i), traj.u_at(i)) else {
            break;
        };
        if x.iter().chain(u).any(|v| !v.is_finite()) || model.check_configuration(&x[..2]).is_err()
        {
            break;
        }
        let t = traj.t[i];
        let (q, qd) = (&x[..2], &x[2..4]);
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
            Trajectory::Circle { .. } => reference.radial_error(q),
            _ => tracking_error,
        };
        out.push(LoopSample {
            t,
            q: [q[0], q[1]],
            qd: [qd[0], qd[1]],
            q_ref: [r.q[0], r.q[1]],
            radial_error,
            tracking_error,
            torques: u.to_vec(),
            tensions,
            voltages,
        });
    }
    Ok(out)
}
