//! Closed-loop runs and property checks of models and closed loops, with counterexamples.
//!
//! - [`Setup`]: what one closed-loop run needs, as typed values.
//! - [`run_closed_loop`]: simulates a setup and records every output sample.
//! - [`run_elastic`]: the elastic rig under the composite law (and its observer), with
//!   its record and summary ([`ElasticSetup`], [`ElasticRun`]).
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

pub mod certify;
pub mod closed_loop;
pub mod elastic_run;
pub mod error;
pub mod experiments;
pub mod identities;
pub mod interval;
pub mod merge;
pub mod property;
pub mod review;
pub mod run;
pub mod sampling;
pub mod setup;
pub mod suite;
pub mod testing;

pub use closed_loop::{check_run, LoopCheck, PropertyCheck, TrackingSummary};
pub use elastic_run::{
    run_elastic, ElasticRow, ElasticRun, ElasticSample, ElasticSetup, ElasticSummary, Pretension,
    SlackEvent, DEFAULT_CONTROL_PERIOD,
};
pub use error::{Result, VerifyError};
pub use experiments::{y1_comparison, PaperComparison};
pub use identities::{identity_residuals, IdentityResiduals, IdentityWorkspace};
pub use merge::merge;
pub use property::{check, Property, PropertyReport, SampleOptions, Status};
pub use review::{review, Review, Scenario};
pub use run::{run_closed_loop, ClosedLoopRun, LoopSample, RunEnd};
pub use sampling::{Block, Domain, Sampler};
pub use setup::{IntegratorKind, Setup, SimulationDesign};
pub use suite::{verify_model, verify_setup, SuiteOptions, PROPERTIES};
