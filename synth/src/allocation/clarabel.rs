//! The allocation QP in Clarabel's standard form, built once and updated in place.
//!
//! ```text
//! minimize    1/2 T^T P T + c^T T,   P = D / max D,   c = -P T_ref
//! subject to  W T + s = v,  s in {0}^2          (v = w / r)
//!             -T + s = -T_min,  s >= 0
//!              T + s =  T_max,  s >= 0          (finite bounds only)
//! ```

use ::clarabel::algebra::CscMatrix;
use ::clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, SolverStatus,
    SupportedConeT::{NonnegativeConeT, ZeroConeT},
};
use nalgebra::DMatrix;

use crate::error::{Result, SynthError};

/// Settings shared by the allocation QPs: quiet, presolve off (so the data can
/// be updated in place) and tolerances tight enough for 1e-9 agreement.
pub(crate) fn settings() -> DefaultSettings<f64> {
    DefaultSettings {
        verbose: false,
        presolve_enable: false,
        input_sparse_dropzeros: false,
        tol_gap_abs: 1e-12,
        tol_gap_rel: 1e-12,
        tol_feas: 1e-12,
        tol_ktratio: 1e-10,
        max_iter: 100,
        ..DefaultSettings::default()
    }
}

/// A Clarabel error (a malformed problem we built, never the user's input).
pub(crate) fn internal(e: impl std::fmt::Display) -> SynthError {
    SynthError::OutOfRange {
        what: format!("Clarabel problem data ({e})"),
        expected: "a well-formed QP".into(),
        got: f64::NAN,
    }
}

/// A representative structure matrix (unit vectors evenly around the circle),
/// used to build the solver before the first `W(q)` is known.
pub(crate) fn initial_structure_column(j: usize, nt: usize) -> [f64; 2] {
    let a = std::f64::consts::TAU * (j as f64 + 0.5) / nt as f64;
    [a.cos(), a.sin()]
}

pub(crate) enum OutcomeKind {
    Solved,
    Infeasible,
    Failed(SolverStatus),
}

pub(crate) struct Outcome {
    pub kind: OutcomeKind,
    pub iterations: u32,
    /// Multipliers `lambda` of `W T = v` for the objective `1/2 (T - T_ref)^T P (T - T_ref)`
    /// in the convention `P (T - T_ref) = W^T lambda + (bound terms)`: Clarabel's KKT
    /// system `P x + c + A^T z = 0` gives `lambda = -z[0..2]`.
    pub lambda: [f64; 2],
}

pub(crate) struct ClarabelQp {
    solver: DefaultSolver<f64>,
    nt: usize,
    /// Nonzeros of `A` in CSC order; `w_pos[j]` is the index of `W[0, j]` (then `W[1, j]`).
    a_nz: Vec<f64>,
    w_pos: Vec<usize>,
    b: Vec<f64>,
    c: Vec<f64>,
    scale: f64,
}

impl std::fmt::Debug for ClarabelQp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ClarabelQp")
            .field("nt", &self.nt)
            .field("b", &self.b)
            .field("c", &self.c)
            .finish_non_exhaustive()
    }
}

impl ClarabelQp {
    pub(crate) fn new(
        t_min: &[f64],
        t_max: &[f64],
        weights: &[f64],
        t_ref: &[f64],
    ) -> Result<Self> {
        let nt = t_min.len();
        let scale = weights.iter().copied().fold(0.0, f64::max);
        let p = CscMatrix::new(
            nt,
            nt,
            (0..=nt).collect(),
            (0..nt).collect(),
            weights.iter().map(|d| d / scale).collect(),
        );
        let c: Vec<f64> = weights
            .iter()
            .zip(t_ref)
            .map(|(d, t)| -d / scale * t)
            .collect();
        let upper: Vec<usize> = (0..nt).filter(|&j| t_max[j].is_finite()).collect();
        let m = 2 + nt + upper.len();
        let mut colptr = vec![0];
        let mut rowval = Vec::new();
        let mut a_nz = Vec::new();
        let mut w_pos = Vec::with_capacity(nt);
        for j in 0..nt {
            let col = initial_structure_column(j, nt);
            w_pos.push(a_nz.len());
            rowval.extend_from_slice(&[0, 1, 2 + j]);
            a_nz.extend_from_slice(&[col[0], col[1], -1.0]);
            if let Some(k) = upper.iter().position(|&u| u == j) {
                rowval.push(2 + nt + k);
                a_nz.push(1.0);
            }
            colptr.push(a_nz.len());
        }
        let a = CscMatrix::new(m, nt, colptr, rowval, a_nz.clone());
        let mut b = vec![0.0, 0.0];
        b.extend(t_min.iter().map(|t| -t));
        b.extend(upper.iter().map(|&j| t_max[j]));
        let cones = [ZeroConeT(2), NonnegativeConeT(nt + upper.len())];
        let solver = DefaultSolver::new(&p, &c, &a, &b, &cones, settings()).map_err(internal)?;
        Ok(Self {
            solver,
            nt,
            a_nz,
            w_pos,
            b,
            c,
            scale,
        })
    }

    pub(crate) fn set_reference(&mut self, weights: &[f64], t_ref: &[f64]) -> Result<()> {
        for ((c, d), t) in self.c.iter_mut().zip(weights).zip(t_ref) {
            *c = -d / self.scale * t;
        }
        self.solver.update_q(&self.c).map_err(internal)
    }

    /// Solves for `W T = v`; writes the primal solution (or the last iterate) into `t`.
    pub(crate) fn solve(
        &mut self,
        structure: &DMatrix<f64>,
        v: [f64; 2],
        t: &mut Vec<f64>,
    ) -> Result<Outcome> {
        for j in 0..self.nt {
            self.a_nz[self.w_pos[j]] = structure[(0, j)];
            self.a_nz[self.w_pos[j] + 1] = structure[(1, j)];
        }
        self.b[0] = v[0];
        self.b[1] = v[1];
        self.solver.update_A(&self.a_nz).map_err(internal)?;
        self.solver.update_b(&self.b).map_err(internal)?;
        self.solver.solve();
        let sol = &self.solver.solution;
        t.clear();
        t.extend_from_slice(&sol.x);
        let kind = match sol.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => OutcomeKind::Solved,
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                OutcomeKind::Infeasible
            }
            other => OutcomeKind::Failed(other),
        };
        let lambda = match sol.z.as_slice() {
            [z0, z1, ..] => [-z0, -z1],
            _ => [0.0, 0.0],
        };
        Ok(Outcome {
            kind,
            iterations: sol.iterations,
            lambda,
        })
    }
}
