//! The discrete-time algebraic Riccati equation.

use faer::linalg::solvers::{DenseSolveCore, Solve};
use faer::{Mat, MatRef};

use super::balance::Balanced;
use super::diagnostics::{dare_residual, fail_status};
use super::driver::riccati_fns;
use super::newton::refine_dare;
use super::sda::sda_dare;
use super::{DareOptions, RiccatiSolution};
use crate::error::Result;
use crate::structure::Domain;

riccati_fns! {
    /// Solves `A^T X A - X - (A^T X B + S)(R + B^T X B)^-1 (B^T X A + S^T) + Q = 0` for the
    /// stabilizing `X` (`A - B K` Schur stable, `K = (R + B^T X B)^-1 (B^T X A + S^T)`).
    ///
    /// The equation is solved in the equivalent G form `X = A^T X (I + G X)^-1 A + Q` with
    /// `G = B R^-1 B^T` and, with `S`, `A - B R^-1 S^T` and `Q - S R^-1 S^T` in place of `A`
    /// and `Q`, after symplectic balancing (`D^-1 A D`, `D^-1 G D^-1`, `D Q D`, see
    /// [`crate::riccati`]; verdicts are taken on the balanced problem). The relative
    /// residual reported is that of the balanced G form:
    /// `|A^T X (I + G X)^-1 A - X + Q|_F / max(1, |Q|_F + |X|_F + |A^T X (I + G X)^-1 A|_F)`.
    ///
    /// Method: structure-preserving doubling, then Newton (Hewer) refinement
    /// (see [`crate::riccati`]).
    ///
    /// # Errors
    /// As [`care`](super::care): [`SynthError::NotSquare`](crate::SynthError::NotSquare), [`SynthError::DimensionMismatch`](crate::SynthError::DimensionMismatch),
    /// [`SynthError::NotSymmetric`](crate::SynthError::NotSymmetric), [`SynthError::NotPositiveDefinite`](crate::SynthError::NotPositiveDefinite) (for `R`),
    /// [`SynthError::NonFinite`](crate::SynthError::NonFinite).
    ///
    /// # Examples
    /// ```
    /// use agon_synth::riccati::{dare, DareOptions, RiccatiStatus};
    /// use faer::mat;
    /// // scalar a = 2, b = 1, q = 1, r = 1: x^2 - 4 x - 1 = 0, x = 2 + sqrt 5
    /// let (a, b, q, r) = (mat![[2.0]], mat![[1.0]], mat![[1.0]], mat![[1.0]]);
    /// let sol = dare(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), &DareOptions::default()).unwrap();
    /// assert_eq!(sol.status, RiccatiStatus::Ok);
    /// assert!((sol.x[(0, 0)] - (2.0 + 5f64.sqrt())).abs() < 1e-12);
    /// ```
    ///
    /// # References
    /// [CFL05] (doubling); [H71] (Newton refinement); see [`crate::riccati`].
    dare,
    /// Solves `X = A^T X (I + G X)^-1 A + Q` for the stabilizing `X` (`(I + G X)^-1 A` Schur
    /// stable), with `G` symmetric positive semidefinite (possibly singular) given directly.
    ///
    /// Relative residual as for [`dare`]. `k` of the result is `0 x n`; `opts.s` must be `None`.
    ///
    /// # Errors
    /// [`SynthError::NotSquare`](crate::SynthError::NotSquare) for `A`; [`SynthError::DimensionMismatch`](crate::SynthError::DimensionMismatch) for `G`, `Q` or
    /// a given `S`; [`SynthError::NotSymmetric`](crate::SynthError::NotSymmetric) for `G` or `Q`; [`SynthError::NonFinite`](crate::SynthError::NonFinite).
    ///
    /// # Examples
    /// ```
    /// use agon_synth::riccati::{dare_g, DareOptions};
    /// use faer::mat;
    /// // a = 2, g = 1, q = 1: same as b = r = 1, x = 2 + sqrt 5
    /// let sol = dare_g(mat![[2.0]].as_ref(), mat![[1.0]].as_ref(), mat![[1.0]].as_ref(), &DareOptions::default()).unwrap();
    /// assert!((sol.x[(0, 0)] - (2.0 + 5f64.sqrt())).abs() < 1e-12);
    /// ```
    ///
    /// # References
    /// As [`dare`].
    dare_g,
    Domain::Discrete,
    DareOptions
}

/// The solver proper, on a balanced problem.
pub(super) fn solve_balanced(bal: &Balanced, opts: &DareOptions<'_>) -> RiccatiSolution {
    let (a, g, q) = bal.parts();
    let n = a.nrows();
    let stage = sda_dare(a, g, q, opts.max_iterations);
    let mut sol = RiccatiSolution::unsolved(n, stage.asymmetry, f64::NAN, stage.iterations);
    let Some(x0) = stage.x else {
        sol.status = fail_status(Domain::Discrete, a, g, q, f64::NAN, false, f64::NAN);
        return sol;
    };
    let Some(refined) = refine_dare(a, g, q, x0, opts.max_refinement_steps) else {
        sol.status = fail_status(Domain::Discrete, a, g, q, f64::NAN, false, f64::NAN);
        return sol;
    };
    sol.refinement_steps = refined.steps;
    sol.residual = refined.residual;
    let Some((_, _, ac)) = dare_residual(a, g, q, refined.x.as_ref()) else {
        sol.status = fail_status(Domain::Discrete, a, g, q, refined.residual, false, f64::NAN);
        return sol;
    };
    let poles: Vec<(f64, f64)> = match ac.eigenvalues() {
        Ok(ev) => ev.iter().map(|c| (c.re, c.im)).collect(),
        Err(_) => Vec::new(),
    };
    let radius = poles.iter().map(|p| p.0.hypot(p.1)).fold(0.0, f64::max);
    let stable = poles.len() == n && radius < 1.0;
    let w = Mat::<f64>::identity(n, n) + g * &refined.x;
    let winv = w.partial_piv_lu().inverse();
    sol.condition_estimate = norm_1(w.as_ref()) * norm_1(winv.as_ref());
    let accepted = stable && refined.residual <= opts.accept_residual;
    sol.accept(accepted, refined.x, poles, radius, || {
        fail_status(
            Domain::Discrete,
            a,
            g,
            q,
            refined.residual,
            stable,
            f64::NAN,
        )
    });
    sol
}

fn norm_1(m: MatRef<'_, f64>) -> f64 {
    (0..m.ncols())
        .map(|j| (0..m.nrows()).map(|i| m[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// The DARE gain `K = (R + B^T X B)^-1 (B^T X A + S^T)` of a stabilizing `X`.
pub(super) fn gain(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    s: Option<MatRef<'_, f64>>,
    x: MatRef<'_, f64>,
) -> Mat<f64> {
    let btx = b.transpose() * x;
    let lhs = r + &btx * b;
    let mut k = &btx * a;
    if let Some(s) = s {
        k += s.transpose();
    }
    lhs.partial_piv_lu().solve_in_place(k.as_mut());
    k
}
