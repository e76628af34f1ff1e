//! The linear-quadratic estimators [`lqe`] / [`kalman`] (continuous time) and [`dlqe`]
//! (discrete time), each the regulator of the dual problem.

use faer::{Mat, MatRef};

use super::weights::{check_weights, ESTIMATOR_COST};
use super::{with_cross, LqeSolution, Riccati};
use crate::error::Result;
use crate::linalg::checks::{check_dims, square_order};
use crate::riccati::{care, dare, RiccatiSolution};

/// An estimator entry point `$name(A, G, C, Q_N, R_N, N_N)` solved by `$solver` on the
/// dual problem ([`estimate`]).
macro_rules! estimator_fn {
    ($(#[$doc:meta])* $name:ident, $solver:path) => {
        $(#[$doc])*
        pub fn $name(
            a: MatRef<'_, f64>,
            g: MatRef<'_, f64>,
            c: MatRef<'_, f64>,
            qn: MatRef<'_, f64>,
            rn: MatRef<'_, f64>,
            nn: Option<MatRef<'_, f64>>,
        ) -> Result<LqeSolution> {
            estimate($solver, a, &Noise { g, c, qn, rn, nn })
        }
    };
}

estimator_fn! {
    /// Continuous-time Kalman-Bucy estimator for `xd = A x + B u + G w`, `y = C x + v`
    /// with `E[w w^T] = Q_N`, `E[v v^T] = R_N`, `E[w v^T] = N_N`: `L = (P C^T + G N_N) R_N^-1`
    /// with `P` the stabilizing solution of the dual CARE
    /// `A P + P A^T - (P C^T + G N_N) R_N^-1 (C P + N_N^T G^T) + G Q_N G^T = 0`,
    /// i.e. [`care`] on `(A^T, C^T, G Q_N G^T, R_N, S = G N_N)`.
    ///
    /// The noise statistics must be covariances: `Q_N >= 0`, `R_N > 0` and, with `N_N`,
    /// `[[Q_N, N_N], [N_N^T, R_N]] >= 0`, to [`WEIGHT_TOL`](super::WEIGHT_TOL) as for [`lqr`](super::lqr).
    ///
    /// # Errors
    /// As [`care`]; shape errors name the dual problem's matrices;
    /// [`SynthError::NotPositiveDefinite`](crate::SynthError) naming `Q`, `R` or `N` when
    /// the covariances fail that check.
    ///
    /// # Examples
    /// ```
    /// use faer::mat;
    /// // xd = w, y = x + v, Q_N = R_N = 1: P = 1, L = 1.
    /// let s = agon_synth::lqe(mat![[0.0]].as_ref(), mat![[1.0]].as_ref(), mat![[1.0]].as_ref(), mat![[1.0]].as_ref(), mat![[1.0]].as_ref(), None).unwrap();
    /// assert!((s.l[(0, 0)] - 1.0).abs() < 1e-12);
    /// ```
    ///
    /// # References
    /// Kalman, Bucy 1961; python-control `lqe`.
    lqe,
    care
}

estimator_fn! {
    /// [`lqe`] under its other name.
    ///
    /// # Errors
    /// As [`lqe`].
    kalman,
    care
}

estimator_fn! {
    /// Discrete-time steady-state Kalman predictor for `x+ = A x + B u + G w`,
    /// `y = C x + v`: `L = (A P C^T + G N_N)(C P C^T + R_N)^-1` with `P` the stabilizing
    /// solution of the dual DARE (the predictor form: `xhat+ = A xhat + B u + L (y - C xhat)`).
    ///
    /// The covariances are checked as for [`lqe`].
    ///
    /// # Errors
    /// As [`dare`], and [`SynthError::NotPositiveDefinite`](crate::SynthError) as for [`lqe`].
    ///
    /// # References
    /// Anderson, Moore, "Optimal Filtering", 1979, ch. 4; python-control `dlqe`.
    dlqe,
    dare
}

/// The noise model of an estimator: `G` (noise input), `C` (measurement) and the
/// covariances `Q_N`, `R_N` and, if any, the cross covariance `N_N`.
struct Noise<'a> {
    g: MatRef<'a, f64>,
    c: MatRef<'a, f64>,
    qn: MatRef<'a, f64>,
    rn: MatRef<'a, f64>,
    nn: Option<MatRef<'a, f64>>,
}

/// The dual problem `(A^T, C^T, G Q_N G^T, S = G N_N)`.
type Dual = (Mat<f64>, Mat<f64>, Mat<f64>, Option<Mat<f64>>);

/// The estimator as the regulator of the dual problem, solved by `solver`.
fn estimate(solver: Riccati, a: MatRef<'_, f64>, noise: &Noise<'_>) -> Result<LqeSolution> {
    let (at, ct, gq, s) = dual(a, noise)?;
    check_weights(
        noise.qn,
        noise.rn,
        noise.nn,
        ["Q", "R", "N"],
        ESTIMATOR_COST,
    )?;
    let opts = with_cross(s.as_ref().map(|s| s.as_ref()));
    Ok(estimator(solver(
        at.as_ref(),
        ct.as_ref(),
        gq.as_ref(),
        noise.rn,
        &opts,
    )?))
}

/// Checks the shapes of the noise model against `A` and forms the dual problem.
fn dual(a: MatRef<'_, f64>, noise: &Noise<'_>) -> Result<Dual> {
    let Noise { g, c, qn, nn, .. } = *noise;
    let n = square_order("A", a)?;
    check_dims("G (noise input, n x k)", g, n, g.ncols())?;
    check_dims("C (measurement, p x n)", c, c.nrows(), n)?;
    check_dims(
        "Q (process noise covariance, k x k)",
        qn,
        g.ncols(),
        g.ncols(),
    )?;
    if let Some(nm) = nn {
        check_dims("N (cross covariance, k x p)", nm, g.ncols(), c.nrows())?;
    }
    let gq = g * qn * g.transpose();
    // Symmetrize G Q G^T against rounding.
    let gq = Mat::from_fn(n, n, |i, j| 0.5 * (gq[(i, j)] + gq[(j, i)]));
    let s = nn.map(|nm| g * nm);
    Ok((a.transpose().to_owned(), c.transpose().to_owned(), gq, s))
}

/// The estimator's view of the dual regulator's Riccati solution: `L = K^T`, `P = X`.
fn estimator(sol: RiccatiSolution) -> LqeSolution {
    LqeSolution {
        l: sol.k.transpose().to_owned(),
        p: sol.x,
        poles: sol.closed_loop_poles,
        residual: sol.residual,
        status: sol.status,
    }
}
