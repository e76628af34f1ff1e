//! The continuous-time Lyapunov equation by Bartels-Stewart.

use faer::MatRef;

use super::bartels_stewart::solve_symmetric;
use super::quasi::sylvester_quasi;
use super::LyapunovSolution;
use crate::error::Result;

/// Solves `A X + X A^T + Q = 0` (python-control's `lyap(A, Q)` convention; SciPy's
/// `solve_continuous_lyapunov(A, -Q)`).
///
/// The solution is unique iff no two eigenvalues of `A` sum to zero; if `A` is Hurwitz
/// and `Q >= 0`, `X >= 0` is the controllability-type Gramian. `X` is symmetrized
/// when `Q` is symmetric. The residual is
/// `|A X + X A^T + Q|_F / max(1, |Q|_F + |A X|_F + |X A^T|_F)`.
///
/// # Errors
/// [`SynthError::NotSquare`](crate::SynthError::NotSquare) for `A`,
/// [`SynthError::DimensionMismatch`](crate::SynthError::DimensionMismatch) for `Q`,
/// [`SynthError::NonFinite`](crate::SynthError::NonFinite) for NaN or infinite entries.
///
/// # Examples
/// ```
/// use agon_synth::lyapunov::{lyap, LyapunovStatus};
/// use faer::mat;
/// // -2 x - 2 x + 4 = 0  =>  x = 1
/// let s = lyap(mat![[-2.0]].as_ref(), mat![[4.0]].as_ref()).unwrap();
/// assert_eq!(s.status, LyapunovStatus::Ok);
/// assert!((s.x[(0, 0)] - 1.0).abs() < 1e-15);
/// ```
///
/// # References
/// [BS72] section 2 (the reduction to quasi-triangular form and block back substitution).
pub fn lyap(a: MatRef<'_, f64>, q: MatRef<'_, f64>) -> Result<LyapunovSolution> {
    solve_symmetric(a, q, false, false, sylvester_quasi, residual)
}

/// Solves `A^T X + X A + Q = 0` (the observability-type form; SciPy's
/// `solve_continuous_lyapunov(A^T, -Q)`).
///
/// Residual `|A^T X + X A + Q|_F / max(1, |Q|_F + |A^T X|_F + |X A|_F)`.
///
/// # Errors
/// As [`lyap`].
///
/// # Examples
/// ```
/// use agon_synth::lyapunov::lyap_t;
/// use faer::mat;
/// // A = [[0, 1], [-1, -1]], Q = I: X = [[1.5, 0.5], [0.5, 1]]
/// let a = mat![[0.0, 1.0], [-1.0, -1.0]];
/// let s = lyap_t(a.as_ref(), faer::Mat::<f64>::identity(2, 2).as_ref()).unwrap();
/// assert!((s.x[(0, 0)] - 1.5).abs() < 1e-14 && (s.x[(0, 1)] - 0.5).abs() < 1e-14);
/// ```
///
/// # References
/// [BS72] section 2.
pub fn lyap_t(a: MatRef<'_, f64>, q: MatRef<'_, f64>) -> Result<LyapunovSolution> {
    solve_symmetric(a, q, true, false, sylvester_quasi, residual)
}

/// `|A X + X A^T + Q|_F / max(1, |Q|_F + |A X|_F + |X A^T|_F)` (or the `A^T`-first form).
fn residual(a: MatRef<'_, f64>, q: MatRef<'_, f64>, x: MatRef<'_, f64>, transposed: bool) -> f64 {
    let (t1, t2) = if transposed {
        (a.transpose() * x, x * a)
    } else {
        (a * x, x * a.transpose())
    };
    let r = &t1 + &t2 + q;
    r.norm_l2() / (q.norm_l2() + t1.norm_l2() + t2.norm_l2()).max(1.0)
}
