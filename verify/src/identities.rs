//! The identities every natural system satisfies, evaluated at one state.

use agon_plant::{NaturalSystem, Terms};
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use crate::error::{Result, VerifyError};

/// Relative residuals of the natural-system identities at one state (docs/models.md 1).
///
/// Each is a dimensionless ratio that is zero in exact arithmetic and of the
/// order of machine precision for a correct model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct IdentityResiduals {
    /// `|M - M^T|_F / |M|_F`.
    pub mass_asymmetry: f64,
    /// Smallest eigenvalue of `M` divided by its largest (must be > 0).
    pub mass_min_eig_ratio: f64,
    /// `|C(q, 0)|_F / |M|_F` (units of `M`).
    pub coriolis_at_rest: f64,
    /// `|Mdot - C - C^T|_F / max(|Mdot|_F, |C|_F, tiny)`.
    pub mdot_vs_c: f64,
    /// `|x^T (Mdot - 2C) x| / (|x|^2 max(|Mdot|_F, |C|_F, tiny))` for the given `x`.
    pub skew: f64,
    /// `|C qd - (ID(q, qd, 0) - g)| / max(|C qd|, |g|, tiny)`.
    pub velocity_product: f64,
    /// `|1/2 qd^T M qd - T_direct| / max(T_direct, tiny)`.
    pub kinetic_energy: f64,
}

impl IdentityResiduals {
    /// The largest of the equality residuals (not the eigenvalue ratio).
    pub fn worst(&self) -> f64 {
        [
            self.mass_asymmetry,
            self.coriolis_at_rest,
            self.mdot_vs_c,
            self.skew,
            self.velocity_product,
            self.kinetic_energy,
        ]
        .into_iter()
        .fold(0.0, f64::max)
    }
}

/// Scratch for [`identity_residuals`], built once per model.
#[derive(Debug, Clone)]
pub struct IdentityWorkspace {
    terms: Terms,
    c0: DMatrix<f64>,
    tau: DVector<f64>,
}

impl IdentityWorkspace {
    /// Buffers for a system with `nq` coordinates.
    pub fn new(nq: usize) -> Self {
        Self {
            terms: Terms::new(nq),
            c0: DMatrix::zeros(nq, nq),
            tau: DVector::zeros(nq),
        }
    }
}

/// Evaluates every identity of docs/models.md 1 at `(q, qd)` with test vector `x`:
///
/// ```text
/// M = M^T > 0,  C(q, 0) = 0,  Mdot = C + C^T,  x^T (Mdot - 2C) x = 0,
/// C qd = ID(q, qd, 0) - g,    1/2 qd^T M qd = T(q, qd)
/// ```
///
/// # Errors
/// The model's errors for a bad state; a wrong `x` length.
///
/// # References
/// docs/models.md 1; [TA81] sec. 2 (skew symmetry, energy); Featherstone 2008 (RNEA).
pub fn identity_residuals(
    sys: &dyn NaturalSystem,
    q: &[f64],
    qd: &[f64],
    x: &[f64],
    ws: &mut IdentityWorkspace,
) -> Result<IdentityResiduals> {
    let n = sys.nq();
    if x.len() != n || ws.tau.len() != n {
        return Err(VerifyError::InvalidOption {
            what: "x / workspace".into(),
            reason: format!("expected length {n}, got {} / {}", x.len(), ws.tau.len()),
        });
    }
    let tiny = f64::MIN_POSITIVE.sqrt();
    sys.terms(q, qd, &mut ws.terms)?;
    let t = &ws.terms;
    let m_norm = t.m.norm().max(tiny);
    let mass_asymmetry = (&t.m - t.m.transpose()).norm() / m_norm;
    let sym = (&t.m + t.m.transpose()) * 0.5;
    let eig = sym.symmetric_eigenvalues();
    let (lo, hi) = eig
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    let mass_min_eig_ratio = lo / hi.abs().max(tiny);

    let zeros = vec![0.0; n];
    sys.coriolis_matrix(q, &zeros, &mut ws.c0)?;
    let coriolis_at_rest = ws.c0.norm() / m_norm;

    let scale = t.mdot.norm().max(t.c.norm()).max(tiny);
    let mdot_vs_c = (&t.mdot - &t.c - t.c.transpose()).norm() / scale;
    let xv = DVector::from_column_slice(x);
    let skew_form = (xv.transpose() * (&t.mdot - &t.c * 2.0) * &xv)[(0, 0)];
    let skew = skew_form.abs() / (xv.norm_squared().max(tiny) * scale);

    let qdv = DVector::from_column_slice(qd);
    let cqd = &t.c * &qdv;
    sys.inverse_dynamics(q, qd, &zeros, &mut ws.tau)?;
    let vp = &ws.tau - &t.g;
    let velocity_product = (&cqd - vp).norm() / cqd.norm().max(t.g.norm()).max(tiny);

    let t_m = 0.5 * (qdv.transpose() * &t.m * &qdv)[(0, 0)];
    let t_direct = sys.kinetic_energy(q, qd)?;
    let kinetic_energy = (t_m - t_direct).abs() / t_direct.abs().max(tiny);

    Ok(IdentityResiduals {
        mass_asymmetry,
        mass_min_eig_ratio,
        coriolis_at_rest,
        mdot_vs_c,
        skew,
        velocity_product,
        kinetic_energy,
    })
}
