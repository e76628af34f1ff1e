//! PD+ (passivity based) with `M(q0)`-scaled matrix gains [Y97 (3.14), (3.17)], [PP88].

use agon_plant::NaturalSystem;

use super::{
    check_out, mass_matrix_at, pd_gain_row, ControlLaw, LawEntry, LawInput, LawSetup, LawWorkspace,
    LyapunovValue,
};
use crate::error::{Result, SynthError};
use crate::gains::{scale_gains, PdGains, ScaledGains};

/// The registration of [`PdPlus`] as `controller.law = "pd-plus"`: gains scaled by
/// `M(q_d(0))`, the mass matrix at the reference at time zero.
pub(crate) const ENTRY: LawEntry = LawEntry {
    key: "pd-plus",
    build: |s: &LawSetup<'_>| {
        let q0 = s.reference.at(0.0).q;
        Ok(Box::new(PdPlus::scaled(s.sys, *s.gains, &q0)?))
    },
};

fn check_gains(n: usize, gains: &ScaledGains) -> Result<()> {
    for (name, k) in [("K_p", &gains.kp), ("K_v", &gains.kv)] {
        if k.nrows() != n || k.ncols() != n {
            return Err(SynthError::DimensionMismatch {
                what: name.into(),
                expected: format!("{n}x{n}"),
                got: format!("{}x{}", k.nrows(), k.ncols()),
            });
        }
    }
    Ok(())
}

/// PD+ (passivity based):
///
/// ```text
/// w = M(q) qdd_d + C(q, qd) qd_d + g(q) - K_p e - K_v edot,    e = q - q_d
/// ```
///
/// with matrix gains, usually `K = M(q0) k` ([`crate::scale_gains`], [Y97 (3.17)]).
/// Its Lyapunov function is given on [`PdPlus`].
///
/// # Errors
/// The model's errors for a bad state; wrong reference, gain, workspace or output
/// shapes.
///
/// # References
/// [Y97] eqs. (3.14), (3.17); [PP88]; docs/models.md 4.3.
pub fn pd_plus(
    at: &LawInput<'_>,
    gains: &ScaledGains,
    ws: &mut LawWorkspace,
    out: &mut [f64],
) -> Result<()> {
    let n = at.check(ws)?;
    check_gains(n, gains)?;
    check_out(n, out)?;
    ws.eval(at)?;
    at.errors_into(&mut ws.v, &mut ws.u);
    let [m_qdd, c_qd, kp_e, kv_ed] = &mut ws.p;
    ws.x.copy_from_slice(&at.r.qdd);
    ws.terms.m.mul_to(&ws.x, m_qdd);
    ws.x.copy_from_slice(&at.r.qd);
    ws.terms.c.mul_to(&ws.x, c_qd);
    gains.kp.mul_to(&ws.v, kp_e);
    gains.kv.mul_to(&ws.u, kv_ed);
    // Summed in the order of the equation.
    for i in 0..n {
        out[i] = m_qdd[i] + c_qd[i] + ws.terms.g[i] - kp_e[i] - kv_ed[i];
    }
    Ok(())
}

/// The PD+ law [`pd_plus`] as a [`ControlLaw`], with its scalar design gains and
/// the matrix gains they give.
///
/// **Lyapunov function** [PP88]. With the law applied exactly, the closed loop
/// `M qdd + C qd + g = w` reads `M edd + C edot + K_p e + K_v edot = 0`, and
///
/// ```text
/// V = 1/2 edot^T M(q) edot + 1/2 e^T K_p e,      Vdot = -edot^T K_v edot <= 0
/// ```
///
/// because `Vdot = edot^T M edd + 1/2 edot^T Mdot edot + e^T K_p edot`
/// `= 1/2 edot^T (Mdot - 2C) edot - edot^T K_v edot` and `Mdot - 2C` is skew for
/// the Christoffel `C` (docs/models.md 1); `K_p` must be symmetric positive
/// definite, which `M(q0) k_p` is. `V` is a function of `(t, q, qd)` through
/// `e(t)`; LaSalle-type arguments for the time-varying case are in [PP88].
///
/// # References
/// [Y97] eqs. (3.14), (3.17); [PP88] (the Lyapunov function); docs/models.md 4.3.
#[derive(Debug, Clone, PartialEq)]
pub struct PdPlus {
    design: PdGains,
    gains: ScaledGains,
}

impl PdPlus {
    /// PD+ with the matrix gains `gains` (`nq x nq`, symmetric positive definite);
    /// `design` are the scalar gains they came from, for a report.
    pub fn new(design: PdGains, gains: ScaledGains) -> Self {
        Self { design, gains }
    }

    /// PD+ with `K = M(q0) k` [Y97 (3.17)].
    ///
    /// # Errors
    /// The model's errors at `q0`.
    pub fn scaled(sys: &dyn NaturalSystem, design: PdGains, q0: &[f64]) -> Result<Self> {
        let m0 = mass_matrix_at(sys, q0)?;
        Ok(Self::new(design, scale_gains(&design, &m0)))
    }

    /// The matrix gains.
    pub fn gains(&self) -> &ScaledGains {
        &self.gains
    }
}

impl ControlLaw for PdPlus {
    fn name(&self) -> &'static str {
        "PD+"
    }

    fn equation(&self) -> &'static str {
        "[Y97 (3.14), (3.17)]"
    }

    fn lyapunov_function(&self) -> &'static str {
        "V = 1/2 edot^T M(q) edot + 1/2 e^T K_p e, Vdot = -edot^T K_v edot [PP88]"
    }

    fn label(&self) -> String {
        format!("{} with K = M(q0) k {}", self.name(), self.equation())
    }

    fn gain_rows(&self) -> Vec<(String, String)> {
        vec![pd_gain_row(&self.design)]
    }

    fn nq(&self) -> usize {
        self.gains.kp.nrows()
    }

    fn wrench(&self, at: &LawInput<'_>, ws: &mut LawWorkspace, w: &mut [f64]) -> Result<()> {
        pd_plus(at, &self.gains, ws, w)
    }

    fn lyapunov(&self, at: &LawInput<'_>, ws: &mut LawWorkspace) -> Result<LyapunovValue> {
        let n = at.check(ws)?;
        check_gains(n, &self.gains)?;
        at.sys.check_state(at.q, at.qd)?;
        ws.eval_mass(at)?;
        at.errors_into(&mut ws.v, &mut ws.u);
        let (e, ed) = (&ws.v, &ws.u);
        let [me, kpe, kve, _] = &mut ws.p;
        ws.terms.m.mul_to(ed, me);
        self.gains.kp.mul_to(e, kpe);
        self.gains.kv.mul_to(ed, kve);
        Ok(LyapunovValue {
            v: 0.5 * ed.dot(me) + 0.5 * e.dot(kpe),
            vdot: -ed.dot(kve),
        })
    }
}
