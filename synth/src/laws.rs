//! Model-based control laws for natural systems: computed torque and PD+.

use agon_plant::{NaturalSystem, Terms};
use nalgebra::{DMatrix, DVector};

use crate::error::{check_len, Result, SynthError};
use crate::gains::{PdGains, ScaledGains};
use crate::trajectory::ReferencePoint;

/// Scratch memory for the control laws, built once per model (no allocation per call).
#[derive(Debug, Clone)]
pub struct LawWorkspace {
    terms: Terms,
    v: DVector<f64>,
}

impl LawWorkspace {
    /// Buffers for a system with `nq` coordinates.
    pub fn new(nq: usize) -> Self {
        Self {
            terms: Terms::new(nq),
            v: DVector::zeros(nq),
        }
    }

    /// `M(q)`, `C(q, qd)` and `g(q)` into the buffers.
    fn eval(&mut self, sys: &dyn NaturalSystem, q: &[f64], qd: &[f64]) -> Result<()> {
        sys.mass_matrix(q, &mut self.terms.m)?;
        sys.coriolis_matrix(q, qd, &mut self.terms.c)?;
        sys.gravity(q, &mut self.terms.g)?;
        Ok(())
    }
}

fn check_reference(nq: usize, r: &ReferencePoint) -> Result<()> {
    check_len("reference q_d", &r.q, nq)?;
    check_len("reference qd_d", &r.qd, nq)?;
    check_len("reference qdd_d", &r.qdd, nq)
}

fn check_ws(nq: usize, ws: &LawWorkspace) -> Result<()> {
    if ws.v.len() != nq {
        return Err(SynthError::DimensionMismatch {
            what: "LawWorkspace".into(),
            expected: format!("built for nq = {nq}"),
            got: format!("nq = {}", ws.v.len()),
        });
    }
    Ok(())
}

/// Computed torque (exact linearization in joint space):
///
/// ```text
/// w = M(q) (qdd_d - k_p e - k_v edot) + C(q, qd) qd + g(q),   e = q - q_d
/// ```
///
/// which makes every error coordinate obey `edd + k_v edot + k_p e = 0`.
///
/// # Errors
/// The model's errors for a bad state; wrong reference lengths.
///
/// # References
/// [Y97] eq. (3.3); [K87] eq. (23) with J = I.
pub fn computed_torque(
    sys: &dyn NaturalSystem,
    q: &[f64],
    qd: &[f64],
    reference: &ReferencePoint,
    gains: &PdGains,
    ws: &mut LawWorkspace,
    out: &mut DVector<f64>,
) -> Result<()> {
    let n = sys.nq();
    check_ws(n, ws)?;
    check_reference(n, reference)?;
    ws.eval(sys, q, qd)?;
    for i in 0..n {
        let e = q[i] - reference.q[i];
        let ed = qd[i] - reference.qd[i];
        ws.v[i] = reference.qdd[i] - gains.kp * e - gains.kv * ed;
    }
    let qdv = DVector::from_column_slice(qd);
    out.copy_from(&(&ws.terms.m * &ws.v + &ws.terms.c * qdv + &ws.terms.g));
    Ok(())
}

/// PD+ (passivity based):
///
/// ```text
/// w = M(q) qdd_d + C(q, qd) qd_d + g(q) - K_p e - K_v edot
/// ```
///
/// with matrix gains, usually `K = M(q0) k` ([`crate::scale_gains`]). The
/// Lyapunov function `1/2 edot^T M edot + 1/2 e^T K_p e` decreases along the
/// closed loop because `Mdot - 2C` is skew.
///
/// # Errors
/// The model's errors for a bad state; wrong reference or gain shapes.
///
/// # References
/// [Y97] eqs. (3.14), (3.17).
pub fn pd_plus(
    sys: &dyn NaturalSystem,
    q: &[f64],
    qd: &[f64],
    reference: &ReferencePoint,
    gains: &ScaledGains,
    ws: &mut LawWorkspace,
    out: &mut DVector<f64>,
) -> Result<()> {
    let n = sys.nq();
    check_ws(n, ws)?;
    check_reference(n, reference)?;
    for (name, k) in [("K_p", &gains.kp), ("K_v", &gains.kv)] {
        if k.nrows() != n || k.ncols() != n {
            return Err(SynthError::DimensionMismatch {
                what: name.into(),
                expected: format!("{n}x{n}"),
                got: format!("{}x{}", k.nrows(), k.ncols()),
            });
        }
    }
    ws.eval(sys, q, qd)?;
    let e = DVector::from_iterator(n, (0..n).map(|i| q[i] - reference.q[i]));
    let ed = DVector::from_iterator(n, (0..n).map(|i| qd[i] - reference.qd[i]));
    let qdd_d = DVector::from_column_slice(&reference.qdd);
    let qd_d = DVector::from_column_slice(&reference.qd);
    out.copy_from(
        &(&ws.terms.m * qdd_d + &ws.terms.c * qd_d + &ws.terms.g - &gains.kp * e - &gains.kv * ed),
    );
    Ok(())
}

/// `M(q0)`, for gain scaling.
///
/// # Errors
/// The model's errors for a bad `q0`.
pub fn mass_matrix_at(sys: &dyn NaturalSystem, q0: &[f64]) -> Result<DMatrix<f64>> {
    let n = sys.nq();
    let mut m = DMatrix::zeros(n, n);
    sys.mass_matrix(q0, &mut m)?;
    Ok(m)
}
