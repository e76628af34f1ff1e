//! Running a checked design: the one place that picks the closed-loop runner for the
//! design's plant kind and controller.

use agon_verify::{Simulation, VerifyError};

use crate::design::Design;
use crate::plan::Plan;

/// Simulates the design's closed loop and summarizes it for `agon simulate`.
///
/// # Errors
/// The runner's errors (a law that fails, a plant it cannot run).
pub fn simulate(design: &Design) -> Result<Simulation, VerifyError> {
    match &design.plan {
        Plan::Stiff => agon_verify::simulate_stiff(&design.setup),
        Plan::Decentralized(s) => agon_verify::simulate_decentralized(s),
        Plan::Elastic(s) => agon_verify::simulate_elastic(s),
        Plan::Arm(p) => agon_verify::simulate_arm(&p.setup()?),
    }
}
