//! Controller synthesis for natural mechanical systems.
//!
//! - [`pd_gains`], [`scale_gains`]: PD gains from `(wn, zeta)` and `M(q0)` scaling [Y97 (3.17)].
//! - [`ControlLaw`] ([`laws`]): the control laws of [Y97] 3.1.1 / [K87], one file each
//!   ([`ComputedTorque`], [`PdPlus`]; for chains [`JointPdGravity`] [TA81 (22)],
//!   [`TaskPd`] [TA81 (32), (38)], [`ExactLinearization`] [K87 (23)] and the crank task
//!   [`crank_pd`] [TA81 4]) with their Lyapunov functions.
//! - [`bias_allocation`]: the thesis's closed-form allocation [Y97 (3.6)].
//! - [`allocation`]: bounded minimum-norm torque allocation (Clarabel QP, 4-tendon fast path),
//!   behind one bounds type, [`TorqueBounds`].
//! - [`workspace_map`]: the wrench-feasible workspace on a grid.
//! - [`Reference`]: the reference `q_d(t)` a law tracks.
//! - [`controller`]: the stiff-tendon controller (a law, then the allocation) and its
//!   typed configuration.
//! - [`elastic`]: the elastic rig's composite law (slow + fast, sliding-mode term), its LPV
//!   model and the nominal-point LQG observer [Y97 3.1.2, 4.3].
//! - [`structure`]: `ctrb`, `obsv`, controllability rank, PBH stabilizability/detectability.
//! - [`place`]: pole placement (Hessenberg-Ackermann, KNV0) and its observer dual.
//! - [`observer`]: the decentralized disturbance observer [Y97 (3.37)-(3.39)] and the
//!   velocity filter [Y97 (4.9)-(4.13)] ([`VelocityFilter`]).
//! - [`decentralized`]: decentralized control of the stiff rig [Y97 3.2], each motor alone
//!   with its disturbance observer ([`DecentralizedController`]).
//! - [`care`], [`dare`]: algebraic Riccati equations ([`riccati`]).
//! - [`robust`]: quadratic stabilization of norm-bounded uncertain systems by the
//!   Riccati route (Petersen-Hollot gamma-search), state feedback and observer.
//! - [`lyap`], [`dlyap`], [`sylvester`]: Lyapunov, Stein and Sylvester equations ([`lyapunov`]).
//! - [`lmi`]: linear matrix inequalities on Clarabel's PSD cone ([`LmiProblem`]) and the
//!   quadratic-stabilization designs ([`observer_quadratic_stabilization`],
//!   [`max_decay_observer`], [`state_feedback_quadratic_stabilization`]) [BEFB94 5.1, 7.2].
//! - [`lqr`], [`dlqr`], [`lqe`] / [`kalman`], [`dlqe`]: optimal regulators and estimators.
#![deny(missing_docs)]
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

// Clarabel's PSD cone calls BLAS/LAPACK symbols; agon-lapack defines them (in Rust).
use agon_lapack as _;

pub mod allocation;
pub mod bias_allocation;
pub use linalg::convert as dense;
pub mod controller;
pub mod decentralized;
pub mod elastic;
pub mod error;
pub mod gains;
pub mod laws;
pub(crate) mod linalg;
pub mod linearize;
pub mod lmi;
pub mod lqr;
pub mod lyapunov;
pub mod observer;
pub mod place;
pub mod reference;
pub mod riccati;
pub mod robust;
pub mod structure;
mod torque_bounds;
pub mod workspace_map;

pub use allocation::{
    Allocation, AllocationStatus, Allocator, BoundActivity, Method, Objective, TorqueBounds,
};
pub use bias_allocation::{bias_allocation, bias_allocation_into, BiasAllocation, BoundViolation};
pub use controller::{command_failure, AllocationKind, ControllerDesign, StiffTendonController};
pub use decentralized::{
    motor_certificate, DecentralizedCommand, DecentralizedController, DecentralizedDesign,
    MotorCertificate, VelocitySource,
};
pub use elastic::{
    rest_pretension, CompositeController, CompositeDesign, CompositeLyapunov, ElasticLpv,
    ElasticObserver, EtaRate, FastGains, ObserverDesign, ObserverWeights, SlidingMode,
};
pub use error::{Bound, BoundsError, Result, SynthError};
pub use gains::{pd_gains, scale_gains, PdGains, ScaledGains};
pub use laws::{
    computed_torque, crank_pd, mass_matrix_at, operational_space_torque, pd_plus, ComputedTorque,
    ControlLaw, CrankFeedback, CrankTaskMap, DiagonalGains, ExactLinearization, JointPdGravity,
    LawInput, LawKind, LawWorkspace, LyapunovValue, PdPlus, Resolution, TaskDamping, TaskPd,
};
pub use lmi::{
    max_decay_observer, max_decay_state_feedback, observer_quadratic_stabilization,
    state_feedback_quadratic_stabilization, LmiProblem, LmiSolution, LmiStatus, MatExpr,
    ObserverLmiOptions, QuadraticObserver, QuadraticStateFeedback,
};
pub use lqr::{dlqe, dlqr, kalman, lqe, lqr, LqeSolution, LqrSolution};
pub use lyapunov::{dlyap, dlyap_t, lyap, lyap_t, sylvester, LyapunovSolution, LyapunovStatus};
pub use observer::decentralized::{disturbance_observer_gains, DecentralizedObserverGains};
pub use observer::velocity_filter::VelocityFilter;
pub use place::{acker, place, place_observer, PlaceObserverSolution, PlaceSolution, PlaceStatus};
pub use reference::{Reference, ReferencePoint, Space};
pub use riccati::{
    care, care_g, dare, dare_g, CareOptions, DareOptions, RiccatiOptions, RiccatiSolution,
    RiccatiStatus,
};
pub use structure::{
    controllability_rank, ctrb, is_detectable, is_stabilizable, observability_rank, obsv, PbhMode,
    PbhReport,
};
pub use workspace_map::{
    wrench_feasible_map, wrench_margin, wrench_margin_with, WrenchFeasibleMap, WrenchSet,
};
