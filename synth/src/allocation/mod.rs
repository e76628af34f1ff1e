//! Bounded torque allocation for tendon positioners: the minimum-norm (or weighted,
//! or reference-tracking) motor torques that produce a generalized force.
//!
//! ```text
//! minimize    (T - T_ref)^T D (T - T_ref)
//! subject to  r W(q) T = w,    T_min <= T <= T_max
//! ```
//!
//! - [`Allocator`]: built once per rig (pulley radius, [`TorqueBounds`],
//!   objective). It owns the Clarabel problem structure and all scratch memory;
//!   each call only overwrites what changes with `q` and `w`.
//! - [`Method`]: the QP through Clarabel (any tendon count), the exact
//!   active-set fast path for four tendons, or the thesis's bias allocation
//!   [Y97 (3.6)], all returning the same [`Allocation`].
//! - When no torques satisfy the bounds, the outcome is
//!   [`AllocationStatus::Infeasible`] with the nearest producible wrench, never
//!   an error and never a silent clip.
//!
//! # References
//! docs/models.md 4.3; [Y97] eq. (3.6); P. Goulart, Y. Chen, "Clarabel: An
//! interior-point solver for conic programs with quadratic objectives",
//! arXiv:2405.12762 (2024).

mod clarabel;
mod fast;
mod kkt;
mod nearest;

use agon_plant::tendon::LengthFormula;
use agon_plant::{TendonGeometry, TendonKinematics};
use nalgebra::DMatrix;
use serde::Serialize;

use crate::bias_allocation::bias_allocation;
use crate::error::{check_len, Result, SynthError};
pub use crate::torque_bounds::{BoundViolation, TorqueBounds};

use self::clarabel::ClarabelQp;
use self::nearest::NearestQp;

/// A torque is reported at a bound when it lies within
/// `ACTIVE_TOL * (1 + |bound|)` of it.
pub const ACTIVE_TOL: f64 = 1e-9;

/// Which algorithm computes the torques.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Method {
    /// The QP solved by Clarabel (any tendon count), polished to the exact
    /// optimum and certified by its KKT residual (else [`AllocationStatus::Unpolished`]).
    Clarabel,
    /// The exact active-set enumeration for four tendons (2-D null space);
    /// same QP, same answer, allocation-free on feasible instances.
    Fast,
    /// The thesis baseline `T = B^+ w + (I - B^+ B) N` with the bias `n` on
    /// every motor [Y97 (3.6)]; bound violations are listed, not prevented.
    Bias {
        /// The bias torque `N_i` (N m), the same for every motor.
        n: f64,
    },
}

/// The cost the allocation minimizes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum Objective {
    /// `|T|^2`, the minimum-norm allocation.
    MinNorm,
    /// `|T - T_ref|^2`.
    Reference(Vec<f64>),
    /// `(T - T_ref)^T D (T - T_ref)` with `D = diag(weights)`, every weight > 0.
    Weighted {
        /// Diagonal of `D`.
        weights: Vec<f64>,
        /// `T_ref` (N m).
        reference: Vec<f64>,
    },
}

/// Where a motor's torque sits relative to its bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum BoundActivity {
    /// Strictly between the bounds.
    Free,
    /// At `T_min` (within [`ACTIVE_TOL`]).
    AtLower,
    /// At `T_max` (within [`ACTIVE_TOL`]).
    AtUpper,
}

/// Whether the requested wrench could be produced.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub enum AllocationStatus {
    /// `r W T = w` holds with `T` inside its bounds (or, for [`Method::Bias`],
    /// the equation holds and `bound_violations` lists what the bounds say).
    Ok,
    /// No `T` within the bounds produces `w`: the wrench is outside the
    /// feasible set at this `q`. The evidence is the least-squares solution of
    /// `min |r W T - w|^2` over the bounds.
    Infeasible {
        /// The nearest producible generalized force `r W T*` (N m).
        nearest_wrench: [f64; 2],
        /// Torques `T*` that produce it (N m), all within their bounds.
        nearest_torques: Vec<f64>,
        /// `|r W T* - w|`, the distance from `w` to the feasible set (N m).
        violation_norm: f64,
    },
    /// Clarabel solved the QP but its solution could not be polished to a
    /// certified optimum: the torques (its iterate, clamped into the bounds)
    /// produce the wrench only approximately and may miss the optimum by about
    /// the KKT residual. `Ok` from the QP paths means the KKT residual is at most
    /// `1e-12` times the problem's torque scale.
    Unpolished {
        /// The natural KKT residual of the torques (N m): the largest of the
        /// equality residual `|W T - w / r|`, the bound violation and the
        /// complementarity/multiplier-sign residual `|T_j - clamp(T_j - mu_j)|`.
        kkt_residual: f64,
    },
    /// Clarabel stopped without a solution or an infeasibility certificate
    /// (iteration limit, numerical trouble), and its last iterate could not be
    /// polished to a certified optimum; the torques are that iterate.
    NotSolved {
        /// Clarabel's `SolverStatus`, as text.
        solver_status: String,
    },
}

