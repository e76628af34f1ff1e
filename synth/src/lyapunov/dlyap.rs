//! The discrete-time Lyapunov (Stein) equation by Bartels-Stewart.

use faer::{Mat, MatRef};

use super::quasi::stein_quasi;
use super::schur::{real_schur, RealSchur};
use super::{
    asymmetry, check_shape, check_square, min_gap, symmetrize, LyapunovSolution, LyapunovStatus,
    SYMMETRY_TOL,
};
use crate::error::Result;

/// Solves `A X A^T - X + Q = 0` (python-control's `dlyap(A, Q)`; SciPy's
/// `solve_discrete_lyapunov(A, Q)`).
///
/// The solution is unique iff no product of two eigenvalues of `A` equals 1; if `A` is
/// Schur stable and `Q >= 0`, `X >= 0`. The residual is
/// `|A X A^T - X + Q|_F / max(1, |Q|_F + |X|_F + |A X A^T|_F)`.
///
/// # Errors
/// [`SynthError::NotSquare`](crate::SynthError::NotSquare) for `A`,
/// [`SynthError::DimensionMismatch`](crate::SynthError::DimensionMismatch) for `Q`,
/// [`SynthError::NonFinite`](crate::SynthError::NonFinite) for NaN or infinite entries.
///
/// # Examples
/// ```
/// use agon_synth::lyapunov::dlyap;
/// use faer::mat;
/// // 0.25 x - x + 3 = 0  =>  x = 4
/// let s = dlyap(mat![[0.5]].as_ref(), mat![[3.0]].as_ref()).unwrap();
/// assert!((s.x[(0, 0)] - 4.0).abs() < 1e-14);
/// ```
///
/// # References
/// [BS72] section 2 adapted to the Stein equation as in [Ba82].
pub fn dlyap(a: MatRef<'_, f64>, q: MatRef<'_, f64>) -> Result<LyapunovSolution> {
    solve(a, q, false)
}

/// Solves `A^T X A - X + Q = 0` (the observability-type Stein equation).
///
/// Residual `|A^T X A - X + Q|_F / max(1, |Q|_F + |X|_F + |A^T X A|_F)`.
///
/// # Errors
/// As [`dlyap`].
///
/// # Examples
/// ```
/// use agon_synth::lyapunov::dlyap_t;
/// use faer::mat;
/// let s = dlyap_t(mat![[0.0, 1.0], [0.0, 0.0]].as_ref(), faer::Mat::<f64>::identity(2, 2).as_ref()).unwrap();
/// // X = Q + A^T Q A = diag(1, 2)
/// assert!((s.x[(1, 1)] - 2.0).abs() < 1e-14 && s.x[(0, 1)].abs() < 1e-14);
/// ```
///
/// # References
/// [Ba82].
pub fn dlyap_t(a: MatRef<'_, f64>, q: MatRef<'_, f64>) -> Result<LyapunovSolution> {
    solve(a, q, true)
}

fn solve(a: MatRef<'_, f64>, q: MatRef<'_, f64>, transposed: bool) -> Result<LyapunovSolution> {
    let n = check_square("A", a)?;
    check_shape("Q", q, n, n)?;
    let Some(schur) = real_schur(a) else {
        return Ok(LyapunovSolution::failed(
            n,
            n,
            LyapunovStatus::NoConvergence,
        ));
    };
    let (mut x, singular) = solve_with_schur(&schur, q, transposed);
    if singular {
        let gap = min_gap(&schur.eig, &schur.eig, true);
        return Ok(LyapunovSolution::failed(
            n,
            n,
            LyapunovStatus::Singular { min_gap: gap },
        ));
    }
    if asymmetry(q) <= SYMMETRY_TOL {
        symmetrize(&mut x);
    }
    let axa = if transposed {
        a.transpose() * &x * a
    } else {
        a * &x * a.transpose()
    };
    let r = &axa - &x + q;
    let residual = r.norm_l2() / (q.norm_l2() + x.norm_l2() + axa.norm_l2()).max(1.0);
    Ok(LyapunovSolution {
        x,
        residual,
        status: LyapunovStatus::Ok,
    })
}

/// `X` of `A X A^T - X + Q = 0` (with `transposed`, `A^T X A - X + Q = 0`) from the
/// Schur form of `A`; the flag says the equation was singular to working precision.
pub(crate) fn solve_with_schur(
    schur: &RealSchur,
    q: MatRef<'_, f64>,
    transposed: bool,
) -> (Mat<f64>, bool) {
    // transposed: T^T Y T - Y = -F with Y = P W:  (P T^T P) W T - W = -P F.
    // otherwise:  T Y T^T - Y = -F with Y = W P:  T W (P T^T P) - W = -F P.
    super::schur::bartels_stewart(schur, q, transposed, stein_quasi)
}
