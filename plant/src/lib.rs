//! Models of natural mechanical systems and their simulation.
//!
//! - [`NaturalSystem`] / [`OutputMap`]: `M(q) qdd + C(q, qd) qd + g(q) = tau` and `y = h(q)`.
//! - [`tendon`]: the planar tendon ("agonistic") positioner of [Y97], stiff and elastic.
//! - [`chain`]: serial chains of revolute and prismatic joints, the [TA81] arm, URDF loading.
//! - [`motor`]: the DC motor of [Y97] 3.3.
//! - [`PlantModel`]: any of these as a design describes it.
//! - [`sim`]: fixed-step RK4 and adaptive Dormand-Prince 5(4) with events.
//!
//! Conventions are those of `docs/models.md`; SI units throughout.
#![deny(missing_docs)]
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

pub mod chain;
pub mod error;
pub mod motor;
pub mod plant_model;
pub mod sim;
pub mod system;
pub mod tendon;

pub use chain::{ChainData, SerialChain};
pub use error::{PlantError, Result};
pub use motor::DcMotor;
pub use plant_model::{ChainOutput, PlantModel};
pub use sim::{simulate, SimOptions, SimStatus};
pub use system::{Data, NaturalSystem, OutputMap, Terms};
pub use tendon::{
    ElasticTendonPositioner, StiffTendonPositioner, Tendon, TendonGeometry, TendonKinematics,
    TendonParams,
};
