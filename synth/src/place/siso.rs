//! Single-input pole placement through the controller-Hessenberg form: an orthogonal
//! similarity `Q^T A Q = H` (upper Hessenberg) with `Q^T b = beta e_1`, then
//! Ackermann's formula in those coordinates, where the controllability matrix is
//! upper triangular and `e_n^T ctrb^{-1} = e_n^T / (beta prod h_{i+1,i})`:
//!
//! `k^T = e_n^T prod_i (H - p_i I) / (beta prod_i h_{i+1,i})`, `K = k^T Q^T`.
//!
//! The polynomial is applied as a product of factors (complex pairs as real quadratics)
//! and the divisions are interleaved with them, so neither `ctrb(A, b)` nor the
//! coefficients of `p(s)` are ever formed.

use faer::{Mat, MatRef};

use super::Pole;
use crate::linalg::kernels::fro;
use crate::structure::default_rank_tol;

/// Householder reflector `I - tau v v^T` mapping `x` to `beta e_1`.
fn householder(x: &[f64]) -> (Vec<f64>, f64) {
    let alpha = x.iter().map(|v| v * v).sum::<f64>().sqrt();
    if alpha == 0.0 {
        return (x.to_vec(), 0.0);
    }
    let beta = if x[0] >= 0.0 { -alpha } else { alpha };
    let mut v = x.to_vec();
    v[0] -= beta;
    let vv: f64 = v.iter().map(|t| t * t).sum();
    if vv == 0.0 {
        return (v, 0.0);
    }
    (v, 2.0 / vv)
}

/// `(H, Q, beta)` with `Q^T A Q = H` upper Hessenberg and `Q^T b = beta e_1`.
pub(crate) fn controller_hessenberg(a: MatRef<'_, f64>, b: &[f64]) -> (Mat<f64>, Mat<f64>, f64) {
    let n = a.nrows();
    let mut h = a.to_owned();
    let mut bb = b.to_vec();
    let mut q = Mat::<f64>::identity(n, n);
    for k in 0..n {
        let x: Vec<f64> = if k == 0 {
            bb.clone()
        } else {
            (k..n).map(|i| h[(i, k - 1)]).collect()
        };
        if x.len() < 2 {
            continue;
        }
        let (v, tau) = householder(&x);
        if tau == 0.0 {
            continue;
        }
        // Left: rows k.. of H and of b.
        for j in 0..n {
            let s: f64 = v.iter().enumerate().map(|(l, vl)| vl * h[(k + l, j)]).sum();
            for (l, vl) in v.iter().enumerate() {
                h[(k + l, j)] -= tau * s * vl;
            }
        }
        let s: f64 = v.iter().enumerate().map(|(l, vl)| vl * bb[k + l]).sum();
        for (l, vl) in v.iter().enumerate() {
            bb[k + l] -= tau * s * vl;
        }
        // Right: columns k.. of H and of Q.
        for m in [&mut h, &mut q] {
            for i in 0..n {
                let s: f64 = v.iter().enumerate().map(|(l, vl)| m[(i, k + l)] * vl).sum();
                for (l, vl) in v.iter().enumerate() {
                    m[(i, k + l)] -= tau * s * vl;
                }
            }
        }
    }
    let beta = bb.first().copied().unwrap_or(0.0);
    (h, q, beta)
}

/// The gain row `k` (length `n`) with `eig(A - b k) = poles`, or `None` when a
/// subdiagonal of the controller-Hessenberg form vanishes (`(A, b)` uncontrollable).
pub(crate) fn hessenberg_place(a: MatRef<'_, f64>, b: &[f64], poles: &[Pole]) -> Option<Vec<f64>> {
    let n = a.nrows();
    let (h, q, beta) = controller_hessenberg(a, b);
    let norm_b = b.iter().map(|v| v * v).sum::<f64>().sqrt();
    let tol = default_rank_tol(n) * fro(a).max(norm_b);
    let mut divisors = Vec::with_capacity(n);
    for i in (1..n).rev() {
        divisors.push(h[(i, i - 1)]);
    }
    divisors.push(beta);
    if divisors.iter().any(|d| d.abs() <= tol) {
        return None;
    }
    let row_times_h = |w: &[f64]| -> Vec<f64> {
        (0..n)
            .map(|j| (0..n).map(|i| w[i] * h[(i, j)]).sum())
            .collect()
    };
    let mut w = vec![0.0; n];
    w[n - 1] = 1.0;
    let mut idx = 0;
    for p in poles {
        match *p {
            Pole::Real(s) => {
                let w1 = row_times_h(&w);
                let d = divisors[idx];
                w = w1
                    .iter()
                    .zip(&w)
                    .map(|(x1, x0)| (x1 - s * x0) / d)
                    .collect();
                idx += 1;
            }
            Pole::Pair(s, om) => {
                let w1 = row_times_h(&w);
                let w2 = row_times_h(&w1);
                let d = divisors[idx] * divisors[idx + 1];
                let c = s * s + om * om;
                w = (0..n)
                    .map(|j| (w2[j] - 2.0 * s * w1[j] + c * w[j]) / d)
                    .collect();
                idx += 2;
            }
        }
    }
    Some(
        (0..n)
            .map(|j| (0..n).map(|l| w[l] * q[(j, l)]).sum())
            .collect(),
    )
}
