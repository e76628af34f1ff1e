//! Running a checked design: the one place that picks the closed-loop runner for the
//! design's plant kind and controller.

use agon_verify::{Simulation, VerifyError};

use crate::design::Design;

/// Simulates the design's closed loop and summarizes it for `agon simulate`.
///
/// # Errors
/// The runner's errors (a law that fails, a plant it cannot run).
pub fn simulate(design: &Design) -> Result<Simulation, VerifyError> {
    agon_verify::simulate_stiff(&design.setup)
}
