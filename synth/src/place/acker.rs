//! Ackermann's formula, the textbook single-input pole placement:
//! `K = e_n^T ctrb(A, b)^{-1} p(A)` with `p(s) = prod_i (s - p_i)`.
//!
//! Numerically poor for `n` beyond a handful (it forms `ctrb` and the coefficients
//! of `p`); kept as the reference python-control calls `acker`. [`super::place`] uses
//! the same formula in controller-Hessenberg coordinates instead.

use faer::{Mat, MatRef};

use super::{check_inputs, finish, uncontrollable_outcome, PlaceSolution, PlaceStatus, Pole};
use crate::error::{Result, SynthError};
use crate::linalg::kernels::svd_full;
use crate::structure::ctrb;

/// Ackermann's formula `K = [0 ... 0 1] ctrb(A, b)^{-1} p(A)` for a single input.
///
/// # Errors
/// As [`super::place`], and [`SynthError::DimensionMismatch`] if `B` has more than one
/// column.
///
/// # Examples
/// ```
/// use agon_synth::place::acker;
/// // Ogata, Modern Control Engineering, Example 10-1: K = [199, 55, 8]
/// let a = faer::mat![[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, -5.0, -6.0]];
/// let b = faer::mat![[0.0], [0.0], [1.0]];
/// let s = acker(a.as_ref(), b.as_ref(), &[(-2.0, 4.0), (-2.0, -4.0), (-10.0, 0.0)]).unwrap();
/// assert!((s.k[(0, 1)] - 55.0).abs() < 1e-9);
/// ```
///
/// # References
/// J. Ackermann, "Der Entwurf linearer Regelungssysteme im Zustandsraum",
/// Regelungstechnik 20 (1972); [O10] eq. (10-18); python-control `acker`.
pub fn acker(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    poles: &[(f64, f64)],
) -> Result<PlaceSolution> {
    let (n, m, p) = check_inputs(a, b, poles)?;
    if m != 1 {
        return Err(SynthError::DimensionMismatch {
            what: "B".into(),
            expected: "one column (acker is single-input)".into(),
            got: format!("{}x{}", b.nrows(), m),
        });
    }
    if let Some(status) = uncontrollable_outcome(a, b)? {
        return finish(a, b, Mat::zeros(1, n), &p, "none", status, 0, None);
    }
    // p(A) as a product of real factors.
    let mut pa = Mat::<f64>::identity(n, n);
    for pole in &p {
        pa = match *pole {
            Pole::Real(s) => {
                let f = Mat::from_fn(n, n, |i, j| a[(i, j)] - if i == j { s } else { 0.0 });
                &pa * &f
            }
            Pole::Pair(s, w) => {
                let a2 = a * a;
                let c = s * s + w * w;
                let f = Mat::from_fn(n, n, |i, j| {
                    a2[(i, j)] - 2.0 * s * a[(i, j)] + if i == j { c } else { 0.0 }
                });
                &pa * &f
            }
        };
    }
    // e_n^T ctrb^{-1} via the SVD of ctrb: row n-1 of V S^-1 U^T.
    let w = ctrb(a, b)?;
    let sv = svd_full("ctrb(A, b)", w.as_ref())?;
    let row: Vec<f64> = (0..n)
        .map(|j| {
            (0..n)
                .map(|l| sv.v[(n - 1, l)] * sv.u[(j, l)] / sv.s[l])
                .sum()
        })
        .collect();
    let k = Mat::from_fn(1, n, |_, j| (0..n).map(|l| row[l] * pa[(l, j)]).sum());
    finish(a, b, k, &p, "Ackermann", PlaceStatus::Placed, 0, None)
}
