//! Closed-loop runs of a tendon-positioner design: control law, allocation,
//! simulation, and the per-sample record a report and the checks read.

use agon_plant::sim::{simulate, Controller, Method, SimOptions, SimStatus};
use agon_plant::tendon::{StiffTendonDynamics, LEFT_WORKSPACE};
use agon_plant::{DcMotor, NaturalSystem, PlantError, StiffTendonPositioner};
use nalgebra::DVector;
use serde::Serialize;

use crate::allocation::{
    Allocation, AllocationStatus, Allocator, Method as AllocMethod, Objective, TorqueBounds,
};
use crate::bias_allocation::bias_allocation;
use crate::design::{AllocationKind, Design, IntegratorKind, PlantModel};
use crate::error::{Result, SynthError};
use crate::laws::{ControlLaw, LawWorkspace};
use crate::reference::{Reference, ReferencePoint};

/// The stiff-tendon controller: a law for the generalized force `w`, then the
/// allocation `r W(q) T = w`.
#[derive(Debug)]
pub struct StiffTendonController<'a> {
    model: &'a StiffTendonPositioner,
    law: Box<dyn ControlLaw>,
    trajectory: &'a Reference,
    point: ReferencePoint,
    allocation: AllocationKind,
    bounds: TorqueBounds,
    bias_torque: f64,
    allocator: Option<Allocator>,
    alloc_out: Allocation,
    ws: LawWorkspace,
    w: DVector<f64>,
    /// Allocation calls that could not produce the wrench within `[T_min, T_max]`:
    /// the bias method's bound violations, or the QP's infeasible wrenches (whose
    /// nearest feasible torques were applied). Never clipped silently.
    pub bound_violations: usize,
    /// Allocation calls.
    pub calls: usize,
}

impl<'a> StiffTendonController<'a> {
    /// A controller for `model` tracking `trajectory` with the design's law (built
    /// by [`crate::LawKind::build`]; PD+ gains are scaled by `M(q_d(0))`
    /// [Y97 (3.17)]) and allocation.
    ///
    /// # Errors
    /// The model's errors at `q_d(0)` (the reference must start in the
    /// workspace); the law's; [`SynthError::TorqueBounds`] for bounds that break the
    /// rule of [`TorqueBounds`]; the allocator's.
    pub fn new(
        model: &'a StiffTendonPositioner,
        controller: &crate::design::ControllerDesign,
        trajectory: &'a Reference,
    ) -> Result<Self> {
        let point = trajectory.at(0.0);
        model.check_configuration(&point.q)?;
        let law = controller.law.build(model, &controller.gains, trajectory)?;
        let n = model.n_tendons();
        let [t_min, t_max] = controller.torque_bounds;
        let bounds = TorqueBounds::uniform(n, t_min, t_max)?;
        let allocator = match controller.allocation {
            AllocationKind::Qp { torque_ref, .. } => {
                let objective = match torque_ref {
                    Some(t) => Objective::Reference(vec![t; n]),
                    None => Objective::MinNorm,
                };
                Some(Allocator::new(
                    model.params.pulley_radius,
                    bounds.clone(),
                    objective,
                )?)
            }
            _ => None,
        };
        Ok(Self {
            model,
            ws: law.workspace(),
            w: DVector::zeros(law.nq()),
            law,
            trajectory,
            point,
            allocation: controller.allocation,
            bounds,
            bias_torque: controller.bias_torque,
            allocator,
            alloc_out: Allocation::empty(),
            bound_violations: 0,
            calls: 0,
        })
    }

    /// The generalized force `w` the law asks for at `(t, q, qd)`.
    ///
    /// # Errors
    /// The model's errors for a bad state.
    pub fn wrench(&mut self, t: f64, q: &[f64], qd: &[f64]) -> Result<[f64; 2]> {
        self.law_wrench(t, q, qd)?;
        Ok([self.w[0], self.w[1]])
    }

    /// The thesis's bias allocation [Y97 (3.6)] of the law's wrench at `(t, q, qd)`:
    /// the baseline a report sets against the design's own allocation.
    ///
    /// # Errors
    /// The model's errors for a bad state.
    pub fn bias_baseline(&mut self, t: f64, q: &[f64], qd: &[f64]) -> Result<Vec<f64>> {
        self.law_wrench(t, q, qd)?;
        let b = self.model.geometry.structure_matrix(q)? * self.model.params.pulley_radius;
        let bias = vec![self.bias_torque; self.model.n_tendons()];
        Ok(bias_allocation(&b, self.w.as_slice(), &bias, Some(&self.bounds))?.torques)
    }

    /// Motor torques at `(t, q, qd)` and whether they produce the law's wrench
    /// within the bounds.
    ///
    /// # Errors
    /// The model's errors for a bad state.
    pub fn torques(&mut self, t: f64, q: &[f64], qd: &[f64]) -> Result<(Vec<f64>, bool)> {
        let mut out = vec![0.0; self.model.n_tendons()];
        let ok = self.torques_into(t, q, qd, &mut out)?;
        Ok((out, ok))
    }

