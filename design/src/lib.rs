//! The design-file layer of agon: reads a TOML design file, checks every value, and wires
//! it into the typed objects the libraries take ([`agon_verify::Setup`], plants, laws,
//! allocations). Nothing below this crate sees TOML.
//!
//! - [`Design`]: a checked design file; [`Design::thesis_rig`] is the built-in default.
//! - [`DesignFile`] ([`schema`]): the raw tables as serde reads them.
//! - [`DesignError`]: the file, the key, its line and why, with the library's error as
//!   its source.
//! - [`load_model`]: a `--model` argument (a preset, a design or a URDF file).
//!
//! Every table rejects unknown keys; type errors and non-physical values name the file,
//! the key and its line. See the README for a complete example.
#![deny(missing_docs)]
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

mod check;
mod design;
pub mod error;
pub mod models;
pub mod plan;
mod plant;
mod presets;
pub mod reproduce;
mod run;
pub mod schema;
mod setup;
mod spans;
pub mod synthesis;

pub use design::{Design, THESIS_RIG_TOML};
pub use error::{DesignError, Location};
pub use models::{
    load_model, load_model_with, load_plant, load_plant_with, LoadedModel, ModelOptions, PRESETS,
};
pub use plan::Plan;
pub use plant::chain_preset;
pub use presets::{design_preset, design_preset_names, DESIGN_PRESETS, SHIPPED_DESIGNS_DIR};
pub use run::{arm_target_pose, simulate, verify};
pub use schema::{
    ControllerSpec, DesignFile, InitialSpec, LinkSpec, MotorSpec, PlantSpec, SimulationSpec,
    TrajectorySpec, VerifySpec, WorkspaceSpec,
};
pub use setup::{
    verify_properties_for, VerifyDesign, WorkspaceDesign, DEFAULT_VERIFY_QD_MAX, MAX_SIM_SAMPLES,
    MAX_SIM_STEPS, MAX_VERIFY_SAMPLES,
};
pub use synthesis::{synthesis, Synthesis};