/// Motor torques for one generalized force, and how they were obtained.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Allocation {
    /// Motor torques `T` (N m). For an infeasible wrench: the nearest torques.
    pub torques: Vec<f64>,
    /// Tendon tensions at rest `f = T / r` (N).
    pub tensions: Vec<f64>,
    /// Whether the wrench was produced.
    pub status: AllocationStatus,
    /// Per motor: free, at its lower or at its upper bound.
    pub active: Vec<BoundActivity>,
    /// Interior-point iterations (0 for the fast path and the bias method).
    pub solver_iterations: u32,
    /// `|r W T - w|` (N m).
    pub residual: f64,
    /// Bounds the torques violate; always empty for the QP paths (only
    /// [`Method::Bias`] can violate them).
    pub bound_violations: Vec<BoundViolation>,
}

impl Allocation {
    /// An empty allocation to be filled by [`Allocator::allocate_into`].
    pub fn empty() -> Self {
        Self {
            torques: Vec::new(),
            tensions: Vec::new(),
            status: AllocationStatus::Ok,
            active: Vec::new(),
            solver_iterations: 0,
            residual: 0.0,
            bound_violations: Vec::new(),
        }
    }

    /// Whether the wrench was produced within the bounds: status `Ok` (or
    /// `Unpolished`, whose torques are within the bounds and produce the wrench
    /// to about the KKT residual) and no bound violations.
    pub fn is_feasible(&self) -> bool {
        matches!(
            self.status,
            AllocationStatus::Ok | AllocationStatus::Unpolished { .. }
        ) && self.bound_violations.is_empty()
    }
}

/// A torque allocator for one rig: pulley radius, per-motor [`TorqueBounds`]
/// (their length is the tendon count) and the objective, with the QP structure
/// and scratch memory.
///
/// ```text
/// T = argmin (T - T_ref)^T D (T - T_ref)   s.t.  r W T = w,  T_min <= T <= T_max
/// ```
///
/// The equality is passed to Clarabel scaled by `1/r` (`W T = w / r`, unit
/// columns) and the objective by `1 / max D`; neither changes the minimizer.
/// Clarabel's data are updated in place (`update_A`, `update_b`, `update_q`)
/// with presolve disabled, so a call rebuilds nothing; the interior-point
/// solution is then polished to the exact optimum by a semismooth Newton
/// iteration on the two-variable dual, started from Clarabel's multipliers, and
/// certified by its KKT residual (status `Ok`); a point that cannot be
/// certified is [`AllocationStatus::Unpolished`] with that residual.
///
/// # Errors
/// See [`Allocator::new`] and [`Allocator::allocate`].
///
/// # Examples
/// ```
/// use agon_plant::TendonGeometry;
/// use agon_synth::allocation::{Allocator, AllocationStatus, Objective, TorqueBounds};
/// // The thesis rig at the origin with pretension 0.055 N m and no wrench:
/// // every motor holds the bias torque of [Y97 (3.6)].
/// let g = TendonGeometry::square(0.08).unwrap();
/// let bounds = TorqueBounds::uniform(4, 0.055, 1.0).unwrap();
/// let mut alloc = Allocator::new(0.01, bounds, Objective::MinNorm).unwrap();
/// let a = alloc.allocate_at(&g, &[0.0, 0.0], &[0.0, 0.0]).unwrap();
/// assert_eq!(a.status, AllocationStatus::Ok);
/// assert!(a.torques.iter().all(|t| (t - 0.055).abs() < 1e-12));
/// ```
///
/// # References
/// docs/models.md 4.3; [Y97] eq. (3.6) (the baseline it replaces); Goulart & Chen
/// 2024, arXiv:2405.12762 (Clarabel).
#[derive(Debug)]
pub struct Allocator {
    nt: usize,
    r: f64,
    bounds: TorqueBounds,
    weights: Vec<f64>,
    t_ref: Vec<f64>,
    qp: ClarabelQp,
    nearest: Option<NearestQp>,
    /// `l`, `W(q)` (and an unused `Wdot`) scratch for [`Allocator::allocate_at`].
    kinematics: TendonKinematics,
}

