//! For users who implement [`NaturalSystem`] for their own machine: one call that checks
//! a model against the identities of docs/models.md 1, and proptest strategies for their
//! own property tests.

use agon_plant::NaturalSystem;
use proptest::prelude::*;

use crate::error::Result;
use crate::identities::{identity_residuals, IdentityWorkspace};
use crate::property::{check, Identities, MassMatrix, PropertyReport, SampleOptions, Skew};
use crate::sampling::Block;

/// Checks `sys` over the box `q_lo <= q <= q_hi`, `|qd| <= qd_max`: `mass-matrix`,
/// `skew` and `identities`, each on `samples` scrambled-Sobol points (seed 1), and
/// returns their reports (see [`PropertyReport::fails`] and the counterexample).
///
/// # Errors
/// A box of the wrong length or an empty sample.
///
/// # Examples
/// A pendulum of mass `m` on a massless rod of length `l`:
/// `M = m l^2`, `C = 0`, `g = m g0 l sin q`.
/// ```
/// use agon_plant::{NaturalSystem, PlantError, Result};
/// use nalgebra::{DMatrix, DVector};
///
/// #[derive(Debug)]
/// struct Pendulum { m: f64, l: f64 }
///
/// impl NaturalSystem for Pendulum {
///     fn nq(&self) -> usize { 1 }
///     fn check_configuration(&self, q: &[f64]) -> Result<()> {
///         match q {
///             [v] if v.is_finite() => Ok(()),
///             _ => Err(PlantError::DimensionMismatch { what: "q".into(), expected: 1, got: q.len() }),
///         }
///     }
///     fn mass_matrix(&self, _q: &[f64], m: &mut DMatrix<f64>) -> Result<()> {
///         m[(0, 0)] = self.m * self.l * self.l;
///         Ok(())
///     }
///     fn coriolis_matrix(&self, _q: &[f64], _qd: &[f64], c: &mut DMatrix<f64>) -> Result<()> {
///         c.fill(0.0);
///         Ok(())
///     }
///     fn gravity(&self, q: &[f64], g: &mut DVector<f64>) -> Result<()> {
///         g[0] = self.m * 9.81 * self.l * q[0].sin();
///         Ok(())
///     }
///     fn mass_matrix_dot(&self, _q: &[f64], _qd: &[f64], md: &mut DMatrix<f64>) -> Result<()> {
///         md.fill(0.0);
///         Ok(())
///     }
///     fn inverse_dynamics(&self, q: &[f64], _qd: &[f64], qdd: &[f64], tau: &mut DVector<f64>) -> Result<()> {
///         tau[0] = self.m * self.l * self.l * qdd[0] + self.m * 9.81 * self.l * q[0].sin();
///         Ok(())
///     }
///     fn potential_energy(&self, q: &[f64]) -> Result<f64> {
///         Ok(self.m * 9.81 * self.l * (1.0 - q[0].cos()))
///     }
///     fn kinetic_energy(&self, _q: &[f64], qd: &[f64]) -> Result<f64> {
///         Ok(0.5 * self.m * (self.l * qd[0]).powi(2))
///     }
/// }
///
/// let p = Pendulum { m: 2.0, l: 0.5 };
/// let reports = agon_verify::testing::check_natural_system(&p, &[-3.0], &[3.0], 2.0, 500).unwrap();
/// assert!(reports.iter().all(|r| !r.fails()), "{reports:#?}");
/// ```
pub fn check_natural_system(
    sys: &dyn NaturalSystem,
    q_lo: &[f64],
    q_hi: &[f64],
    qd_max: f64,
    samples: u64,
) -> Result<Vec<PropertyReport>> {
    let n = sys.nq();
    if q_lo.len() != n || q_hi.len() != n {
        return Err(crate::VerifyError::InvalidOption {
            what: "q box".into(),
            reason: format!(
                "expected {n} lower and upper bounds, got {} and {}",
                q_lo.len(),
                q_hi.len()
            ),
        });
    }
    let q = Block::new("q", q_lo.to_vec(), q_hi.to_vec());
    let qd = Block::new("qd", vec![-qd_max; n], vec![qd_max; n]);
    let o = SampleOptions {
        samples,
        ..SampleOptions::default()
    };
    Ok(vec![
        check(&MassMatrix::new(sys, q.clone()), &o)?,
        check(&Skew::new(sys, q.clone(), qd.clone()), &o)?,
        check(&Identities::new(sys, q, qd), &o)?,
    ])
}

/// A proptest strategy for states `(q, qd)` of an `n`-coordinate system with
/// `q_lo <= q <= q_hi` and `|qd| <= qd_max`.
pub fn states(q_lo: Vec<f64>, q_hi: Vec<f64>, qd_max: f64) -> BoxedStrategy<(Vec<f64>, Vec<f64>)> {
    let q: Vec<_> = q_lo.into_iter().zip(q_hi).map(|(l, h)| l..=h).collect();
    let n = q.len();
    (q, proptest::collection::vec(-qd_max..=qd_max, n)).boxed()
}

/// The largest identity residual of `sys` at `(q, qd)` (relative, about `1e-15` for a
/// correct model): for use inside `proptest!` with [`states`].
///
/// # Errors
/// The model's errors at the state.
pub fn worst_identity_residual(sys: &dyn NaturalSystem, q: &[f64], qd: &[f64]) -> Result<f64> {
    let mut ws = IdentityWorkspace::new(sys.nq());
    Ok(identity_residuals(sys, q, qd, qd, &mut ws)?.worst())
}
