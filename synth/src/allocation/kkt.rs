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
//! started from Clarabel's equality multipliers lands exactly on the optimum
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

/// Halvings of the Newton step before the polish gives up.
const MAX_HALVINGS: usize = 50;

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

    /// `r(lambda)`, `M_F` as `[m00, m01, m11]` and `g(lambda)`.
    fn dual(&self, lam: [f64; 2], dmax: f64) -> ([f64; 2], [f64; 3], f64) {
        let mut r = self.v;
        let mut m = [0.0; 3];
        let mut cost = 0.0;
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
            cost += 0.5 * dj * (t - self.t_ref[j]) * (t - self.t_ref[j]);
        }
        // g = cost - lambda^T (W T - v) = cost + lambda^T r.
        (r, m, cost + lam[0] * r[0] + lam[1] * r[1])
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
    let (mut r, mut m, mut g) = qp.dual(lam, dmax);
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
        let slope = r[0] * d[0] + r[1] * d[1];
        let mut alpha = 1.0;
        let mut accepted = false;
        for _ in 0..MAX_HALVINGS {
            let cand = [lam[0] + alpha * d[0], lam[1] + alpha * d[1]];
            let (r2, m2, g2) = qp.dual(cand, dmax);
            // Accept a step that lowers the residual or raises the concave dual enough.
            if r2[0].hypot(r2[1]) < rn || g2 >= g + 1e-4 * alpha * slope {
                (lam, r, m, g) = (cand, r2, m2, g2);
                accepted = true;
                break;
            }
            alpha *= 0.5;
        }
        if !accepted {
            break;
        }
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
