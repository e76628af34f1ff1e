//! Property checks of models and closed loops, with counterexamples.
//!
//! - [`check_run`]: torques, tensions and voltages of a closed-loop run, with counterexamples.
//! - [`identity_residuals`]: the natural-system identities of docs/models.md 1 at one state.
#![deny(missing_docs)]
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

pub mod closed_loop;
pub mod error;
pub mod experiments;
pub mod identities;

pub use closed_loop::{check_run, LoopCheck, PropertyCheck, TrackingSummary};
pub use error::{Result, VerifyError};
pub use experiments::{y1_comparison, PaperComparison};
pub use identities::{identity_residuals, IdentityResiduals, IdentityWorkspace};
