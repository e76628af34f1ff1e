//! The discrete-time Lyapunov (Stein) equation by Bartels-Stewart.

use faer::MatRef;

use super::bartels_stewart::solve_symmetric;
use super::quasi::stein_quasi;
use super::LyapunovSolution;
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
    solve_symmetric(a, q, false, true, stein_quasi, residual)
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
    solve_symmetric(a, q, true, true, stein_quasi, residual)
}

/// `|A X A^T - X + Q|_F / max(1, |Q|_F + |X|_F + |A X A^T|_F)` (or the `A^T`-first form).
fn residual(a: MatRef<'_, f64>, q: MatRef<'_, f64>, x: MatRef<'_, f64>, transposed: bool) -> f64 {
    let axa = if transposed {
        a.transpose() * x * a
    } else {
        a * x * a.transpose()
    };
    let r = &axa - x + q;
    r.norm_l2() / (q.norm_l2() + x.norm_l2() + axa.norm_l2()).max(1.0)
}
