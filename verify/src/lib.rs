//! Closed-loop runs and property checks of models and closed loops, with counterexamples.
//!
//! - [`Setup`]: what one closed-loop run needs, as typed values.
//! - [`run_closed_loop`]: simulates a setup and records every output sample.
//! - [`run_decentralized`]: the decentralized controller [Y97 3.2] on the stiff rig
//!   ([`DecentralizedSetup`]), with its observers in the loop.
//! - [`run_elastic`]: the elastic rig under the composite law (and its observer), with
//!   its record and summary ([`ElasticSetup`], [`ElasticRun`]).
//! - [`run_arm`] ([`ArmSetup`] -> [`ArmRun`]): a law of [TA81] or [K87] on a serial chain,
//!   digital or continuous, with the crank's constraint; [`reachability`] of a set point.
//! - [`review`]: the scenarios of a setup (its own run, the start at the circle's
//!   centre), their checks and the paper-vs-ours rows.
//! - [`check_run`]: torques, tensions and voltages of a closed-loop run, with counterexamples.
//! - [`property`]: properties over sampled domains ([`property::Property`], one file
//!   each), the engine [`property::check`] and its [`PropertyReport`]; [`sampling`]:
//!   the domains and point sequences.
//! - [`testing`]: `check_natural_system` and proptest strategies for users' own models.
//! - [`simulation`]: what `agon simulate` writes for a run (samples, summary, figures).
//! - [`identity_residuals`]: the natural-system identities of docs/models.md 1 at one state.
#![deny(missing_docs)]
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

pub mod arm_run;
pub mod certify;
pub mod closed_loop;
pub mod decentralized_run;
pub mod elastic_run;
pub mod error;
pub mod experiments;
mod filtered;
pub mod identities;
pub mod ik;
pub mod interval;
pub mod merge;
pub mod property;
pub mod reach;
pub mod reproduce;
pub mod review;
pub mod run;
pub mod sampling;
pub mod setup;
pub mod simulation;
pub mod suite;
pub mod testing;

pub use arm_run::{
    run_arm, ArmControl, ArmOutput, ArmReference, ArmRun, ArmSample, ArmSetup, ArmSummary,
    CrankConstraint, PathProfile,
};
pub use closed_loop::{check_run, LoopCheck, PropertyCheck, TrackingSummary};
pub use decentralized_run::{
    run_decentralized, DecentralizedRun, DecentralizedSample, DecentralizedSetup,
    DecentralizedSummary,
};
pub use elastic_run::{
    run_elastic, ElasticRow, ElasticRun, ElasticSample, ElasticSetup, ElasticSummary,
    EstimationError, ObserverCertificate, ObserverEstimate, ObserverGain, Pretension, SlackEvent,
};
pub use error::{Result, VerifyError};
pub use experiments::{y1_comparison, PaperComparison};
pub use identities::{identity_residuals, IdentityResiduals, IdentityWorkspace};
pub use ik::{
    arm_target_pose, damped_least_squares, ArmTargetPose, DlsOptions, DlsPose, IkOutcome,
};
pub use merge::merge;
pub use property::{check, Property, PropertyReport, SampleOptions, Status};
pub use reach::{reachability, ReachVerdict, Reachability};
pub use reproduce::{rows_markdown, ReproRow};
pub use review::{review, Review, Scenario};
pub use run::{run_closed_loop, run_closed_loop_filtered, ClosedLoopRun, LoopSample, RunEnd};
pub use sampling::{Block, Domain, Sampler};
pub use setup::{IntegratorKind, Setup, SimulationDesign, DEFAULT_CONTROL_PERIOD};
pub use simulation::{
    lyapunov_figure, lyapunov_series, lyapunov_unit, simulate_arm, simulate_decentralized,
    simulate_elastic, simulate_stiff, spans_decades, FigureSpec, LyapunovSeries, SeriesSpec,
    Simulation, Timeseries, LOG_SPAN,
};
pub use suite::{
    lyapunov_along_design_run, verify_model, verify_setup, SuiteOptions, MAP_INNER_DRAWS,
    PROPERTIES,
};
