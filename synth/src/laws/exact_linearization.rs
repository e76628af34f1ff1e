//! Exact linearization in task space [K87 (23), Theorem LEL]: `tau = M xi + V` with
//! `J xi = -Jdot qd + u`, square and redundant, with a singularity guard; and the
//! operational-space form `J^T (Lambda u + mu)` for comparison (docs/experiments.md K1).

use std::sync::Arc;

use agon_plant::{NaturalSystem, OutputMap};
use nalgebra::{DMatrix, DVector};

use super::task::{
    check_gain, check_task, cholesky_in_place, cholesky_solve, lu_in_place, lu_solve, need_output,
    quad, setup_gain, singularity_guard, smallest_singular_value, task_kinematics, TaskBuffers,
};
use super::{ControlLaw, LawEntry, LawInput, LawSetup, LawWorkspace, LyapunovValue};
use crate::error::{Result, SynthError};

/// `controller.law = "exact-linearization"`: [`ExactLinearization`] with
/// `K_p = k_p I`, `K_v = k_v I`, the minimum-norm `xi` and the default guard.
pub(crate) const ENTRY: LawEntry = LawEntry {
    key: "exact-linearization",
    build: |s: &LawSetup<'_>| build(s, Resolution::MinimumNorm),
};

/// `controller.law = "exact-linearization-m-weighted"`: as [`ENTRY`] with the
/// `M`-weighted `xi`.
pub(crate) const ENTRY_MASS_WEIGHTED: LawEntry = LawEntry {
    key: "exact-linearization-m-weighted",
    build: |s: &LawSetup<'_>| build(s, Resolution::MassWeighted),
};

fn build(s: &LawSetup<'_>, resolution: Resolution) -> Result<Box<dyn ControlLaw>> {
    let out = need_output("exact linearization [K87 (23)]", s.output)?;
    let ny = out.ny();
    Ok(Box::new(ExactLinearization::new(
        Arc::new(out.clone()),
        setup_gain(s, false, ny)?,
        setup_gain(s, true, ny)?,
        resolution,
    )?))
}

/// The guard on the smallest singular value of `J` below which
/// [`ExactLinearization`] refuses, by default (units of `J`: m/rad, or 1 for an angle
/// output). At `sigma_min = 1e-3` an outer-loop acceleration of 1 m/s^2 already asks
/// for joint accelerations of order 1e3 rad/s^2.
pub const DEFAULT_SINGULARITY_GUARD: f64 = 1e-3;

/// Which solution of `J xi = b` a redundant exact linearization uses (`ny < nq`).
/// For a square `J` both are `xi = J^-1 b`, computed by LU with partial pivoting.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Resolution {
    /// `xi = J^T (J J^T)^-1 b`, the minimum-`|xi|` solution.
    MinimumNorm,
    /// `xi = M^-1 J^T (J M^-1 J^T)^-1 b`, the minimum-`xi^T M xi` (kinetic-metric)
    /// solution; its torque is the operational-space one ([`operational_space_torque`]).
    MassWeighted,
}