impl Allocator {
    /// An allocator for one motor per entry of `bounds` (at least 3) on pulleys
    /// of radius `pulley_radius`; the bounds were checked when they were built
    /// (`T_max` may be `+inf`).
    ///
    /// # Errors
    /// [`SynthError::DimensionMismatch`] for weight or reference vectors of the
    /// wrong length or fewer than 3 tendons, [`SynthError::NonFinite`] for NaN
    /// or infinite `T_ref` entries, [`SynthError::OutOfRange`] for a
    /// non-positive radius or weight.
    pub fn new(pulley_radius: f64, bounds: TorqueBounds, objective: Objective) -> Result<Self> {
        let n_tendons = bounds.n_motors();
        if n_tendons < 3 {
            return Err(SynthError::DimensionMismatch {
                what: "number of tendons".into(),
                expected: "at least 3".into(),
                got: n_tendons.to_string(),
            });
        }
        crate::error::check_positive("pulley radius r", pulley_radius)?;
        let (weights, t_ref) = match objective {
            Objective::MinNorm => (vec![1.0; n_tendons], vec![0.0; n_tendons]),
            Objective::Reference(t_ref) => (vec![1.0; n_tendons], t_ref),
            Objective::Weighted { weights, reference } => (weights, reference),
        };
        check_len("weights D", &weights, n_tendons)?;
        for (i, &d) in weights.iter().enumerate() {
            crate::error::check_positive(&format!("weight D[{i}]"), d)?;
        }
        check_len("T_ref", &t_ref, n_tendons)?;
        let qp = ClarabelQp::new(bounds.lower(), bounds.upper(), &weights, &t_ref)?;
        Ok(Self {
            nt: n_tendons,
            r: pulley_radius,
            bounds,
            weights,
            t_ref,
            qp,
            nearest: None,
            kinematics: TendonKinematics::new(n_tendons),
        })
    }

    /// The same bounds `[t_min, t_max]` on every motor and the minimum-norm objective.
    ///
    /// # Errors
    /// [`SynthError::TorqueBounds`] as [`TorqueBounds::uniform`]; then as [`Allocator::new`].
    pub fn uniform(n_tendons: usize, pulley_radius: f64, t_min: f64, t_max: f64) -> Result<Self> {
        let bounds = TorqueBounds::uniform(n_tendons, t_min, t_max)?;
        Self::new(pulley_radius, bounds, Objective::MinNorm)
    }

    /// Number of motors.
    pub fn n_tendons(&self) -> usize {
        self.nt
    }

    /// Pulley radius `r` (m).
    pub fn pulley_radius(&self) -> f64 {
        self.r
    }

    /// The torque bounds.
    pub fn bounds(&self) -> &TorqueBounds {
        &self.bounds
    }

    /// Lower torque bounds (N m).
    pub fn t_min(&self) -> &[f64] {
        self.bounds.lower()
    }

    /// Upper torque bounds (N m).
    pub fn t_max(&self) -> &[f64] {
        self.bounds.upper()
    }

    /// Replaces `T_ref` (e.g. with the previous sample's torques) without
    /// rebuilding anything.
    ///
    /// # Errors
    /// Wrong length or non-finite entries.
    pub fn set_reference(&mut self, t_ref: &[f64]) -> Result<()> {
        check_len("T_ref", t_ref, self.nt)?;
        self.t_ref.copy_from_slice(t_ref);
        self.qp.set_reference(&self.weights, &self.t_ref)
    }

