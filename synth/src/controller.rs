//! The stiff-tendon controller: a control law for the generalized force, then the torque
//! allocation `r W(q) T = w` (docs/models.md 4.3), with its typed configuration.

use agon_plant::tendon::{LengthFormula, TendonKinematics};
use agon_plant::{NaturalSystem, PlantError, StiffTendonPositioner};
use nalgebra::{DMatrix, DVector};

use crate::allocation::{
    Allocation, AllocationStatus, Allocator, Method as AllocMethod, Objective, TorqueBounds,
};
use crate::bias_allocation::{bias_allocation_into, BiasAllocation};
use crate::error::{Result, SynthError};
use crate::gains::PdGains;
use crate::laws::{ControlLaw, LawInput, LawKind, LawWorkspace};
use crate::reference::{Reference, ReferencePoint};

/// Torque allocation of a design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AllocationKind {
    /// [`crate::bias_allocation`] with the bias torque N (N m) for every motor.
    Bias {
        /// N (N m).
        bias_torque: f64,
    },
    /// The bounded QP [`crate::Allocator`] (docs/models.md 4.3), solved by Clarabel
    /// (`fast = false`) or by the exact 4-tendon active-set method (`fast = true`).
    Qp {
        /// Use the 4-tendon fast path.
        fast: bool,
        /// `T_ref` of `|T - T_ref|^2`, or `None` for `|T|^2`.
        torque_ref: Option<f64>,
    },
}

