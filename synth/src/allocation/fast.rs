//! The exact allocation for four tendons by active-set enumeration.
//!
//! With `v = w / r`, the weighted minimizer without bounds is
//! `T* = T_ref + D^-1 W^T lambda`, `(W D^-1 W^T) lambda = v - W T_ref`, and every
//! solution of `W T = v` is `T = T* + N z` with `N` (4 x 2) an orthonormal
//! null-space basis. Because `W N = 0` the cross term vanishes and the
//! objective is `const + z^T H z`, `H = N^T D N`, over the polygon
//! `T_min - T* <= N z <= T_max - T*`. The optimum is `z = 0` if feasible, else
//! the minimizer on one edge line `n_k^T z = beta_k`
//! (`z = beta_k H^-1 n_k / (n_k^T H^-1 n_k)`) or a vertex; all 1 + 8 + 24
//! candidates are enumerated and the best feasible one wins. No candidate
//! feasible means an empty polygon: the wrench is infeasible.

// Fixed-size 2- and 4-vector algebra reads best with explicit indices.
#![allow(clippy::needless_range_loop)]

/// The data of one fast solve (all fixed-size, no allocation).
pub(crate) struct FastProblem {
    /// Columns of `W` (unit tendon directions).
    pub cols: [[f64; 2]; 4],
    /// `w / r`.
    pub v: [f64; 2],
    pub t_min: [f64; 4],
    pub t_max: [f64; 4],
    pub weights: [f64; 4],
    pub t_ref: [f64; 4],
}

