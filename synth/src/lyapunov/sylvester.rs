//! The Sylvester equation by Bartels-Stewart.

use faer::MatRef;

use super::quasi::sylvester_quasi;
use super::{min_gap, LyapunovSolution, LyapunovStatus};
use crate::error::Result;
use crate::linalg::checks::{check_shape, check_square};
use crate::linalg::schur::real_schur;

/// Solves `A X + X B = C` for `X` (`A` is `n x n`, `B` is `m x m`, `C` is `n x m`;
/// SciPy's `solve_sylvester(A, B, C)` convention).
///
/// The solution is unique iff `A` and `-B` have no common eigenvalue. The residual is
/// `|A X + X B - C|_F / max(1, |C|_F + |A X|_F + |X B|_F)`.
///
/// # Errors
/// [`SynthError::NotSquare`](crate::SynthError::NotSquare) for `A` or `B`,
/// [`SynthError::DimensionMismatch`](crate::SynthError::DimensionMismatch) for `C`,
/// [`SynthError::NonFinite`](crate::SynthError::NonFinite) for NaN or infinite entries.
///
/// # Examples
/// ```
/// use agon_synth::lyapunov::{sylvester, LyapunovStatus};
/// use faer::mat;
/// // 2 x + 3 x = 10  =>  x = 2
/// let s = sylvester(mat![[2.0]].as_ref(), mat![[3.0]].as_ref(), mat![[10.0]].as_ref()).unwrap();
/// assert_eq!(s.status, LyapunovStatus::Ok);
/// assert!((s.x[(0, 0)] - 2.0).abs() < 1e-15);
/// ```
///
/// # References
/// [BS72] (Algorithm 432), section 2.
pub fn sylvester(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
) -> Result<LyapunovSolution> {
    let n = check_square("A", a)?;
    let m = check_square("B", b)?;
    check_shape("C", c, n, m)?;
    let (Some(sa), Some(sb)) = (real_schur(a), real_schur(b)) else {
        return Ok(LyapunovSolution::failed(
            n,
            m,
            LyapunovStatus::NoConvergence,
        ));
    };
    let mut y = sa.z.transpose() * c * &sb.z;
    if sylvester_quasi(sa.t.as_ref(), sb.t.as_ref(), y.as_mut()) {
        let gap = min_gap(&sa.eig, &sb.eig, false);
        return Ok(LyapunovSolution::failed(
            n,
            m,
            LyapunovStatus::Singular { min_gap: gap },
        ));
    }
    let x = &sa.z * y * sb.z.transpose();
    let ax = a * &x;
    let xb = &x * b;
    let r = &ax + &xb - c;
    let residual = r.norm_l2() / (c.norm_l2() + ax.norm_l2() + xb.norm_l2()).max(1.0);
    Ok(LyapunovSolution {
        x,
        residual,
        status: LyapunovStatus::Ok,
    })
}