/// A checked controller.
#[derive(Debug, Clone, PartialEq)]
pub struct ControllerDesign {
    /// The law.
    pub law: LawKind,
    /// Its gains.
    pub gains: PdGains,
    /// The allocation.
    pub allocation: AllocationKind,
    /// Torque bounds `[T_min, T_max]` (N m) the allocation must respect, the same
    /// on every motor: checked by the rule of [`crate::allocation::TorqueBounds`]
    /// (and `T_max > T_min`) when the design is read; the closed loop turns them
    /// into a `TorqueBounds` once the tendon count is known.
    pub torque_bounds: [f64; 2],
    /// The bias torque N of the thesis's method, the baseline a report compares with.
    pub bias_torque: f64,
}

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
    /// Scratch of the bias allocation: `W(q)`, `B = r W(q)`, the bias vector and
    /// the result, reused at every call.
    bias: BiasScratch,
    /// Allocation calls that could not produce the wrench within `[T_min, T_max]`:
    /// the bias method's bound violations, or the QP's infeasible wrenches (whose
    /// nearest feasible torques were applied). Never clipped silently.
    pub bound_violations: usize,
    /// Allocation calls.
    pub calls: usize,
    /// The error that stopped a simulation, as the law or allocation gave it.
    failure: Option<SynthError>,
    /// At each output time (in the order the simulator recorded them): the time and
    /// the bias baseline of the wrench computed there, `n_tendons` torques each.
    baselines: Vec<(f64, Vec<f64>)>,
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
        controller: &ControllerDesign,
        trajectory: &'a Reference,
    ) -> Result<Self> {
        let point = trajectory.at(0.0);
        model.check_configuration(&point.q)?;
        let law = controller.law.build(model, &controller.gains, trajectory)?;
        // The rig's task position is its configuration: either space has dimension 2.
        let want = law.reference_space().dim(model.nq(), 2);
        if trajectory.dim() != want {
            return Err(SynthError::DimensionMismatch {
                what: format!("reference ({:?} space of the law)", law.reference_space()),
                expected: want.to_string(),
                got: trajectory.dim().to_string(),
            });
        }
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
            ws: LawWorkspace::for_system(model),
            w: DVector::zeros(law.nq()),
            bias: BiasScratch::new(n),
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
            failure: None,
            baselines: Vec::new(),
        })
    }

    /// The generalized force `w` the law asks for at `(t, q, qd)` (`nq` entries).
    ///
    /// # Errors
    /// The model's errors for a bad state.
    pub fn wrench(&mut self, t: f64, q: &[f64], qd: &[f64]) -> Result<&[f64]> {
        self.law_wrench(t, q, qd)?;
        Ok(self.w.as_slice())
    }

    /// The thesis's bias allocation [Y97 (3.6)] of the law's wrench at `(t, q, qd)`:
    /// the baseline a report sets against the design's own allocation.
    ///
    /// # Errors
    /// The model's errors for a bad state.
    pub fn bias_baseline(&mut self, t: f64, q: &[f64], qd: &[f64]) -> Result<Vec<f64>> {
        self.law_wrench(t, q, qd)?;
        self.bias_of_wrench(q, self.bias_torque)?;
        Ok(self.bias.out.torques.clone())
    }

    /// The bias baseline recorded at output time `t` (see
    /// [`StiffTendonController::control_at_output`]), if that time was recorded.
    pub fn recorded_baseline(&self, index: usize, t: f64) -> Option<&[f64]> {
        match self.baselines.get(index) {
            Some((tb, b)) if *tb == t => Some(b),
            _ => None,
        }
    }

    /// The bias allocation [Y97 (3.6)] with the bias `bias_torque` on every motor
    /// of the wrench last computed, at `q`, into `self.bias.out` (no allocation
    /// for the planar 4-tendon rig while the bounds hold, see
    /// [`bias_allocation_into`]).
    fn bias_of_wrench(&mut self, q: &[f64], bias_torque: f64) -> Result<()> {
        let s = &mut self.bias;
        let zero_rate = [0.0; 2];
        self.model.geometry.kinematics_into(
            q,
            &zero_rate,
            LengthFormula::SqrtSum,
            &mut s.kinematics,
        )?;
        // B = r W(q), entry by entry as `W * r`.
        s.b.copy_from(&s.kinematics.w);
        s.b *= self.model.params.pulley_radius;
        s.n.fill(bias_torque);
        bias_allocation_into(
            &s.b,
            self.w.as_slice(),
            &s.n,
            Some(&self.bounds),
            &mut s.out,
        )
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
        self.allocate_wrench(q, out)
    }

    /// As [`StiffTendonController::torques_into`] for the law's wrench plus `extra`
    /// (`nq` entries, in the law's units): `T` allocates `w(t, q, qd) + extra`. A
    /// composite law uses it to add a robustness term before the allocation
    /// (docs/models.md 4.4); `extra = 0` gives `torques_into`.
    ///
    /// # Errors
    /// As [`StiffTendonController::torques_into`], or an `extra` of the wrong length.
    pub fn torques_with_into(
        &mut self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        extra: &[f64],
        out: &mut [f64],
    ) -> Result<bool> {
        self.law_wrench(t, q, qd)?;
        crate::error::check_len("extra wrench", extra, self.w.len())?;
        for (w, e) in self.w.iter_mut().zip(extra) {
            *w += e;
        }
        self.allocate_wrench(q, out)
    }

    /// Allocates the wrench last computed (`self.w`) at `q` into `out`.
    fn allocate_wrench(&mut self, q: &[f64], out: &mut [f64]) -> Result<bool> {
        if !self.w.iter().all(|v| v.is_finite()) {
            // The law's wrench overflowed (a diverging run): no torques exist.
            out.fill(f64::NAN);
            return Ok(false);
        }
        match self.allocation {
            AllocationKind::Bias { bias_torque } => {
                self.bias_of_wrench(q, bias_torque)?;
                out.copy_from_slice(&self.bias.out.torques);
                Ok(self.bias.out.violations.is_empty())
            }
            AllocationKind::Qp { fast, .. } => {
                let method = if fast {
                    AllocMethod::Fast
                } else {
                    AllocMethod::Clarabel
                };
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
                    self.w.as_slice(),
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

    /// The law's or allocation's error that made a simulation stop (the simulator
    /// itself only sees that the controller failed), taken once.
    pub fn take_failure(&mut self) -> Option<SynthError> {
        self.failure.take()
    }

    /// The control law this controller runs.
    pub fn law(&self) -> &dyn ControlLaw {
        self.law.as_ref()
    }

    fn law_wrench(&mut self, t: f64, q: &[f64], qd: &[f64]) -> Result<()> {
        self.trajectory.at_into(t, &mut self.point);
        let at = LawInput {
            sys: self.model,
            q,
            qd,
            r: &self.point,
        };
        self.law.wrench(&at, &mut self.ws, self.w.as_mut_slice())
    }
}

/// Buffers of the bias allocation in a closed loop.
#[derive(Debug)]
struct BiasScratch {
    kinematics: TendonKinematics,
    /// `B = r W(q)` (2 x n_t).
    b: DMatrix<f64>,
    /// The bias vector `N`.
    n: Vec<f64>,
    out: BiasAllocation,
}

impl BiasScratch {
    fn new(n_tendons: usize) -> Self {
        Self {
            kinematics: TendonKinematics::new(n_tendons),
            b: DMatrix::zeros(2, n_tendons),
            n: vec![0.0; n_tendons],
            out: BiasAllocation {
                torques: Vec::with_capacity(n_tendons),
                violations: Vec::new(),
            },
        }
    }
}

impl agon_plant::sim::Controller for StiffTendonController<'_> {
    fn nu(&self) -> usize {
        self.model.n_tendons()
    }

    /// `x = (q, qd)` with `nq` entries each.
    fn control(&mut self, t: f64, x: &[f64], u: &mut [f64]) -> agon_plant::Result<()> {
        let (q, qd) = x.split_at(self.model.nq().min(x.len()));
        match self.torques_into(t, q, qd, u) {
            Ok(ok) => {
                self.calls += 1;
                // A non-finite command ends the run (it diverged); it is not an
                // allocation's bound violation.
                if !ok && u.iter().all(|v| v.is_finite()) {
                    self.bound_violations += 1;
                }
                Ok(())
            }
            Err(e) => command_failure(e, u, &mut self.failure, "the control law or the allocation"),
        }
    }

    /// As [`agon_plant::sim::Controller::control`], and records the bias baseline of
    /// the same wrench for the output sample (the law runs once per sample).
    fn control_at_output(&mut self, t: f64, x: &[f64], u: &mut [f64]) -> agon_plant::Result<()> {
        self.control(t, x, u)?;
        if self.w.iter().all(|v| v.is_finite()) {
            let q = &x[..self.model.nq().min(x.len())];
            if self.bias_of_wrench(q, self.bias_torque).is_ok() {
                // The sample's own copy: the recording allocates, the control path does not.
                self.baselines.push((t, self.bias.out.torques.clone()));
                return Ok(());
            }
        }
        self.baselines
            .push((t, vec![f64::NAN; self.model.n_tendons()]));
        Ok(())
    }
}

/// What a controller's error means to the simulator, the one rule of every closed loop:
/// outside the workspace the law is undefined, so the command is non-finite and the run
/// ends as an outcome (the workspace event says why); the model's other errors pass
/// through; the law's, allocation's or observer's own error is kept, typed, in
/// `failure` for the caller (the simulator's callback speaks `PlantError`), and the
/// simulator is told to stop, naming `what` failed.
///
/// # Errors
/// The model's error, or [`PlantError::Numerical`] for the controller's own.
pub fn command_failure(
    e: SynthError,
    u: &mut [f64],
    failure: &mut Option<SynthError>,
    what: &str,
) -> agon_plant::Result<()> {
    match e {
        SynthError::Plant(PlantError::OutsideWorkspace { .. }) => {
            u.fill(f64::NAN);
            Ok(())
        }
        SynthError::Plant(e) => Err(e),
        e => {
            *failure = Some(e);
            Err(PlantError::Numerical {
                what: "controller".into(),
                reason: format!("{what} failed"),
            })
        }
    }
}