    /// The QP allocation (Clarabel path) for a structure matrix `W` (2 x n_t,
    /// the unit tendon directions) and a generalized force `w = r W T` (N m).
    ///
    /// `minimize (T - T_ref)^T D (T - T_ref)  s.t.  r W T = w,  T_min <= T <= T_max`.
    ///
    /// # Errors
    /// [`SynthError::DimensionMismatch`] for `W` not 2 x n_t or `w` not of
    /// length 2; [`SynthError::NonFinite`] for NaN or infinite entries.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::DMatrix;
    /// use agon_synth::allocation::Allocator;
    /// // Thesis rig at the origin: W = [[-1, 0, 1, 0], [0, -1, 0, 1]], r = 0.01.
    /// let w_mat = DMatrix::from_row_slice(2, 4, &[-1.0, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 1.0]);
    /// let mut alloc = Allocator::uniform(4, 0.01, 0.01, 1.0).unwrap();
    /// // w = (1e-3, 0) N m: motor 3 pulls 0.1 N m more than motor 1.
    /// let a = alloc.allocate(&w_mat, &[1e-3, 0.0]).unwrap();
    /// assert!((a.torques[2] - a.torques[0] - 0.1).abs() < 1e-12);
    /// assert!((a.torques[0] - 0.01).abs() < 1e-12);
    /// ```
    ///
    /// # References
    /// docs/models.md 4.3; Goulart & Chen 2024, arXiv:2405.12762.
    pub fn allocate(&mut self, structure: &DMatrix<f64>, w: &[f64]) -> Result<Allocation> {
        self.allocate_with(Method::Clarabel, structure, w)
    }

    /// [`Allocator::allocate`] with `W = W(q)` computed from the rig's geometry.
    ///
    /// # Errors
    /// As [`Allocator::allocate`], plus [`SynthError::Plant`] (wrapping
    /// `PlantError::OutsideWorkspace`) when `q` is outside the workspace, and
    /// [`SynthError::DimensionMismatch`] when the geometry has another tendon count.
    pub fn allocate_at(
        &mut self,
        geometry: &TendonGeometry,
        q: &[f64],
        w: &[f64],
    ) -> Result<Allocation> {
        let mut out = Allocation::empty();
        self.allocate_at_into(Method::Clarabel, geometry, q, w, &mut out)?;
        Ok(out)
    }

    /// [`Allocator::allocate_with`] with `W = W(q)` from the geometry, writing
    /// into `out` (its vectors are reused, so feasible calls allocate nothing
    /// on the fast path).
    ///
    /// # Errors
    /// As [`Allocator::allocate_at`].
    pub fn allocate_at_into(
        &mut self,
        method: Method,
        geometry: &TendonGeometry,
        q: &[f64],
        w: &[f64],
        out: &mut Allocation,
    ) -> Result<()> {
        if geometry.n_tendons() != self.nt {
            return Err(SynthError::DimensionMismatch {
                what: "geometry (number of tendons)".into(),
                expected: self.nt.to_string(),
                got: geometry.n_tendons().to_string(),
            });
        }
        let mut k = std::mem::take(&mut self.kinematics);
        let res = match geometry.kinematics_into(q, &[0.0, 0.0], LengthFormula::Hypot, &mut k) {
            Ok(()) => self.allocate_into(method, &k.w, w, out),
            Err(e) => Err(e.into()),
        };
        self.kinematics = k;
        res
    }

    /// The allocation by the chosen [`Method`], in the common [`Allocation`] shape,
    /// so the QP, the fast path and the thesis baseline can be compared on the
    /// same inputs.
    ///
    /// # Errors
    /// As [`Allocator::allocate`]; [`Method::Fast`] also needs `n_t = 4`
    /// ([`SynthError::DimensionMismatch`] otherwise); [`Method::Bias`] needs a
    /// finite bias.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::DMatrix;
    /// use agon_synth::allocation::{Allocator, Method};
    /// let w_mat = DMatrix::from_row_slice(2, 4, &[-1.0, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 1.0]);
    /// let mut alloc = Allocator::uniform(4, 0.01, 0.01, 1.0).unwrap();
    /// // The bias method with N = 0.01 needs a negative torque for w = (4e-4, 0) ...
    /// let bias = alloc.allocate_with(Method::Bias { n: 0.01 }, &w_mat, &[4e-4, 0.0]).unwrap();
    /// assert!((bias.torques[0] - (-0.01)).abs() < 1e-12);
    /// assert_eq!(bias.bound_violations.len(), 1);
    /// // ... the QP keeps every torque at or above T_min.
    /// let qp = alloc.allocate_with(Method::Fast, &w_mat, &[4e-4, 0.0]).unwrap();
    /// assert!((qp.torques[0] - 0.01).abs() < 1e-12 && (qp.torques[2] - 0.05).abs() < 1e-12);
    /// ```
    ///
    /// # References
    /// [Y97] eq. (3.6); docs/models.md 4.3.
    pub fn allocate_with(
        &mut self,
        method: Method,
        structure: &DMatrix<f64>,
        w: &[f64],
    ) -> Result<Allocation> {
        let mut out = Allocation::empty();
        self.allocate_into(method, structure, w, &mut out)?;
        Ok(out)
    }