pub(crate) enum FastOutcome {
    Solved([f64; 4]),
    Infeasible,
    /// `W` is (nearly) rank-deficient; use the general path.
    Degenerate,
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// Orthonormal basis of the null space of the 2 x 4 matrix with columns `c`,
/// from the Cramer vectors of the four column triples.
fn null_basis(c: &[[f64; 2]; 4]) -> Option<[[f64; 4]; 2]> {
    const TRIPLES: [[usize; 3]; 4] = [[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]];
    let mut cand = [[0.0; 4]; 4];
    for (v, &[i, j, k]) in cand.iter_mut().zip(&TRIPLES) {
        v[i] = cross(c[j], c[k]);
        v[j] = cross(c[k], c[i]);
        v[k] = cross(c[i], c[j]);
    }
    let norm = |v: &[f64; 4]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let (mut best, mut bn) = (0, 0.0);
    for (k, v) in cand.iter().enumerate() {
        let n = norm(v);
        if n > bn {
            (best, bn) = (k, n);
        }
    }
    if bn <= 1e-10 {
        return None;
    }
    let n1 = cand[best].map(|x| x / bn);
    let (mut n2, mut bn2) = ([0.0; 4], 0.0);
    for (k, v) in cand.iter().enumerate() {
        if k == best {
            continue;
        }
        let p: f64 = v.iter().zip(&n1).map(|(a, b)| a * b).sum();
        let r = [
            v[0] - p * n1[0],
            v[1] - p * n1[1],
            v[2] - p * n1[2],
            v[3] - p * n1[3],
        ];
        let rn = norm(&r);
        if rn > bn2 {
            (n2, bn2) = (r, rn);
        }
    }
    if bn2 <= 1e-10 * bn {
        return None;
    }
    Some([n1, n2.map(|x| x / bn2)])
}

/// Solves the allocation QP for four tendons exactly.
pub(crate) fn solve(p: &FastProblem) -> FastOutcome {
    let c = &p.cols;
    // T* = T_ref + D^-1 W^T lambda.
    let (mut m00, mut m01, mut m11) = (0.0, 0.0, 0.0);
    let mut rhs = p.v;
    for j in 0..4 {
        let d = p.weights[j];
        m00 += c[j][0] * c[j][0] / d;
        m01 += c[j][0] * c[j][1] / d;
        m11 += c[j][1] * c[j][1] / d;
        rhs[0] -= c[j][0] * p.t_ref[j];
        rhs[1] -= c[j][1] * p.t_ref[j];
    }
    let det = m00 * m11 - m01 * m01;
    if det.is_nan() || det <= 1e-12 * m00 * m11 {
        return FastOutcome::Degenerate;
    }
    let lam = [
        (m11 * rhs[0] - m01 * rhs[1]) / det,
        (m00 * rhs[1] - m01 * rhs[0]) / det,
    ];
    let mut t_star = [0.0; 4];
    for j in 0..4 {
        t_star[j] = p.t_ref[j] + (c[j][0] * lam[0] + c[j][1] * lam[1]) / p.weights[j];
    }
    let Some([n1, n2]) = null_basis(c) else {
        return FastOutcome::Degenerate;
    };
    // Rows of N, and the bounds on N z.
    let rows: [[f64; 2]; 4] = [
        [n1[0], n2[0]],
        [n1[1], n2[1]],
        [n1[2], n2[2]],
        [n1[3], n2[3]],
    ];
    let mut lo = [0.0; 4];
    let mut hi = [0.0; 4];
    let mut tol = [0.0; 4];
    for j in 0..4 {
        lo[j] = p.t_min[j] - t_star[j];
        hi[j] = p.t_max[j] - t_star[j];
        tol[j] = 1e-12 * (1.0 + p.t_min[j].abs().max(t_star[j].abs()));
    }
    let feasible = |z: [f64; 2]| {
        (0..4).all(|j| {
            let s = rows[j][0] * z[0] + rows[j][1] * z[1];
            s >= lo[j] - tol[j] && s <= hi[j] + tol[j]
        })
    };
    // H = N^T D N.
    let (mut h00, mut h01, mut h11) = (0.0, 0.0, 0.0);
    for j in 0..4 {
        let d = p.weights[j];
        h00 += d * rows[j][0] * rows[j][0];
        h01 += d * rows[j][0] * rows[j][1];
        h11 += d * rows[j][1] * rows[j][1];
    }
    let hdet = h00 * h11 - h01 * h01;
    let cost = |z: [f64; 2]| h00 * z[0] * z[0] + 2.0 * h01 * z[0] * z[1] + h11 * z[1] * z[1];

    let mut best: Option<([f64; 2], f64)> = None;
    let mut consider = |z: [f64; 2]| {
        if z[0].is_finite() && z[1].is_finite() && feasible(z) {
            let f = cost(z);
            if !matches!(best, Some((_, bf)) if bf <= f) {
                best = Some((z, f));
            }
        }
    };
    let origin_ok = (0..4).all(|j| lo[j] <= tol[j] && hi[j] >= -tol[j]);
    if origin_ok {
        consider([0.0, 0.0]);
    } else {
        // Constraint lines n_k^T z = beta_k: k = 2 j (lower), 2 j + 1 (upper).
        let mut lines: [Option<([f64; 2], f64)>; 8] = [None; 8];
        for j in 0..4 {
            let nj = rows[j];
            if nj[0].hypot(nj[1]) <= 1e-12 {
                continue; // T_j is fixed by w; the feasibility test covers it.
            }
            lines[2 * j] = Some((nj, lo[j]));
            if hi[j].is_finite() {
                lines[2 * j + 1] = Some((nj, hi[j]));
            }
        }
        for (n, beta) in lines.iter().flatten() {
            // H^-1 n
            let hn = [
                (h11 * n[0] - h01 * n[1]) / hdet,
                (h00 * n[1] - h01 * n[0]) / hdet,
            ];
            let q = n[0] * hn[0] + n[1] * hn[1];
            consider([beta * hn[0] / q, beta * hn[1] / q]);
        }
        for a in 0..8 {
            let Some((na, ba)) = lines[a] else { continue };
            for lb in lines.iter().skip(a + 1) {
                let Some((nb, bb)) = *lb else { continue };
                let d = cross(na, nb);
                if d.abs() <= 1e-12 {
                    continue;
                }
                consider([(ba * nb[1] - bb * na[1]) / d, (na[0] * bb - nb[0] * ba) / d]);
            }
        }
    }
    let Some((z, _)) = best else {
        return FastOutcome::Infeasible;
    };
    let mut t = [0.0; 4];
    for j in 0..4 {
        let tj = t_star[j] + rows[j][0] * z[0] + rows[j][1] * z[1];
        t[j] = tj.clamp(p.t_min[j], p.t_max[j]);
    }
    FastOutcome::Solved(t)
}
