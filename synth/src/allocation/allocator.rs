//! The allocator of one rig: its checks, the QP structure and scratch memory it owns,
//! and the entry points by geometry, structure matrix and method.

use agon_plant::tendon::LengthFormula;
use agon_plant::{TendonGeometry, TendonKinematics};
use nalgebra::DMatrix;

use super::clarabel::ClarabelQp;
use super::nearest::NearestQp;
use super::{Allocation, Method, Objective};
use crate::error::{check_len, Result, SynthError};
use crate::torque_bounds::TorqueBounds;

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
/// certified is [`AllocationStatus::Unpolished`](super::AllocationStatus::Unpolished) with that residual.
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
    pub(super) nt: usize,
    pub(super) r: f64,
    pub(super) bounds: TorqueBounds,
    pub(super) weights: Vec<f64>,
    pub(super) t_ref: Vec<f64>,
    pub(super) qp: ClarabelQp,
    pub(super) nearest: Option<NearestQp>,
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
}