    /// [`Allocator::allocate_with`] writing into `out`, reusing its vectors.
    ///
    /// # Errors
    /// As [`Allocator::allocate_with`].
    pub fn allocate_into(
        &mut self,
        method: Method,
        structure: &DMatrix<f64>,
        w: &[f64],
        out: &mut Allocation,
    ) -> Result<()> {
        self.check_inputs(structure, w)?;
        let wv = [w[0], w[1]];
        match method {
            Method::Clarabel => self.solve_clarabel(structure, wv, out)?,
            Method::Fast => self.solve_fast(structure, wv, out)?,
            Method::Bias { n } => self.solve_bias(structure, wv, n, out)?,
        }
        self.finish(structure, wv, out);
        Ok(())
    }

    fn check_inputs(&self, structure: &DMatrix<f64>, w: &[f64]) -> Result<()> {
        if structure.nrows() != 2 || structure.ncols() != self.nt {
            return Err(SynthError::DimensionMismatch {
                what: "structure matrix W".into(),
                expected: format!("2x{}", self.nt),
                got: format!("{}x{}", structure.nrows(), structure.ncols()),
            });
        }
        if let Some(&value) = structure.iter().find(|x| !x.is_finite()) {
            return Err(SynthError::NonFinite {
                what: "structure matrix W".into(),
                value,
            });
        }
        check_len("w (generalized force)", w, 2)
    }

    fn solve_clarabel(
        &mut self,
        structure: &DMatrix<f64>,
        w: [f64; 2],
        out: &mut Allocation,
    ) -> Result<()> {
        let v = [w[0] / self.r, w[1] / self.r];
        let outcome = self.qp.solve(structure, v, &mut out.torques)?;
        out.solver_iterations = outcome.iterations;
        out.status = AllocationStatus::Ok;
        let failed = match outcome.kind {
            self::clarabel::OutcomeKind::Infeasible => return self.nearest_into(structure, w, out),
            self::clarabel::OutcomeKind::Solved => None,
            self::clarabel::OutcomeKind::Failed(status) => Some(status),
        };
        // Solved or not, a certified KKT point is the optimum.
        let qp = kkt::Qp {
            structure,
            v,
            t_min: self.bounds.lower(),
            t_max: self.bounds.upper(),
            weights: &self.weights,
            t_ref: &self.t_ref,
        };
        match (kkt::polish(&qp, outcome.lambda, &mut out.torques), failed) {
            (kkt::Polished::Optimal, _) => {}
            (kkt::Polished::Unpolished { kkt_residual }, None) => {
                out.status = AllocationStatus::Unpolished { kkt_residual };
            }
            (kkt::Polished::Unpolished { .. }, Some(solver_status)) => {
                out.status = AllocationStatus::NotSolved { solver_status };
            }
        }
        Ok(())
    }

    fn solve_fast(
        &mut self,
        structure: &DMatrix<f64>,
        w: [f64; 2],
        out: &mut Allocation,
    ) -> Result<()> {
        if self.nt != 4 {
            return Err(SynthError::DimensionMismatch {
                what: "Method::Fast (number of tendons)".into(),
                expected: "4".into(),
                got: self.nt.to_string(),
            });
        }
        let v = [w[0] / self.r, w[1] / self.r];
        let cols = [
            [structure[(0, 0)], structure[(1, 0)]],
            [structure[(0, 1)], structure[(1, 1)]],
            [structure[(0, 2)], structure[(1, 2)]],
            [structure[(0, 3)], structure[(1, 3)]],
        ];
        let arr = |s: &[f64]| [s[0], s[1], s[2], s[3]];
        let problem = fast::FastProblem {
            cols,
            v,
            t_min: arr(self.bounds.lower()),
            t_max: arr(self.bounds.upper()),
            weights: arr(&self.weights),
            t_ref: arr(&self.t_ref),
        };
        out.solver_iterations = 0;
        out.status = AllocationStatus::Ok;
        match fast::solve(&problem) {
            fast::FastOutcome::Solved(t) => {
                out.torques.clear();
                out.torques.extend_from_slice(&t);
            }
            fast::FastOutcome::Infeasible => {
                out.torques.clear();
                self.nearest_into(structure, w, out)?;
            }
            // W (nearly) rank-deficient: the same QP through the general path.
            fast::FastOutcome::Degenerate => self.solve_clarabel(structure, w, out)?,
        }
        Ok(())
    }