/// Exact linearization in task space (computed torque in task coordinates):
///
/// ```text
/// tau = M(q) xi + V(q, qd),    V = C(q, qd) qd + g(q),    J(q) xi = -Jdot(q) qd + u
/// u = ydd_d - K_v edot - K_p e,    e = h(q) - y_d(t),  edot = J qd - yd_d(t)
/// ```
///
/// so that `ydd = u` and `edd + K_v edot + K_p e = 0` [K87 (23), Theorem LEL]. For
/// `ny = nq`, `xi = J^-1 (u - Jdot qd)`; for `ny < nq` the [`Resolution`] picks `xi`.
/// A solution exists for every `u` exactly when `J` is onto; the law refuses with
/// [`SynthError::SingularJacobian`] (the configuration and the smallest singular value)
/// wherever `sigma_min(J) < guard`, instead of returning huge torques.
///
/// **Lyapunov function.** With the law applied exactly the task error obeys the linear
/// system `edd = -K_v edot - K_p e`, and for symmetric positive definite `K_p`, `K_v`
///
/// ```text
/// V = 1/2 edot^T edot + 1/2 e^T K_p e,          Vdot = -edot^T K_v edot <= 0
/// ```
///
/// (`Vdot = edot^T (-K_v edot - K_p e) + e^T K_p edot`); `Vdot = 0` only at `edot = 0`,
/// where `edd = -K_p e`, so LaSalle's principle gives `e -> 0`. For `ny < nq` it
/// certifies the task error only: the self-motion in the null space of `J` is not
/// controlled by this law.
///
/// # Examples
/// ```
/// use std::sync::Arc;
/// use agon_plant::chain::{ta81_arm, Ta81TaskMap};
/// use agon_synth::{ControlLaw, ExactLinearization, LawInput, LawWorkspace, ReferencePoint};
/// use agon_synth::{Resolution, SynthError};
/// use nalgebra::DMatrix;
/// let arm = ta81_arm().unwrap();
/// let law = ExactLinearization::new(
///     Arc::new(Ta81TaskMap::default()),
///     DMatrix::from_diagonal_element(4, 4, 25.0),
///     DMatrix::from_diagonal_element(4, 4, 10.0),
///     Resolution::MinimumNorm,
/// )
/// .unwrap();
/// let r = ReferencePoint { q: vec![0.8, 0.1, 0.9, 1.57], qd: vec![0.0; 4], qdd: vec![0.0; 4] };
/// let mut ws = LawWorkspace::for_system(&arm);
/// let mut tau = [0.0; 4];
/// // The upright arm: J is not onto, the law refuses (docs/experiments.md K2).
/// let at = LawInput { sys: &arm, q: &[0.0; 4], qd: &[0.0; 4], r: &r };
/// let Err(SynthError::SingularJacobian { sigma_min, .. }) = law.wrench(&at, &mut ws, &mut tau)
/// else { panic!("expected a refusal") };
/// assert!(sigma_min < 1e-12);
/// // At the T1 start J is regular and the law answers with finite torques.
/// let at = LawInput { sys: &arm, q: &[0.0, -0.3, 1.5, 0.37], qd: &[0.0; 4], r: &r };
/// law.wrench(&at, &mut ws, &mut tau).unwrap();
/// assert!(tau.iter().all(|t| t.is_finite()));
/// ```
///
/// # References
/// [K87] eq. (23), Theorem LEL, sec. 6; docs/models.md 4.2.
#[derive(Debug, Clone)]
pub struct ExactLinearization {
    output: Arc<dyn OutputMap>,
    kp: DMatrix<f64>,
    kv: DMatrix<f64>,
    resolution: Resolution,
    guard: f64,
}

impl ExactLinearization {
    /// The law for `output` with outer-loop gains `kp`, `kv` (`ny x ny`, symmetric),
    /// the given [`Resolution`] and [`DEFAULT_SINGULARITY_GUARD`].
    ///
    /// # Errors
    /// [`SynthError::DimensionMismatch`] for gains of the wrong shape or more outputs
    /// than coordinates (`J` can never be onto); `NonFinite`, `NotSymmetric`.
    pub fn new(
        output: Arc<dyn OutputMap>,
        kp: DMatrix<f64>,
        kv: DMatrix<f64>,
        resolution: Resolution,
    ) -> Result<Self> {
        let (ny, nq) = (output.ny(), output.nq_out());
        if ny > nq {
            return Err(SynthError::DimensionMismatch {
                what: "output map of an exact linearization".into(),
                expected: format!("ny <= nq = {nq} (J must be onto)"),
                got: format!("ny = {ny}"),
            });
        }
        check_gain("K_p (outer loop)", &kp, ny)?;
        check_gain("K_v (outer loop)", &kv, ny)?;
        Ok(Self {
            output,
            kp,
            kv,
            resolution,
            guard: DEFAULT_SINGULARITY_GUARD,
        })
    }

    /// The same law refusing below `guard` (> 0) instead of the default.
    ///
    /// # Errors
    /// [`SynthError::OutOfRange`] unless `guard` is finite and positive.
    pub fn with_guard(mut self, guard: f64) -> Result<Self> {
        crate::error::check_positive("singularity guard (smallest singular value of J)", guard)?;
        self.guard = guard;
        Ok(self)
    }

    /// The guard.
    pub fn guard(&self) -> f64 {
        self.guard
    }

    /// The resolution of `xi`.
    pub fn resolution(&self) -> Resolution {
        self.resolution
    }

    /// The output map.
    pub fn output(&self) -> &Arc<dyn OutputMap> {
        &self.output
    }

    /// The linearizing torque `tau = M xi + V`, `J xi = -Jdot qd + u`, for a given
    /// outer-loop acceleration `u` (length `ny`) at the state of `at` (its reference
    /// point is not read, but its lengths are checked), into `w`.
    ///
    /// # Errors
    /// As [`ControlLaw::wrench`], including the refusal at a singular `J`.
    pub fn torque_for(
        &self,
        at: &LawInput<'_>,
        u: &[f64],
        ws: &mut LawWorkspace,
        w: &mut [f64],
    ) -> Result<()> {
        let (ny, nq) = check_task(at, ws, &*self.output, Some(w))?;
        crate::error::check_len("outer-loop acceleration u", u, ny)?;
        let p = ws.task_parts(ny, nq);
        task_kinematics(&*self.output, at, p.tb, true)?;
        p.tb.u.copy_from_slice(u);
        self.apply(at, p.terms, p.data, p.tb, w)
    }