    /// As [`StiffTendonController::torques`], into `out`: the QP path allocates
    /// nothing per call (the allocator's problem and buffers are reused).
    ///
    /// # Errors
    /// The model's errors for a bad state.
    pub fn torques_into(&mut self, t: f64, q: &[f64], qd: &[f64], out: &mut [f64]) -> Result<bool> {
        self.law_wrench(t, q, qd)?;
        if !self.w.iter().all(|v| v.is_finite()) {
            // The law's wrench overflowed (a diverging run): no torques exist.
            out.fill(f64::NAN);
            return Ok(false);
        }
        match self.allocation {
            AllocationKind::Bias { bias_torque } => {
                let b = self.model.geometry.structure_matrix(q)? * self.model.params.pulley_radius;
                let bias = vec![bias_torque; self.model.n_tendons()];
                let a = bias_allocation(&b, self.w.as_slice(), &bias, Some(&self.bounds))?;
                out.copy_from_slice(&a.torques);
                Ok(a.violations.is_empty())
            }
            AllocationKind::Qp { fast, .. } => {
                let method = if fast {
                    AllocMethod::Fast
                } else {
                    AllocMethod::Clarabel
                };
                let w = [self.w[0], self.w[1]];
                let Some(allocator) = self.allocator.as_mut() else {
                    return Err(SynthError::OutOfRange {
                        what: "controller.allocation".into(),
                        expected: "an allocator built for the QP allocation".into(),
                        got: f64::NAN,
                    });
                };
                allocator.allocate_at_into(
                    method,
                    &self.model.geometry,
                    q,
                    &w,
                    &mut self.alloc_out,
                )?;
                // An infeasible wrench applies the nearest feasible torques (within the
                // bounds) and is counted, never silently clipped.
                let torques = match &self.alloc_out.status {
                    AllocationStatus::Infeasible {
                        nearest_torques, ..
                    } => nearest_torques,
                    _ => &self.alloc_out.torques,
                };
                out.copy_from_slice(torques);
                Ok(self.alloc_out.is_feasible())
            }
        }
    }

    /// The control law this controller runs.
    pub fn law(&self) -> &dyn ControlLaw {
        self.law.as_ref()
    }

    fn law_wrench(&mut self, t: f64, q: &[f64], qd: &[f64]) -> Result<()> {
        self.trajectory.at_into(t, &mut self.point);
        self.law.wrench(
            self.model,
            q,
            qd,
            &self.point,
            &mut self.ws,
            self.w.as_mut_slice(),
        )
    }
}

impl Controller for StiffTendonController<'_> {
    fn nu(&self) -> usize {
        self.model.n_tendons()
    }

    fn control(&mut self, t: f64, x: &[f64], u: &mut [f64]) -> agon_plant::Result<()> {
        match self.torques_into(t, &x[..2], &x[2..], u) {
            Ok(ok) => {
                self.calls += 1;
                // A non-finite command ends the run (it diverged); it is not an
                // allocation's bound violation.
                if !ok && u.iter().all(|v| v.is_finite()) {
                    self.bound_violations += 1;
                }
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

/// Simulates a stiff-tendon design: its law and allocation on its plant, from its
/// initial state, with its integrator (docs/models.md 2.1, 4.3).
///
/// # Errors
/// [`SynthError::OutOfRange`] for a design that is not a stiff tendon rig; the
/// model's and the simulator's errors for malformed input.
pub fn run_stiff_design(design: &Design) -> Result<ClosedLoopRun> {
    let PlantModel::TendonStiff(model) = &design.plant else {
        return Err(SynthError::Plant(PlantError::InvalidOptions {
            what: "plant.kind".into(),
            reason: "closed loops are simulated for stiff tendon rigs (kind = \"tendon-stiff\"); elastic rigs and chains are models only (agon plant eval) in this version".into(),
        }));
    };
    let c = &design.controller;
    let mut ctrl = StiffTendonController::new(model, c, &design.trajectory)?;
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
            reason: diverged_at(*t, traj.x_final()),
        },
        other => RunEnd {
            completed: false,
            reason: format!("{other:?}"),
        },
    };
    let (calls, violations) = (ctrl.calls, ctrl.bound_violations);
    let samples = record(
        model,
        &design.motor,
        &design.trajectory,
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
        voltage_limit: design.motor.voltage_limit,
        rhs_evals: traj.stats.rhs_evals,
        circle_radius: match design.trajectory {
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
    if x.iter().chain(u).any(|v| !v.is_finite()) || model.check_configuration(&x[..2]).is_err() {
        return Ok(None);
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
        Reference::Circle { .. } => reference.radial_error(q),
        _ => tracking_error,
    };
    let bias_torques = ctrl.bias_baseline(t, q, qd)?;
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
