//! Active-set polishing of an interior-point solution by its KKT conditions.
//!
//! With the active set `A` (motors at a bound) and the free set `F` fixed,
//! the allocation QP is equality constrained and solved exactly:
//!
//! ```text
//! T_F = T_ref,F + D_F^-1 W_F^T lambda,
//! (W_F D_F^-1 W_F^T) lambda = v - W_A T_A - W_F T_ref,F
//! ```
//!
//! The result replaces the iterate only if it is primal feasible and the bound
//! multipliers `g_j = D_j (T_j - T_ref,j) - (W^T lambda)_j` have the right signs
//! (`g_j >= 0` at a lower bound, `<= 0` at an upper one): then it is the KKT
//! point, i.e. the optimum, to rounding.

use nalgebra::DMatrix;

/// Tolerance (relative to `1 + |bound|`) for reading the active set off the iterate.
const IDENTIFY_TOL: f64 = 1e-8;

#[derive(Clone, Copy, PartialEq)]
enum Side {
    Free,
    Lower,
    Upper,
}

fn side(t: f64, lo: f64, hi: f64) -> Side {
    if (t - lo).abs() <= IDENTIFY_TOL * (1.0 + lo.abs()) {
        Side::Lower
    } else if hi.is_finite() && (t - hi).abs() <= IDENTIFY_TOL * (1.0 + hi.abs()) {
        Side::Upper
    } else {
        Side::Free
    }
}

/// Polishes `t` in place; returns whether the polished point was accepted.
pub(crate) fn polish(
    structure: &DMatrix<f64>,
    v: [f64; 2],
    t_min: &[f64],
    t_max: &[f64],
    weights: &[f64],
    t_ref: &[f64],
    t: &mut [f64],
) -> bool {
    let nt = t.len();
    let bound = |j: usize, s: Side| match s {
        Side::Lower => t_min[j],
        Side::Upper => t_max[j],
        Side::Free => f64::NAN,
    };
    let (mut m00, mut m01, mut m11) = (0.0, 0.0, 0.0);
    let mut rhs = v;
    for j in 0..nt {
        let c = [structure[(0, j)], structure[(1, j)]];
        match side(t[j], t_min[j], t_max[j]) {
            Side::Free => {
                let d = weights[j];
                m00 += c[0] * c[0] / d;
                m01 += c[0] * c[1] / d;
                m11 += c[1] * c[1] / d;
                rhs[0] -= c[0] * t_ref[j];
                rhs[1] -= c[1] * t_ref[j];
            }
            s => {
                let b = bound(j, s);
                rhs[0] -= c[0] * b;
                rhs[1] -= c[1] * b;
            }
        }
    }
    let det = m00 * m11 - m01 * m01;
    if det.abs() <= 1e-14 * (m00 * m11).abs().max(f64::MIN_POSITIVE) || !det.is_finite() {
        return false;
    }
    let lambda = [
        (m11 * rhs[0] - m01 * rhs[1]) / det,
        (m00 * rhs[1] - m01 * rhs[0]) / det,
    ];
    let scale = t.iter().fold(1.0_f64, |a, x| a.max(x.abs()));
    let dmax = weights.iter().copied().fold(0.0, f64::max);
    // First pass: check, without touching t.
    for j in 0..nt {
        let c = [structure[(0, j)], structure[(1, j)]];
        let wl = c[0] * lambda[0] + c[1] * lambda[1];
        match side(t[j], t_min[j], t_max[j]) {
            Side::Free => {
                let tj = t_ref[j] + wl / weights[j];
                let tol = 1e-12 * (1.0 + tj.abs());
                if tj < t_min[j] - tol || tj > t_max[j] + tol {
                    return false;
                }
            }
            s => {
                let g = weights[j] * (bound(j, s) - t_ref[j]) - wl;
                let tol = 1e-9 * dmax * scale;
                if (s == Side::Lower && g < -tol) || (s == Side::Upper && g > tol) {
                    return false;
                }
            }
        }
    }
    for j in 0..nt {
        let c = [structure[(0, j)], structure[(1, j)]];
        t[j] = match side(t[j], t_min[j], t_max[j]) {
            Side::Free => {
                let tj = t_ref[j] + (c[0] * lambda[0] + c[1] * lambda[1]) / weights[j];
                tj.clamp(t_min[j], t_max[j])
            }
            s => bound(j, s),
        };
    }
    true
}