    fn solve_bias(
        &mut self,
        structure: &DMatrix<f64>,
        w: [f64; 2],
        n: f64,
        out: &mut Allocation,
    ) -> Result<()> {
        let b = structure * self.r;
        let bias = vec![n; self.nt];
        // Unbounded here: `finish` reports the bounds with ACTIVE_TOL like every path.
        let a = bias_allocation(&b, &w, &bias, None)?;
        out.torques.clear();
        out.torques.extend_from_slice(&a.torques);
        out.solver_iterations = 0;
        out.status = AllocationStatus::Ok;
        Ok(())
    }

    /// Fills `out` with the least-squares nearest wrench (the infeasible outcome).
    fn nearest_into(
        &mut self,
        structure: &DMatrix<f64>,
        w: [f64; 2],
        out: &mut Allocation,
    ) -> Result<()> {
        if self.nearest.is_none() {
            self.nearest = Some(NearestQp::new(
                self.bounds.lower(),
                self.bounds.upper(),
                &self.weights,
                &self.t_ref,
            )?);
        }
        let Some(nq) = self.nearest.as_mut() else {
            return Ok(());
        };
        let v = [w[0] / self.r, w[1] / self.r];
        let iterations = nq.solve(structure, v, &self.t_ref, &mut out.torques)?;
        out.solver_iterations += iterations;
        // Interior-point iterates sit within the solver tolerance of the bounds.
        let (t_min, t_max) = (self.bounds.lower(), self.bounds.upper());
        for ((t, lo), hi) in out.torques.iter_mut().zip(t_min).zip(t_max) {
            *t = t.clamp(*lo, *hi);
        }
        let f = self.wrench(structure, &out.torques);
        let violation_norm = (f[0] - w[0]).hypot(f[1] - w[1]);
        out.status = AllocationStatus::Infeasible {
            nearest_wrench: f,
            nearest_torques: out.torques.clone(),
            violation_norm,
        };
        Ok(())
    }

    fn wrench(&self, structure: &DMatrix<f64>, t: &[f64]) -> [f64; 2] {
        let mut f = [0.0; 2];
        for (j, tj) in t.iter().enumerate() {
            f[0] += self.r * structure[(0, j)] * tj;
            f[1] += self.r * structure[(1, j)] * tj;
        }
        f
    }

    /// Tensions, activity, residual and bound violations from the torques.
    fn finish(&self, structure: &DMatrix<f64>, w: [f64; 2], out: &mut Allocation) {
        let f = self.wrench(structure, &out.torques);
        out.residual = (f[0] - w[0]).hypot(f[1] - w[1]);
        out.tensions.clear();
        out.tensions.extend(out.torques.iter().map(|t| t / self.r));
        out.active.clear();
        out.bound_violations.clear();
        for (j, &t) in out.torques.iter().enumerate() {
            let (lo, hi) = (self.bounds.lower()[j], self.bounds.upper()[j]);
            let act = if (t - lo).abs() <= ACTIVE_TOL * (1.0 + lo.abs()) {
                BoundActivity::AtLower
            } else if hi.is_finite() && (t - hi).abs() <= ACTIVE_TOL * (1.0 + hi.abs()) {
                BoundActivity::AtUpper
            } else {
                BoundActivity::Free
            };
            out.active.push(act);
            if act == BoundActivity::Free && t < lo {
                out.bound_violations.push(BoundViolation {
                    motor: j,
                    torque: t,
                    bound: lo,
                });
            } else if act == BoundActivity::Free && t > hi {
                out.bound_violations.push(BoundViolation {
                    motor: j,
                    torque: t,
                    bound: hi,
                });
            }
        }
    }
}
