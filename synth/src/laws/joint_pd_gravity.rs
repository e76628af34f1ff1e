//! Joint-space PD with gravity compensation [TA81 (22)].

use nalgebra::DMatrix;

use super::task::{check_gain, quad, setup_gain};
use super::{check_out, ControlLaw, LawEntry, LawInput, LawSetup, LawWorkspace, LyapunovValue};
use crate::error::Result;

/// `controller.law = "joint-pd-gravity"`: [`JointPdGravity`] with `K_p = k_p I`,
/// `K_d = k_v I` (N m/rad, N m s/rad for a chain).
pub(crate) const ENTRY: LawEntry = LawEntry {
    key: "joint-pd-gravity",
    build: |s: &LawSetup<'_>| {
        let n = s.sys.nq();
        Ok(Box::new(JointPdGravity::new(
            setup_gain(s, false, n)?,
            setup_gain(s, true, n)?,
        )?))
    },
};

/// Joint-space PD with gravity compensation (energy shaping in joint space):
///
/// ```text
/// tau = g(q) - K_p (q - q_d) - K_d qd              [TA81 (22)]
/// ```
///
/// with symmetric matrix gains (diagonal is the usual choice). Unlike PD+ it damps
/// the joint velocity, not the velocity error, and feeds forward nothing: it is a
/// set-point law.
///
/// **Lyapunov function** [TA81 (23)-(24)]: with `e = q - q_d`,
///
/// ```text
/// V = 1/2 qd^T M(q) qd + 1/2 e^T K_p e,     Vdot = -qd^T K_d qd - e^T K_p qd_d
/// ```
///
/// from `Vdot = qd^T (tau - g) + 1/2 qd^T (Mdot - 2C) qd + e^T K_p (qd - qd_d)` and the
/// skew symmetry of `Mdot - 2C` (docs/models.md 1). For a set point (`qd_d = 0`)
/// `Vdot = -qd^T K_d qd <= 0`; where it vanishes `qd = 0`, the closed loop reads
/// `M qdd = -K_p e`, and LaSalle's principle gives `e -> 0`.
///
/// # References
/// [TA81] eqs. (22)-(24); docs/models.md 4.1.
#[derive(Debug, Clone, PartialEq)]
pub struct JointPdGravity {
    kp: DMatrix<f64>,
    kd: DMatrix<f64>,
}

impl JointPdGravity {
    /// The law with stiffness `kp` and damping `kd` (`nq x nq`, symmetric).
    ///
    /// # Errors
    /// [`crate::SynthError::DimensionMismatch`] (shapes differ or are not square),
    /// `NonFinite`, `NotSymmetric`.
    pub fn new(kp: DMatrix<f64>, kd: DMatrix<f64>) -> Result<Self> {
        let n = kp.nrows();
        check_gain("K_p (joint stiffness)", &kp, n)?;
        check_gain("K_d (joint damping)", &kd, n)?;
        Ok(Self { kp, kd })
    }

    /// `K_p`.
    pub fn kp(&self) -> &DMatrix<f64> {
        &self.kp
    }

    /// `K_d`.
    pub fn kd(&self) -> &DMatrix<f64> {
        &self.kd
    }
}

impl ControlLaw for JointPdGravity {
    fn name(&self) -> &'static str {
        "joint-space PD + gravity"
    }

    fn equation(&self) -> &'static str {
        "[TA81 (22)]"
    }

    fn lyapunov_function(&self) -> &'static str {
        "V = 1/2 qd^T M(q) qd + 1/2 e^T K_p e [TA81 (23)-(24)]"
    }

    fn gain_rows(&self) -> Vec<(String, String)> {
        let d = |k: &DMatrix<f64>| {
            let v: Vec<String> = k.diagonal().iter().map(|x| format!("{x}")).collect();
            format!("diag({})", v.join(", "))
        };
        vec![
            ("K_p (joint)".into(), d(&self.kp)),
            ("K_d (joint)".into(), d(&self.kd)),
        ]
    }

    fn nq(&self) -> usize {
        self.kp.nrows()
    }

    fn wrench(&self, at: &LawInput<'_>, ws: &mut LawWorkspace, w: &mut [f64]) -> Result<()> {
        let n = at.check(ws)?;
        check_out(n, w)?;
        at.sys.check_state(at.q, at.qd)?;
        at.sys.gravity_with(&mut ws.data, at.q, &mut ws.terms.g)?;
        at.errors_into(&mut ws.v, &mut ws.u);
        ws.x.copy_from_slice(at.qd);
        let [kp_e, kd_qd, ..] = &mut ws.p;
        self.kp.mul_to(&ws.v, kp_e);
        self.kd.mul_to(&ws.x, kd_qd);
        for i in 0..n {
            w[i] = ws.terms.g[i] - kp_e[i] - kd_qd[i];
        }
        Ok(())
    }

    fn lyapunov(&self, at: &LawInput<'_>, ws: &mut LawWorkspace) -> Result<LyapunovValue> {
        let n = at.check(ws)?;
        at.sys.check_state(at.q, at.qd)?;
        ws.eval_mass(at)?;
        at.errors_into(&mut ws.v, &mut ws.u);
        ws.x.copy_from_slice(at.qd);
        let [qd_d, ..] = &mut ws.p;
        for i in 0..n {
            qd_d[i] = at.r.qd[i];
        }
        let e = &ws.v;
        Ok(LyapunovValue {
            v: 0.5 * quad(&ws.terms.m, &ws.x, &ws.x) + 0.5 * quad(&self.kp, e, e),
            vdot: -quad(&self.kd, &ws.x, &ws.x) - quad(&self.kp, e, &ws.p[0]),
        })
    }
}
