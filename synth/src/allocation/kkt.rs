//! Polishing an interior-point solution to the exact optimum, and the KKT
//! certificate that says it is one.
//!
//! The allocation QP (weights normalized, `d_j = D_j / max D`)
//!
//! ```text
//! minimize  1/2 sum_j d_j (T_j - T_ref,j)^2   s.t.  W T = v,  T_min <= T <= T_max
//! ```
//!
//! is separable with box constraints, so its Lagrange dual in the two
//! multipliers `lambda` of `W T = v` is explicit [NW06 (16.62)-(16.64), §16.7]:
//!
//! ```text
//! T_j(lambda) = clamp(T_ref,j + (W^T lambda)_j / d_j, T_min,j, T_max,j),
//! g(lambda)   = sum_j d_j/2 (T_j(lambda) - T_ref,j)^2 - lambda^T (W T(lambda) - v),
//! grad g      = v - W T(lambda)  =: r(lambda),
//! ```
//!
//! `g` is concave and piecewise quadratic; on the piece where the set `F` of
//! unclamped motors is fixed its Hessian is `-M_F`, `M_F = sum_{j in F} c_j c_j^T / d_j`
//! (`c_j` the columns of `W`). The semismooth Newton iteration [QS93 (2.3)]
//!
//! ```text
//! lambda+ = lambda + alpha M_F^-1 r(lambda)
//! ```
//!
//! (`M_F + delta I` when `M_F` is singular), with `alpha = 1` when the step
//! lands on a stationary point of `g` along it and otherwise the exact line
//! search `alpha = argmax g(lambda + alpha d)`, found where the nonincreasing,
//! piecewise-linear `r(lambda + alpha d)^T d` crosses zero. Started from
//! Clarabel's equality multipliers it lands exactly on the optimum
//! once `lambda` is in a piece whose closure holds the optimal multipliers
//! (the piece's linear model of `r` is then exact there). Any `lambda` with
//! `r(lambda) = 0` gives the optimum `T(lambda)`: the clamped motors' bound
//! multipliers `mu_j = d_j (T_j - T_ref,j) - (W^T lambda)_j` have the right sign
//! by construction of the clamp.
//!
//! The certificate is the natural residual of the KKT system [FP03 (1.5.3)],
//! zero exactly at a KKT point:
//!
//! ```text
//! rho(T, lambda) = max( |W T - v|,  max_j |T_j - clamp(T_j - mu_j, T_min,j, T_max,j)|,
//!                       max_j dist(T_j, [T_min,j, T_max,j]) )      (N m)
//! ```
//!
//! It covers primal feasibility (equality and bounds), bound activity
//! (complementarity) and the multipliers' signs at once. A polished point is
//! accepted only if `rho <= KKT_TOL * s` with `s` the problem's torque scale.
//!
//! # References
//! [NW06] J. Nocedal, S. J. Wright, *Numerical Optimization*, 2nd ed., Springer
//! 2006, §16.7 (dual of a convex QP) and eq. (16.62)-(16.64).
//! [QS93] L. Qi, J. Sun, "A nonsmooth version of Newton's method", Math.
//! Programming 58 (1993) 353-367, eq. (2.3).
//! [FP03] F. Facchinei, J.-S. Pang, *Finite-Dimensional Variational
//! Inequalities and Complementarity Problems*, Springer 2003, eq. (1.5.3).

use nalgebra::DMatrix;

/// Relative tolerance on the KKT residual `rho` for a polished point to count
/// as the optimum (relative to the largest torque, bound, reference or `|v|`).
pub(crate) const KKT_TOL: f64 = 1e-12;

/// Newton iterations before the polish gives up.
const MAX_NEWTON: usize = 60;

/// Doublings of the Newton step while the dual still rises along it.
const MAX_DOUBLINGS: usize = 60;

/// Bisections of the line search's bracket (to the last linear piece).
const BISECTIONS: usize = 60;

/// The allocation QP's data, as [`super::Allocator`] holds them (`weights` not normalized).
pub(crate) struct Qp<'a> {
    pub structure: &'a DMatrix<f64>,
    /// `w / r`.
    pub v: [f64; 2],
    pub t_min: &'a [f64],
    pub t_max: &'a [f64],
    pub weights: &'a [f64],
    pub t_ref: &'a [f64],
}

/// What the polish achieved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Polished {
    /// `t` holds the optimum: the KKT residual is within [`KKT_TOL`].
    Optimal,
    /// Newton did not reach a certified KKT point; `t` holds the solver's
    /// iterate, clamped into the bounds, with this KKT residual (N m).
    Unpolished { kkt_residual: f64 },
}

