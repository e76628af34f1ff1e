//! The infeasible case: the nearest producible wrench, by least squares over the bounds.
//!
//! ```text
//! minimize    |W T - v|^2 + eps (T - T_ref)^T D' (T - T_ref)     (v = w / r, D' = D / max D)
//! subject to  T_min <= T <= T_max
//! ```
//!
//! The nearest wrench `r W T*` is unique (the projection of `w` onto the convex
//! feasible set) but `T*` is not; the tiny `eps = 1e-9` term picks, among the
//! minimizers, the one closest to the allocation objective, and moves the
//! wrench by `O(eps |T|)` only.

use ::clarabel::algebra::CscMatrix;
use ::clarabel::solver::{DefaultSolver, IPSolver, SupportedConeT::NonnegativeConeT};
use nalgebra::DMatrix;

use super::clarabel::{initial_structure_column, internal, settings};
use crate::error::Result;

const EPS: f64 = 1e-9;

pub(crate) struct NearestQp {
    solver: DefaultSolver<f64>,
    nt: usize,
    /// Upper triangle of `P`, column by column (all entries structural).
    p_nz: Vec<f64>,
    c: Vec<f64>,
    d: Vec<f64>,
}

impl std::fmt::Debug for NearestQp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("NearestQp")
            .field("nt", &self.nt)
            .finish_non_exhaustive()
    }
}

impl NearestQp {
    pub(crate) fn new(
        t_min: &[f64],
        t_max: &[f64],
        weights: &[f64],
        t_ref: &[f64],
    ) -> Result<Self> {
        let nt = t_min.len();
        let scale = weights.iter().copied().fold(0.0, f64::max);
        let d: Vec<f64> = weights.iter().map(|x| x / scale).collect();
        let cols: Vec<[f64; 2]> = (0..nt).map(|j| initial_structure_column(j, nt)).collect();
        let mut colptr = vec![0];
        let mut rowval = Vec::new();
        for j in 0..nt {
            rowval.extend(0..=j);
            colptr.push(rowval.len());
        }
        let mut p_nz = vec![0.0; rowval.len()];
        let mut c = vec![0.0; nt];
        fill(&mut p_nz, &mut c, &d, t_ref, |j| cols[j], [0.0, 0.0]);
        let p = CscMatrix::new(nt, nt, colptr, rowval, p_nz.clone());
        let upper: Vec<usize> = (0..nt).filter(|&j| t_max[j].is_finite()).collect();
        let mut colptr = vec![0];
        let mut rowval = Vec::new();
        let mut a_nz = Vec::new();
        for j in 0..nt {
            rowval.push(j);
            a_nz.push(-1.0);
            if let Some(k) = upper.iter().position(|&u| u == j) {
                rowval.push(nt + k);
                a_nz.push(1.0);
            }
            colptr.push(a_nz.len());
        }
        let a = CscMatrix::new(nt + upper.len(), nt, colptr, rowval, a_nz);
        let mut b: Vec<f64> = t_min.iter().map(|t| -t).collect();
        b.extend(upper.iter().map(|&j| t_max[j]));
        let solver = DefaultSolver::new(
            &p,
            &c,
            &a,
            &b,
            &[NonnegativeConeT(nt + upper.len())],
            settings(),
        )
        .map_err(internal)?;
        Ok(Self {
            solver,
            nt,
            p_nz,
            c,
            d,
        })
    }

    /// Solves for `v = w / r`; writes `T*` into `t` and returns the iteration count.
    pub(crate) fn solve(
        &mut self,
        structure: &DMatrix<f64>,
        v: [f64; 2],
        t_ref: &[f64],
        t: &mut Vec<f64>,
    ) -> Result<u32> {
        fill(
            &mut self.p_nz,
            &mut self.c,
            &self.d,
            t_ref,
            |j| [structure[(0, j)], structure[(1, j)]],
            v,
        );
        self.solver.update_P(&self.p_nz).map_err(internal)?;
        self.solver.update_q(&self.c).map_err(internal)?;
        self.solver.solve();
        let sol = &self.solver.solution;
        t.clear();
        t.extend_from_slice(&sol.x);
        Ok(sol.iterations)
    }
}

/// `P = W^T W + eps D'` (upper triangle, column by column), `c = -(W^T v + eps D' T_ref)`.
fn fill(
    p_nz: &mut [f64],
    c: &mut [f64],
    d: &[f64],
    t_ref: &[f64],
    col: impl Fn(usize) -> [f64; 2],
    v: [f64; 2],
) {
    let mut k = 0;
    for j in 0..c.len() {
        let cj = col(j);
        for i in 0..=j {
            let ci = col(i);
            let mut p = ci[0] * cj[0] + ci[1] * cj[1];
            if i == j {
                p += EPS * d[j];
            }
            p_nz[k] = p;
            k += 1;
        }
        c[j] = -(cj[0] * v[0] + cj[1] * v[1]) - EPS * d[j] * t_ref[j];
    }
}
