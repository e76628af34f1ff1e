//! Closed-loop runs and property checks of models and closed loops, with counterexamples.
//!
//! - [`Setup`]: what one closed-loop run needs, as typed values.
//! - [`run_closed_loop`]: simulates a setup and records every output sample.
//! - [`run_arm`] ([`ArmSetup`] -> [`ArmRun`]): a law of [TA81] or [K87] on a serial chain,
//!   digital or continuous, with the crank's constraint; [`reachability`] of a set point.
//! - [`review`]: the scenarios of a setup (its own run, the start at the circle's
//!   centre), their checks and the paper-vs-ours rows.
//! - [`check_run`]: torques, tensions and voltages of a closed-loop run, with counterexamples.
//! - [`property`]: properties over sampled domains ([`property::Property`], one file
//!   each), the engine [`property::check`] and its [`PropertyReport`]; [`sampling`]:
//!   the domains and point sequences.
//! - [`testing`]: `check_natural_system` and proptest strategies for users' own models.
//! - [`identity_residuals`]: the natural-system identities of docs/models.md 1 at one state.
#![deny(missing_docs)]
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

pub mod arm_run;
pub mod certify;
pub mod closed_loop;
pub mod error;
pub mod experiments;
pub mod identities;
pub mod interval;
pub mod merge;
pub mod property;
pub mod reach;
pub mod review;
pub mod run;
pub mod sampling;
pub mod setup;
pub mod suite;
pub mod testing;

pub use arm_run::{
    run_arm, ArmControl, ArmOutput, ArmReference, ArmRun, ArmSample, ArmSetup, ArmSummary,
    CrankConstraint, PathProfile, DEFAULT_CONTROL_PERIOD,
};
pub use closed_loop::{check_run, LoopCheck, PropertyCheck, TrackingSummary};
pub use error::{Result, VerifyError};
pub use experiments::{y1_comparison, PaperComparison};
pub use identities::{identity_residuals, IdentityResiduals, IdentityWorkspace};
pub use merge::merge;
pub use property::{check, Property, PropertyReport, SampleOptions, Status};
pub use reach::{reachability, ReachVerdict, Reachability};
pub use review::{review, Review, Scenario};
pub use run::{run_closed_loop, ClosedLoopRun, LoopSample, RunEnd};
pub use sampling::{Block, Domain, Sampler};
pub use setup::{IntegratorKind, Setup, SimulationDesign};
pub use suite::{verify_model, verify_setup, SuiteOptions, PROPERTIES};
