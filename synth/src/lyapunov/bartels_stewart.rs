//! The Bartels-Stewart frame and driver shared by the Lyapunov and Stein solvers: input
//! checks, the transform to and from the real Schur basis around a quasi-triangular
//! kernel, the singularity verdict, symmetrization and the residual.

use faer::{Mat, MatRef};

use super::quasi::{stein_quasi, sylvester_quasi};
use super::{min_gap, LyapunovSolution, LyapunovStatus};
use crate::error::Result;
use crate::linalg::checks::{check_shape, check_square, SYMMETRY_TOL};
use crate::linalg::kernels::{asymmetry, symmetrize};
use crate::linalg::schur::{real_schur, RealSchur};
use crate::structure::Domain;

/// `P T^T P` with `P` the reversal permutation: upper quasi-triangular when `T` is.
pub(crate) fn flip_transpose(t: MatRef<'_, f64>) -> Mat<f64> {
    let n = t.nrows();
    Mat::from_fn(n, n, |i, j| t[(n - 1 - j, n - 1 - i)])
}

/// `P M` (rows reversed).
pub(crate) fn flip_rows(m: MatRef<'_, f64>) -> Mat<f64> {
    let r = m.nrows();
    Mat::from_fn(r, m.ncols(), |i, j| m[(r - 1 - i, j)])
}

/// `M P` (columns reversed).
pub(crate) fn flip_cols(m: MatRef<'_, f64>) -> Mat<f64> {
    let c = m.ncols();
    Mat::from_fn(m.nrows(), c, |i, j| m[(i, c - 1 - j)])
}

/// `X` of the Lyapunov equation of `domain` from the Schur form of `A`: continuous
/// `A X + X A^T + Q = 0` (with `transposed`, `A^T X + X A + Q = 0`), discrete
/// `A X A^T - X + Q = 0` (with `transposed`, `A^T X A - X + Q = 0`). The flag says the
/// equation was singular to working precision.
///
/// With `Y = P W` (transposed) or `Y = W P`, `P` the flip, the quasi-triangular
/// equations are, continuous: `T^T Y + Y T = -F`, i.e. `(P T^T P) W + W T = -P F`, or
/// `T Y + Y T^T = -F`, i.e. `T W + W (P T^T P) = -F P` ([`sylvester_quasi`]); discrete:
/// `T^T Y T - Y = -F`, i.e. `(P T^T P) W T - W = -P F`, or `T Y T^T - Y = -F`, i.e.
/// `T W (P T^T P) - W = -F P` ([`stein_quasi`]).
pub(crate) fn solve_with_schur(
    domain: Domain,
    schur: &RealSchur,
    q: MatRef<'_, f64>,
    transposed: bool,
) -> (Mat<f64>, bool) {
    let kernel: QuasiKernel = match domain {
        Domain::Continuous => sylvester_quasi,
        Domain::Discrete => stein_quasi,
    };
    bartels_stewart(schur, q, transposed, kernel)
}

/// A quasi-triangular kernel: solves `T_a W op T_b = F` in place (Sylvester or Stein
/// form); returns whether the equation was singular to working precision.
pub(crate) type QuasiKernel = fn(MatRef<'_, f64>, MatRef<'_, f64>, faer::MatMut<'_, f64>) -> bool;

/// The Bartels-Stewart frame shared by the Lyapunov and Stein solvers: with
/// `A = Z T Z^T`, transform `Q` to `F = Z^T Q Z`, solve the quasi-triangular equation
/// with `kernel` (the second factor `T^T` written as `P T^T P`, `P` the flip, so that
/// both factors are upper quasi-triangular), and transform back `X = Z Y Z^T`.
/// `transposed` selects the `A^T`-first form. Returns `X` and the singularity flag.
///
/// # References
/// Bartels, Stewart, "Solution of the matrix equation AX + XB = C", CACM 15, 1972.
pub(crate) fn bartels_stewart(
    schur: &RealSchur,
    q: MatRef<'_, f64>,
    transposed: bool,
    kernel: QuasiKernel,
) -> (Mat<f64>, bool) {
    let z = schur.z.as_ref();
    let f = z.transpose() * q * z;
    let ft = flip_transpose(schur.t.as_ref());
    let (y, singular) = if transposed {
        let mut w = flip_rows((-&f).as_ref());
        let s = kernel(ft.as_ref(), schur.t.as_ref(), w.as_mut());
        (flip_rows(w.as_ref()), s)
    } else {
        let mut w = flip_cols((-&f).as_ref());
        let s = kernel(schur.t.as_ref(), ft.as_ref(), w.as_mut());
        (flip_cols(w.as_ref()), s)
    };
    (z * y * z.transpose(), singular)
}

/// A relative residual `(A, Q, X, transposed) -> r` of one of the symmetric equations.
pub(crate) type Residual = fn(MatRef<'_, f64>, MatRef<'_, f64>, MatRef<'_, f64>, bool) -> f64;

/// The driver of [`super::lyap`], [`super::lyap_t`], [`super::dlyap`] and
/// [`super::dlyap_t`]: checks `A` square and `Q` `n x n` (finite), takes the real Schur
/// form of `A` ([`LyapunovStatus::NoConvergence`] if it fails), solves with
/// [`bartels_stewart`] and `kernel` ([`LyapunovStatus::Singular`] with the eigenvalue
/// gap, continuous or `discrete`, if singular), symmetrizes `X` when `Q` is symmetric
/// and reports `residual`.
pub(crate) fn solve_symmetric(
    a: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    transposed: bool,
    discrete: bool,
    kernel: QuasiKernel,
    residual: Residual,
) -> Result<LyapunovSolution> {
    let n = check_square("A", a)?;
    check_shape("Q", q, n, n)?;
    let Some(schur) = real_schur(a) else {
        return Ok(LyapunovSolution::failed(
            n,
            n,
            LyapunovStatus::NoConvergence,
        ));
    };
    let (mut x, singular) = bartels_stewart(&schur, q, transposed, kernel);
    if singular {
        let gap = min_gap(&schur.eig, &schur.eig, discrete);
        return Ok(LyapunovSolution::failed(
            n,
            n,
            LyapunovStatus::Singular { min_gap: gap },
        ));
    }
    if asymmetry(q) <= SYMMETRY_TOL {
        symmetrize(&mut x);
    }
    let residual = residual(a, q, x.as_ref(), transposed);
    Ok(LyapunovSolution {
        x,
        residual,
        status: LyapunovStatus::Ok,
    })
}