impl Qp<'_> {
    fn col(&self, j: usize) -> [f64; 2] {
        [self.structure[(0, j)], self.structure[(1, j)]]
    }

    fn dmax(&self) -> f64 {
        self.weights.iter().copied().fold(0.0, f64::max)
    }

    /// `T_j(lambda)` and whether motor `j` is unclamped (in `F`).
    fn primal(&self, j: usize, lam: [f64; 2], dj: f64) -> (f64, bool) {
        let c = self.col(j);
        let u = self.t_ref[j] + (c[0] * lam[0] + c[1] * lam[1]) / dj;
        if u < self.t_min[j] {
            (self.t_min[j], false)
        } else if u > self.t_max[j] {
            (self.t_max[j], false)
        } else {
            (u, true)
        }
    }

    /// `r(lambda) = grad g(lambda)` and `M_F` as `[m00, m01, m11]`.
    fn dual(&self, lam: [f64; 2], dmax: f64) -> ([f64; 2], [f64; 3]) {
        let mut r = self.v;
        let mut m = [0.0; 3];
        for j in 0..self.t_min.len() {
            let dj = self.weights[j] / dmax;
            let c = self.col(j);
            let (t, free) = self.primal(j, lam, dj);
            r[0] -= c[0] * t;
            r[1] -= c[1] * t;
            if free {
                m[0] += c[0] * c[0] / dj;
                m[1] += c[0] * c[1] / dj;
                m[2] += c[1] * c[1] / dj;
            }
        }
        (r, m)
    }

    /// The torque scale `s` of the tolerance: largest `|v|`, `|T_min|`, finite
    /// `|T_max|`, `|T_ref|`, `|T|`.
    fn scale(&self, t: &[f64]) -> f64 {
        let mut s = self.v[0].hypot(self.v[1]);
        for (j, tj) in t.iter().enumerate() {
            s = s.max(self.t_min[j].abs()).max(self.t_ref[j].abs());
            s = s.max(tj.abs());
            if self.t_max[j].is_finite() {
                s = s.max(self.t_max[j].abs());
            }
        }
        s.max(f64::MIN_POSITIVE)
    }

    /// The natural KKT residual `rho(T, lambda)` (module docs), in N m, of the
    /// torques `t(j)`.
    pub(crate) fn kkt_residual(&self, t: impl Fn(usize) -> f64, lam: [f64; 2]) -> f64 {
        let dmax = self.dmax();
        let mut eq = self.v;
        let mut rho: f64 = 0.0;
        for j in 0..self.t_min.len() {
            let tj = t(j);
            let c = self.col(j);
            eq[0] -= c[0] * tj;
            eq[1] -= c[1] * tj;
            let (lo, hi) = (self.t_min[j], self.t_max[j]);
            let mu =
                self.weights[j] / dmax * (tj - self.t_ref[j]) - (c[0] * lam[0] + c[1] * lam[1]);
            let proj = (tj - mu).clamp(lo, hi);
            rho = rho.max((tj - proj).abs()).max(lo - tj).max(tj - hi);
        }
        let rho = rho.max(eq[0].hypot(eq[1]));
        if rho.is_nan() {
            f64::INFINITY
        } else {
            rho
        }
    }
}