    /// `tau = M xi + V` with `tb.u` holding `u` and the kinematics in `tb`.
    fn apply(
        &self,
        at: &LawInput<'_>,
        terms: &mut agon_plant::Terms,
        data: &mut agon_plant::Data,
        tb: &mut TaskBuffers,
        w: &mut [f64],
    ) -> Result<()> {
        let (ny, nq) = (tb.ny, tb.nq);
        at.sys.mass_matrix_with(data, at.q, &mut terms.m)?;
        at.sys
            .coriolis_matrix_with(data, at.q, at.qd, &mut terms.c)?;
        at.sys.gravity_with(data, at.q, &mut terms.g)?;
        for i in 0..ny {
            tb.b[i] = tb.u[i] - tb.jdqd[i];
        }
        singularity_guard(self.name(), at.q, tb, self.guard)?;
        let solved = if ny == nq {
            tb.l.copy_from(&tb.j);
            let ok = lu_in_place(&mut tb.l, &mut tb.perm);
            if ok {
                lu_solve(&tb.l, &tb.perm, &tb.b, &mut tb.xi);
            }
            ok
        } else {
            match self.resolution {
                Resolution::MinimumNorm => {
                    for a in 0..ny {
                        for c in 0..ny {
                            let mut s = 0.0;
                            for k in 0..nq {
                                s += tb.j[(a, k)] * tb.j[(c, k)];
                            }
                            tb.g[(a, c)] = s;
                        }
                    }
                    let ok = solve_normal(tb);
                    if ok {
                        tb.j.tr_mul_to(&tb.s, &mut tb.xi);
                    }
                    ok
                }
                Resolution::MassWeighted => {
                    tb.l.copy_from(&terms.m);
                    if cholesky_in_place(&mut tb.l) {
                        for i in 0..ny {
                            for k in 0..nq {
                                tb.col[k] = tb.j[(i, k)];
                            }
                            cholesky_solve(&tb.l, &mut tb.col);
                            tb.mj.set_column(i, &tb.col);
                        }
                        tb.j.mul_to(&tb.mj, &mut tb.g);
                        let ok = solve_normal(tb);
                        if ok {
                            tb.mj.mul_to(&tb.s, &mut tb.xi);
                        }
                        ok
                    } else {
                        false
                    }
                }
            }
        };
        if !solved {
            return Err(SynthError::SingularJacobian {
                law: self.name().to_string(),
                q: at.q.to_vec(),
                sigma_min: smallest_singular_value(&tb.j),
                guard: self.guard,
            });
        }
        terms.m.mul_to(&tb.xi, &mut tb.tq);
        tb.col.copy_from_slice(at.qd);
        terms.c.mul_to(&tb.col, &mut tb.xi);
        // Summed in the order of the equation: M xi + C qd + g.
        for (((w, mxi), cqd), g) in w.iter_mut().zip(&tb.tq).zip(&tb.xi).zip(&terms.g) {
            *w = mxi + cqd + g;
        }
        Ok(())
    }
}

/// `s = G^-1 b` into `tb.s` for the symmetric positive definite `G` in `tb.g`
/// (`J J^T` or `J M^-1 J^T`), by Cholesky in `tb.gw`; `false` if `G` is not SPD.
fn solve_normal(tb: &mut TaskBuffers) -> bool {
    tb.gw.copy_from(&tb.g);
    if !cholesky_in_place(&mut tb.gw) {
        return false;
    }
    tb.s.copy_from(&tb.b);
    cholesky_solve(&tb.gw, &mut tb.s);
    true
}

