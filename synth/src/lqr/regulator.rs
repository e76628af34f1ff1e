//! The linear-quadratic regulators [`lqr`] (continuous time) and [`dlqr`] (discrete
//! time): the weights are checked, then the Riccati equation of the time domain is solved.

use faer::MatRef;

use super::weights::{check_weights, REGULATOR_COST};
use super::{with_cross, LqrSolution};
use crate::error::Result;
use crate::riccati::{care, dare, RiccatiSolution};

/// A regulator entry point `$name(A, B, Q, R, S)` solved by `$solver`: the weights are
/// checked ([`check_weights`]), then `$solver` with the cross term `S` gives `K` and `X`.
macro_rules! regulator_fn {
    ($(#[$doc:meta])* $name:ident, $solver:path) => {
        $(#[$doc])*
        pub fn $name(
            a: MatRef<'_, f64>,
            b: MatRef<'_, f64>,
            q: MatRef<'_, f64>,
            r: MatRef<'_, f64>,
            s: Option<MatRef<'_, f64>>,
        ) -> Result<LqrSolution> {
            check_weights(q, r, s, ["Q", "R", "S"], REGULATOR_COST)?;
            Ok(regulator($solver(a, b, q, r, &with_cross(s))?))
        }
    };
}

regulator_fn! {
    /// Continuous-time LQR: minimizes `integral x^T Q x + 2 x^T S u + u^T R u` for
    /// `xd = A x + B u` with `K = R^-1 (B^T X + S^T)`, `X` the stabilizing solution of
    /// `A^T X + X A - (X B + S) R^-1 (B^T X + S^T) + Q = 0`.
    ///
    /// The cost must be one a minimum exists for: `Q >= 0`, `R > 0` and, with `S`,
    /// `[[Q, S], [S^T, R]] >= 0`, each to [`WEIGHT_TOL`](super::WEIGHT_TOL) relative to its Frobenius norm
    /// ([`care`] itself accepts an indefinite `Q`, as H-infinity problems need).
    ///
    /// # Errors
    /// As [`care`], and [`SynthError::NotPositiveDefinite`](crate::SynthError) naming `Q`,
    /// `R` or `S` when the weights fail that check.
    ///
    /// # Examples
    /// ```
    /// use faer::mat;
    /// // xd = u, Q = 1, R = 1: K = 1, pole -1.
    /// let s = agon_synth::lqr(mat![[0.0]].as_ref(), mat![[1.0]].as_ref(), mat![[1.0]].as_ref(), mat![[1.0]].as_ref(), None).unwrap();
    /// assert!((s.k[(0, 0)] - 1.0).abs() < 1e-12);
    /// ```
    ///
    /// # References
    /// Kalman 1960, "Contributions to the theory of optimal control"; python-control `lqr`.
    lqr,
    care
}

regulator_fn! {
    /// Discrete-time LQR for `x+ = A x + B u`: `K = (R + B^T X B)^-1 (B^T X A + S^T)`
    /// with `X` the stabilizing solution of
    /// `A^T X A - X - (A^T X B + S)(R + B^T X B)^-1 (B^T X A + S^T) + Q = 0`.
    ///
    /// The weights are checked as for [`lqr`].
    ///
    /// # Errors
    /// As [`dare`], and [`SynthError::NotPositiveDefinite`](crate::SynthError) as for [`lqr`].
    ///
    /// # Examples
    /// ```
    /// use faer::mat;
    /// // x+ = x + u, Q = R = 1: X = (1 + sqrt 5) / 2, K = X / (1 + X).
    /// let s = agon_synth::dlqr(mat![[1.0]].as_ref(), mat![[1.0]].as_ref(), mat![[1.0]].as_ref(), mat![[1.0]].as_ref(), None).unwrap();
    /// let x = (1.0 + 5f64.sqrt()) / 2.0;
    /// assert!((s.k[(0, 0)] - x / (1.0 + x)).abs() < 1e-12);
    /// ```
    ///
    /// # References
    /// python-control `dlqr`.
    dlqr,
    dare
}

/// The regulator's view of a Riccati solution.
fn regulator(sol: RiccatiSolution) -> LqrSolution {
    LqrSolution {
        k: sol.k,
        x: sol.x,
        poles: sol.closed_loop_poles,
        residual: sol.residual,
        status: sol.status,
    }
}
