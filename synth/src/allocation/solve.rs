//! The three methods of an [`Allocator`] (Clarabel QP with polishing, the four-tendon
//! fast path, the thesis bias allocation), the nearest wrench of an infeasible request,
//! and the common finish: tensions, bound activity, residual and violations.

use nalgebra::DMatrix;

use super::nearest::NearestQp;
use super::{fast, kkt, Allocation, AllocationStatus, Allocator, BoundActivity, ACTIVE_TOL};
use crate::bias_allocation::bias_allocation;
use crate::error::{Result, SynthError};
use crate::torque_bounds::BoundViolation;

impl Allocator {
    pub(super) fn solve_clarabel(
        &mut self,
        structure: &DMatrix<f64>,
        w: [f64; 2],
        out: &mut Allocation,
    ) -> Result<()> {
        let v = [w[0] / self.r, w[1] / self.r];
        let outcome = self.qp.solve(structure, v, &mut out.torques)?;
        out.solver_iterations = outcome.iterations;
        out.status = AllocationStatus::Ok;
        let failed = match outcome.kind {
            super::clarabel::OutcomeKind::Infeasible => {
                return self.nearest_into(structure, w, out)
            }
            super::clarabel::OutcomeKind::Solved => None,
            super::clarabel::OutcomeKind::Failed(status) => Some(status),
        };
        // Solved or not, a certified KKT point is the optimum.
        let qp = kkt::Qp {
            structure,
            v,
            t_min: self.bounds.lower(),
            t_max: self.bounds.upper(),
            weights: &self.weights,
            t_ref: &self.t_ref,
        };
        match (kkt::polish(&qp, outcome.lambda, &mut out.torques), failed) {
            (kkt::Polished::Optimal, _) => {}
            (kkt::Polished::Unpolished { kkt_residual }, None) => {
                out.status = AllocationStatus::Unpolished { kkt_residual };
            }
            (kkt::Polished::Unpolished { .. }, Some(solver_status)) => {
                out.status = AllocationStatus::NotSolved { solver_status };
            }
        }
        Ok(())
    }

    pub(super) fn solve_fast(
        &mut self,
        structure: &DMatrix<f64>,
        w: [f64; 2],
        out: &mut Allocation,
    ) -> Result<()> {
        if self.nt != 4 {
            return Err(SynthError::DimensionMismatch {
                what: "Method::Fast (number of tendons)".into(),
                expected: "4".into(),
                got: self.nt.to_string(),
            });
        }
        let v = [w[0] / self.r, w[1] / self.r];
        let cols = [
            [structure[(0, 0)], structure[(1, 0)]],
            [structure[(0, 1)], structure[(1, 1)]],
            [structure[(0, 2)], structure[(1, 2)]],
            [structure[(0, 3)], structure[(1, 3)]],
        ];
        let arr = |s: &[f64]| [s[0], s[1], s[2], s[3]];
        let problem = fast::FastProblem {
            cols,
            v,
            t_min: arr(self.bounds.lower()),
            t_max: arr(self.bounds.upper()),
            weights: arr(&self.weights),
            t_ref: arr(&self.t_ref),
        };
        out.solver_iterations = 0;
        out.status = AllocationStatus::Ok;
        match fast::solve(&problem) {
            fast::FastOutcome::Solved(t) => {
                out.torques.clear();
                out.torques.extend_from_slice(&t);
            }
            fast::FastOutcome::Infeasible => {
                out.torques.clear();
                self.nearest_into(structure, w, out)?;
            }
            // W (nearly) rank-deficient: the same QP through the general path.
            fast::FastOutcome::Degenerate => self.solve_clarabel(structure, w, out)?,
        }
        Ok(())
    }

    pub(super) fn solve_bias(
        &mut self,
        structure: &DMatrix<f64>,
        w: [f64; 2],
        n: f64,
        out: &mut Allocation,
    ) -> Result<()> {
        let b = structure * self.r;
        let bias = vec![n; self.nt];
        // Unbounded here: `finish` reports the bounds with ACTIVE_TOL like every path.
        let a = bias_allocation(&b, &w, &bias, None)?;
        out.torques.clear();
        out.torques.extend_from_slice(&a.torques);
        out.solver_iterations = 0;
        out.status = AllocationStatus::Ok;
        Ok(())
    }

    /// Fills `out` with the least-squares nearest wrench (the infeasible outcome).
    pub(super) fn nearest_into(
        &mut self,
        structure: &DMatrix<f64>,
        w: [f64; 2],
        out: &mut Allocation,
    ) -> Result<()> {
        if self.nearest.is_none() {
            self.nearest = Some(NearestQp::new(
                self.bounds.lower(),
                self.bounds.upper(),
                &self.weights,
                &self.t_ref,
            )?);
        }
        let Some(nq) = self.nearest.as_mut() else {
            return Ok(());
        };
        let v = [w[0] / self.r, w[1] / self.r];
        let iterations = nq.solve(structure, v, &self.t_ref, &mut out.torques)?;
        out.solver_iterations += iterations;
        // Interior-point iterates sit within the solver tolerance of the bounds.
        let (t_min, t_max) = (self.bounds.lower(), self.bounds.upper());
        for ((t, lo), hi) in out.torques.iter_mut().zip(t_min).zip(t_max) {
            *t = t.clamp(*lo, *hi);
        }
        let f = self.wrench(structure, &out.torques);
        let violation_norm = (f[0] - w[0]).hypot(f[1] - w[1]);
        out.status = AllocationStatus::Infeasible {
            nearest_wrench: f,
            nearest_torques: out.torques.clone(),
            violation_norm,
        };
        Ok(())
    }

    fn wrench(&self, structure: &DMatrix<f64>, t: &[f64]) -> [f64; 2] {
        let mut f = [0.0; 2];
        for (j, tj) in t.iter().enumerate() {
            f[0] += self.r * structure[(0, j)] * tj;
            f[1] += self.r * structure[(1, j)] * tj;
        }
        f
    }

    /// Tensions, activity, residual and bound violations from the torques.
    pub(super) fn finish(&self, structure: &DMatrix<f64>, w: [f64; 2], out: &mut Allocation) {
        let f = self.wrench(structure, &out.torques);
        out.residual = (f[0] - w[0]).hypot(f[1] - w[1]);
        out.tensions.clear();
        out.tensions.extend(out.torques.iter().map(|t| t / self.r));
        out.active.clear();
        out.bound_violations.clear();
        for (j, &t) in out.torques.iter().enumerate() {
            let (lo, hi) = (self.bounds.lower()[j], self.bounds.upper()[j]);
            let act = if (t - lo).abs() <= ACTIVE_TOL * (1.0 + lo.abs()) {
                BoundActivity::AtLower
            } else if hi.is_finite() && (t - hi).abs() <= ACTIVE_TOL * (1.0 + hi.abs()) {
                BoundActivity::AtUpper
            } else {
                BoundActivity::Free
            };
            out.active.push(act);
            if act == BoundActivity::Free && t < lo {
                out.bound_violations.push(BoundViolation {
                    motor: j,
                    torque: t,
                    bound: lo,
                });
            } else if act == BoundActivity::Free && t > hi {
                out.bound_violations.push(BoundViolation {
                    motor: j,
                    torque: t,
                    bound: hi,
                });
            }
        }
    }
}
