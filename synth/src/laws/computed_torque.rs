//! Computed torque (exact linearization in joint space) [Y97 (3.3)], [K87 (23)].

use super::{
    check_out, pd_gain_row, ControlLaw, LawEntry, LawInput, LawSetup, LawWorkspace, LyapunovValue,
};
use crate::error::Result;
use crate::gains::PdGains;

/// The registration of [`ComputedTorque`] as `controller.law = "computed-torque"`.
pub(crate) const ENTRY: LawEntry = LawEntry {
    key: "computed-torque",
    build: |s: &LawSetup<'_>| Ok(Box::new(ComputedTorque::new(s.sys.nq(), *s.gains))),
};

/// Computed torque (exact linearization in joint space):
///
/// ```text
/// w = M(q) (qdd_d - k_p e - k_v edot) + C(q, qd) qd + g(q),   e = q - q_d
/// ```
///
/// which makes every error coordinate obey `edd + k_v edot + k_p e = 0`.
///
/// # Errors
/// The model's errors for a bad state; wrong reference, workspace or output lengths.
///
/// # References
/// [Y97] eq. (3.3); [K87] eq. (23) with `J = I`; docs/models.md 4.2, 4.3.
pub fn computed_torque(
    at: &LawInput<'_>,
    gains: &PdGains,
    ws: &mut LawWorkspace,
    out: &mut [f64],
) -> Result<()> {
    let n = at.check(ws)?;
    check_out(n, out)?;
    ws.eval(at)?;
    let (q, qd, reference) = (at.q, at.qd, at.r);
    for i in 0..n {
        let e = q[i] - reference.q[i];
        let ed = qd[i] - reference.qd[i];
        ws.v[i] = reference.qdd[i] - gains.kp * e - gains.kv * ed;
    }
    ws.x.copy_from_slice(qd);
    let [mv, cqd, ..] = &mut ws.p;
    ws.terms.m.mul_to(&ws.v, mv);
    ws.terms.c.mul_to(&ws.x, cqd);
    for i in 0..n {
        out[i] = mv[i] + cqd[i] + ws.terms.g[i];
    }
    Ok(())
}

/// The computed-torque law [`computed_torque`] with scalar gains, as a
/// [`ControlLaw`].
///
/// **Lyapunov function.** With the law applied exactly the closed loop is the
/// linear error system `edd = -k_p e - k_v edot` (for every coordinate), and
///
/// ```text
/// V = 1/2 edot^T edot + 1/2 k_p e^T e,        Vdot = -k_v edot^T edot <= 0
/// ```
///
/// is its energy: the function `H` of [TA81] (docs/models.md 4.1) for the unit-mass
/// system `M = I`, `K_p = k_p I`, `K_d = k_v I`. `Vdot` vanishes only where
/// `edot = 0`, and there `edd = -k_p e`, so LaSalle's principle gives `e -> 0`.
///
/// # References
/// [Y97] eq. (3.3); [K87] eq. (23); [TA81] section 2 (the energy function).
#[derive(Debug, Clone, PartialEq)]
pub struct ComputedTorque {
    nq: usize,
    gains: PdGains,
}

impl ComputedTorque {
    /// The law for a system with `nq` coordinates and the gains `gains`.
    pub fn new(nq: usize, gains: PdGains) -> Self {
        Self { nq, gains }
    }

    /// Its gains.
    pub fn gains(&self) -> &PdGains {
        &self.gains
    }
}

impl ControlLaw for ComputedTorque {
    fn name(&self) -> &'static str {
        "computed torque"
    }

    fn equation(&self) -> &'static str {
        "[Y97 (3.3)]"
    }

    fn lyapunov_function(&self) -> &'static str {
        "V = 1/2 edot^T edot + 1/2 k_p e^T e, Vdot = -k_v edot^T edot ([TA81] sec. 2 energy for M = I)"
    }

    fn gain_rows(&self) -> Vec<(String, String)> {
        vec![pd_gain_row(&self.gains)]
    }

    fn nq(&self) -> usize {
        self.nq
    }

    fn wrench(&self, at: &LawInput<'_>, ws: &mut LawWorkspace, w: &mut [f64]) -> Result<()> {
        computed_torque(at, &self.gains, ws, w)
    }

    fn lyapunov(&self, at: &LawInput<'_>, ws: &mut LawWorkspace) -> Result<LyapunovValue> {
        let n = at.check(ws)?;
        at.sys.check_state(at.q, at.qd)?;
        at.errors_into(&mut ws.v, &mut ws.u);
        let (mut ee, mut dd) = (0.0, 0.0);
        for i in 0..n {
            ee += ws.v[i] * ws.v[i];
            dd += ws.u[i] * ws.u[i];
        }
        Ok(LyapunovValue {
            v: 0.5 * dd + 0.5 * self.gains.kp * ee,
            vdot: -self.gains.kv * dd,
        })
    }
}