/// Polishes the interior-point iterate `t` (with equality multipliers
/// `lambda0`) by the dual semismooth Newton iteration (module docs) and
/// certifies the result by its KKT residual. Allocates nothing.
pub(crate) fn polish(qp: &Qp, lambda0: [f64; 2], t: &mut [f64]) -> Polished {
    let dmax = qp.dmax();
    let mut lam = if lambda0[0].is_finite() && lambda0[1].is_finite() {
        lambda0
    } else {
        [0.0, 0.0]
    };
    // Regularization for a singular M_F, relative to the full M's trace.
    let trace: f64 = (0..t.len())
        .map(|j| {
            let c = qp.col(j);
            (c[0] * c[0] + c[1] * c[1]) * dmax / qp.weights[j]
        })
        .sum();
    let tol = KKT_TOL * qp.scale(t);
    let (mut r, mut m) = qp.dual(lam, dmax);
    for _ in 0..MAX_NEWTON {
        let rn = r[0].hypot(r[1]);
        if rn <= tol {
            break;
        }
        let (m00, m01, m11) = (m[0], m[1], m[2]);
        let det = m00 * m11 - m01 * m01;
        let delta = if det > 1e-12 * (m00 + m11) * (m00 + m11) {
            0.0
        } else {
            1e-10 * trace
        };
        let (a, b, c) = (m00 + delta, m01, m11 + delta);
        let det = a * c - b * b;
        if !(det.is_finite() && det > 0.0) {
            break;
        }
        let d = [(c * r[0] - b * r[1]) / det, (a * r[1] - b * r[0]) / det];
        // Exact line search on the concave dual: phi(alpha) = g(lambda + alpha d) has the
        // nonincreasing, piecewise-linear derivative phi'(alpha) = r(lambda + alpha d)^T d,
        // and its maximizer is where phi' crosses zero.
        let slope = |alpha: f64| {
            let cand = [lam[0] + alpha * d[0], lam[1] + alpha * d[1]];
            let (r2, m2) = qp.dual(cand, dmax);
            (r2[0] * d[0] + r2[1] * d[1], cand, r2, m2)
        };
        let flat = tol * d[0].hypot(d[1]);
        let unit = slope(1.0);
        let step = if unit.0.abs() <= flat {
            unit
        } else {
            // Bracket the zero of phi' ([lo, hi] with phi'(lo) > 0 >= phi'(hi)), bisect,
            // then interpolate on the last (linear) piece.
            let (mut lo, mut hi) = (0.0, 1.0);
            let (mut s_lo, mut s_hi) = (r[0] * d[0] + r[1] * d[1], unit.0);
            let mut doublings = 0;
            while s_hi > flat && doublings < MAX_DOUBLINGS {
                (lo, s_lo) = (hi, s_hi);
                hi *= 2.0;
                s_hi = slope(hi).0;
                doublings += 1;
            }
            if s_hi > flat {
                slope(hi)
            } else {
                for _ in 0..BISECTIONS {
                    let mid = 0.5 * (lo + hi);
                    let s_mid = slope(mid).0;
                    if s_mid > 0.0 {
                        (lo, s_lo) = (mid, s_mid);
                    } else {
                        (hi, s_hi) = (mid, s_mid);
                    }
                }
                let alpha = if s_lo - s_hi > 0.0 {
                    lo + (hi - lo) * s_lo / (s_lo - s_hi)
                } else {
                    hi
                };
                slope(alpha)
            }
        };
        let (_, cand, r2, m2) = step;
        if !(cand[0].is_finite() && cand[1].is_finite()) || cand == lam {
            break;
        }
        (lam, r, m) = (cand, r2, m2);
    }
    let t_of = |j: usize| qp.primal(j, lam, qp.weights[j] / dmax).0;
    // T(lambda) replaces the iterate only once its KKT residual is checked.
    if qp.kkt_residual(t_of, lam) <= tol {
        for (j, tj) in t.iter_mut().enumerate() {
            *tj = t_of(j);
        }
        return Polished::Optimal;
    }
    for (j, tj) in t.iter_mut().enumerate() {
        *tj = tj.clamp(qp.t_min[j], qp.t_max[j]);
    }
    let iterate = |j: usize| t[j];
    Polished::Unpolished {
        kkt_residual: qp
            .kkt_residual(iterate, lambda0)
            .min(qp.kkt_residual(iterate, lam)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The thesis rig at q = 0 [Y97 (2.2)-(2.5)]: `W = [[-1, 0, 1, 0], [0, -1, 0, 1]]`.
    fn w0() -> DMatrix<f64> {
        DMatrix::from_row_slice(2, 4, &[-1.0, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 1.0])
    }

    #[test]
    fn newton_reaches_the_closed_form_optimum_from_a_poor_start() {
        // min |T|^2 s.t. T3 - T1 = 0.1, T4 - T2 = 0, T in [0.01, 1]: by hand,
        // T1 = T2 = T4 = 0.01 (at the bound), T3 = 0.11.
        let w = w0();
        let (lo, hi, d, tr) = ([0.01; 4], [1.0; 4], [1.0; 4], [0.0; 4]);
        let qp = Qp {
            structure: &w,
            v: [0.1, 0.0],
            t_min: &lo,
            t_max: &hi,
            weights: &d,
            t_ref: &tr,
        };
        let mut t = [0.5, 0.4, 0.3, 0.2];
        assert_eq!(polish(&qp, [7.0, -3.0], &mut t), Polished::Optimal);
        for (tj, e) in t.iter().zip([0.01, 0.01, 0.11, 0.01]) {
            assert!((tj - e).abs() <= 1e-15, "{t:?}");
        }
        assert!(qp.kkt_residual(|j| t[j], [0.11, 0.01]) <= 1e-15);
    }

    #[test]
    fn an_uncertifiable_point_is_unpolished_with_its_residual() {
        // T3 - T1 <= 1 - 0.01 < 2: no T produces v = (2, 0), so no KKT point exists;
        // the best equality residual is 2 - 0.99 = 1.01 (N m).
        let w = w0();
        let (lo, hi, d, tr) = ([0.01; 4], [1.0; 4], [1.0; 4], [0.0; 4]);
        let qp = Qp {
            structure: &w,
            v: [2.0, 0.0],
            t_min: &lo,
            t_max: &hi,
            weights: &d,
            t_ref: &tr,
        };
        let mut t = [-0.5, 0.5, 1.5, 0.5];
        let Polished::Unpolished { kkt_residual } = polish(&qp, [0.0, 0.0], &mut t) else {
            panic!("certified an infeasible problem: {t:?}");
        };
        assert!(kkt_residual >= 1.01 - 1e-12, "{kkt_residual}");
        // The iterate is kept, clamped into its bounds.
        assert_eq!(t, [0.01, 0.5, 1.0, 0.5]);
    }
}
