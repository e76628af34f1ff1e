//! What an allocation answers: the torques, the tensions, whether the wrench was
//! produced and where each torque sits relative to its bounds.

use serde::Serialize;

use crate::torque_bounds::BoundViolation;

/// A torque is reported at a bound when it lies within
/// `ACTIVE_TOL * (1 + |bound|)` of it.
pub const ACTIVE_TOL: f64 = 1e-9;

/// Where a motor's torque sits relative to its bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum BoundActivity {
    /// Strictly between the bounds.
    Free,
    /// At `T_min` (within [`ACTIVE_TOL`]).
    AtLower,
    /// At `T_max` (within [`ACTIVE_TOL`]).
    AtUpper,
}

/// Whether the requested wrench could be produced.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub enum AllocationStatus {
    /// `r W T = w` holds with `T` inside its bounds (or, for [`Method::Bias`](super::Method::Bias),
    /// the equation holds and `bound_violations` lists what the bounds say).
    Ok,
    /// No `T` within the bounds produces `w`: the wrench is outside the
    /// feasible set at this `q`. The evidence is the least-squares solution of
    /// `min |r W T - w|^2` over the bounds.
    Infeasible {
        /// The nearest producible generalized force `r W T*` (N m).
        nearest_wrench: [f64; 2],
        /// Torques `T*` that produce it (N m), all within their bounds.
        nearest_torques: Vec<f64>,
        /// `|r W T* - w|`, the distance from `w` to the feasible set (N m).
        violation_norm: f64,
    },
    /// Clarabel solved the QP but its solution could not be polished to a
    /// certified optimum: the torques (its iterate, clamped into the bounds)
    /// produce the wrench only approximately and may miss the optimum by about
    /// the KKT residual. `Ok` from the QP paths means the KKT residual is at most
    /// `1e-12` times the problem's torque scale.
    Unpolished {
        /// The natural KKT residual of the torques (N m): the largest of the
        /// equality residual `|W T - w / r|`, the bound violation and the
        /// complementarity/multiplier-sign residual `|T_j - clamp(T_j - mu_j)|`.
        kkt_residual: f64,
    },
    /// Clarabel stopped without a solution or an infeasibility certificate
    /// (iteration limit, numerical trouble), and its last iterate could not be
    /// polished to a certified optimum; the torques are that iterate.
    NotSolved {
        /// Clarabel's status, as Clarabel gave it (serialized as its name, e.g.
        /// `"MaxIterations"`).
        #[serde(serialize_with = "solver_status_name")]
        solver_status: clarabel::solver::SolverStatus,
    },
}

/// Motor torques for one generalized force, and how they were obtained.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Allocation {
    /// Motor torques `T` (N m). For an infeasible wrench: the nearest torques.
    pub torques: Vec<f64>,
    /// Tendon tensions at rest `f = T / r` (N).
    pub tensions: Vec<f64>,
    /// Whether the wrench was produced.
    pub status: AllocationStatus,
    /// Per motor: free, at its lower or at its upper bound.
    pub active: Vec<BoundActivity>,
    /// Interior-point iterations (0 for the fast path and the bias method).
    pub solver_iterations: u32,
    /// `|r W T - w|` (N m).
    pub residual: f64,
    /// Bounds the torques violate; always empty for the QP paths (only
    /// [`Method::Bias`](super::Method::Bias) can violate them).
    pub bound_violations: Vec<BoundViolation>,
}

impl Allocation {
    /// An empty allocation to be filled by [`Allocator::allocate_into`](super::Allocator::allocate_into).
    pub fn empty() -> Self {
        Self {
            torques: Vec::new(),
            tensions: Vec::new(),
            status: AllocationStatus::Ok,
            active: Vec::new(),
            solver_iterations: 0,
            residual: 0.0,
            bound_violations: Vec::new(),
        }
    }

    /// Whether the wrench was produced within the bounds: status `Ok` (or
    /// `Unpolished`, whose torques are within the bounds and produce the wrench
    /// to about the KKT residual) and no bound violations.
    pub fn is_feasible(&self) -> bool {
        matches!(
            self.status,
            AllocationStatus::Ok | AllocationStatus::Unpolished { .. }
        ) && self.bound_violations.is_empty()
    }
}

/// Clarabel's status by its name (`MaxIterations`, `NumericalError`, ...), as its own
/// `Display` prints it.
fn solver_status_name<S: serde::Serializer>(
    status: &clarabel::solver::SolverStatus,
    s: S,
) -> Result<S::Ok, S::Error> {
    s.collect_str(status)
}

#[cfg(test)]
mod tests {
    use super::AllocationStatus;
    use clarabel::solver::SolverStatus;

    #[test]
    fn a_clarabel_status_is_kept_typed_and_written_by_its_name() {
        let s = AllocationStatus::NotSolved {
            solver_status: SolverStatus::MaxIterations,
        };
        assert!(matches!(
            s,
            AllocationStatus::NotSolved {
                solver_status: SolverStatus::MaxIterations
            }
        ));
        let json = serde_json::to_string(&s).unwrap();
        assert!(
            json.contains(r#""solver_status":"MaxIterations""#),
            "{json}"
        );
    }
}