impl ControlLaw for ExactLinearization {
    fn name(&self) -> &'static str {
        match self.resolution {
            Resolution::MinimumNorm => "exact linearization",
            Resolution::MassWeighted => "exact linearization, M-weighted",
        }
    }

    fn equation(&self) -> &'static str {
        "[K87 (23)]"
    }

    fn lyapunov_function(&self) -> &'static str {
        "V = 1/2 edot^T edot + 1/2 e^T K_p e, Vdot = -edot^T K_v edot (task error of [K87 (23)])"
    }

    fn gain_rows(&self) -> Vec<(String, String)> {
        let d = |k: &DMatrix<f64>| {
            let v: Vec<String> = k.diagonal().iter().map(|x| format!("{x}")).collect();
            format!("diag({})", v.join(", "))
        };
        vec![
            ("K_p (outer loop)".into(), d(&self.kp)),
            ("K_v (outer loop)".into(), d(&self.kv)),
            (
                "singularity guard".into(),
                format!("refuses where sigma_min(J) < {:e}", self.guard),
            ),
        ]
    }

    fn nq(&self) -> usize {
        self.output.nq_out()
    }

    fn reference_space(&self) -> crate::reference::Space {
        crate::reference::Space::Task
    }

    fn wrench(&self, at: &LawInput<'_>, ws: &mut LawWorkspace, w: &mut [f64]) -> Result<()> {
        let (ny, nq) = check_task(at, ws, &*self.output, Some(w))?;
        let p = ws.task_parts(ny, nq);
        let tb = p.tb;
        task_kinematics(&*self.output, at, tb, true)?;
        self.kv.mul_to(&tb.ed, &mut tb.s);
        self.kp.mul_to(&tb.e, &mut tb.b);
        for i in 0..ny {
            tb.u[i] = at.r.qdd[i] - tb.s[i] - tb.b[i];
        }
        self.apply(at, p.terms, p.data, tb, w)
    }

    fn lyapunov(&self, at: &LawInput<'_>, ws: &mut LawWorkspace) -> Result<LyapunovValue> {
        let (ny, nq) = check_task(at, ws, &*self.output, None)?;
        let tb = ws.task_parts(ny, nq).tb;
        task_kinematics(&*self.output, at, tb, false)?;
        Ok(LyapunovValue {
            v: 0.5 * tb.ed.dot(&tb.ed) + 0.5 * quad(&self.kp, &tb.e, &tb.e),
            vdot: -quad(&self.kv, &tb.ed, &tb.ed),
        })
    }
}

/// The operational-space form of the linearizing torque [K87 sec. 6], for comparison
/// with [`ExactLinearization`] (docs/experiments.md K1):
///
/// ```text
/// tau = J^T (Lambda u + mu) + (I - J^T Lambda J M^-1) V
/// Lambda = (J M^-1 J^T)^-1   (= J^-T M J^-1 for a square J)
/// mu = Lambda (J M^-1 V - Jdot qd)
/// ```
///
/// For a square `J` the last term vanishes and `tau = M J^-1 (u - Jdot qd) + V`; for a
/// redundant `J` it is the torque of the [`Resolution::MassWeighted`] law, plus the
/// null-space part of `V` that keeps the self-motion unforced. Forms `Lambda` by
/// explicit inverses (allocates): a reference implementation, not a per-sample law.
///
/// # Errors
/// The model's errors; [`SynthError::DimensionMismatch`] for `u` or a map of another
/// `nq`; [`SynthError::SingularJacobian`] where `J M^-1 J^T` cannot be inverted.
///
/// # References
/// [K87] sec. 6; O. Khatib, "A unified approach for motion and force control of robot
/// manipulators: the operational space formulation", *IEEE J. Robotics and
/// Automation* 3(1), 1987, eqs. (35)-(37).
pub fn operational_space_torque(
    sys: &dyn NaturalSystem,
    output: &dyn OutputMap,
    q: &[f64],
    qd: &[f64],
    u: &[f64],
) -> Result<DVector<f64>> {
    let (nq, ny) = (sys.nq(), output.ny());
    if output.nq_out() != nq {
        return Err(SynthError::DimensionMismatch {
            what: "output map y = h(q)".into(),
            expected: format!("nq = {nq}"),
            got: format!("nq = {}", output.nq_out()),
        });
    }
    crate::error::check_len("outer-loop acceleration u", u, ny)?;
    let terms = sys.eval(q, qd)?;
    let mut j = DMatrix::zeros(ny, nq);
    output.jacobian(q, &mut j)?;
    let mut jdqd = DVector::zeros(ny);
    output.jacobian_dot_qd(q, qd, &mut jdqd)?;
    let v = &terms.c * DVector::from_column_slice(qd) + &terms.g;
    let singular = || SynthError::SingularJacobian {
        law: "operational-space form".into(),
        q: q.to_vec(),
        sigma_min: smallest_singular_value(&j),
        guard: 0.0,
    };
    let minv = terms.m.clone().try_inverse().ok_or_else(singular)?;
    let lambda = (&j * &minv * j.transpose())
        .try_inverse()
        .ok_or_else(singular)?;
    let uv = DVector::from_column_slice(u);
    let mu = &lambda * (&j * &minv * &v - &jdqd);
    let null = DMatrix::identity(nq, nq) - j.transpose() * &lambda * &j * &minv;
    Ok(j.transpose() * (&lambda * uv + mu) + null * v)
}
