//! Serial chains of rigid links with revolute and prismatic joints.
//!
//! - [`SerialChain`]: the immutable model (joints, links, gravity), validated at
//!   construction, loadable from URDF ([`SerialChain::from_urdf_str`]).
//! - [`crate::NaturalSystem`] for it: `M` by the composite-rigid-body algorithm,
//!   exact `dM/dq` by forward-mode automatic differentiation of the same code,
//!   `C` and `Mdot` in Christoffel form, `g = dV/dq`, inverse dynamics by the RNEA.
//! - In-place, allocation-free evaluation with a [`ChainData`] workspace:
//!   [`SerialChain::mcg_with`], [`SerialChain::terms_with`].
//! - Output maps: [`FramePointMap`] (a point on the last link), [`Ta81TaskMap`].
//! - Presets: [`ta81_arm`] ([TA81] Table 1) and [`planar_2link`].
//!
//! # Examples
//! ```
//! use agon_plant::chain::ta81_arm;
//! use agon_plant::NaturalSystem;
//! use nalgebra::DMatrix;
//! let arm = ta81_arm().unwrap();
//! let mut m = DMatrix::zeros(4, 4);
//! arm.mass_matrix(&[0.0; 4], &mut m).unwrap();
//! // Upright arm: M11 is the sum of the links' Iz, 0.04 + 0.008 + 0.0025 + 0.001.
//! assert!((m[(0, 0)] - 0.0515).abs() < 1e-12);
//! ```
//!
//! # References
//! docs/models.md 1 and 3; [TA81] Table 1; Featherstone, *Rigid Body Dynamics Algorithms*,
//! 2008, sec. 5.3 (RNEA), 6.2 (CRBA).

mod ad;
mod crba;
mod dynamics;
mod energy;
mod kinematics;
mod model;
mod output;
mod presets;
mod rnea;
mod urdf;

pub use dynamics::ChainData;
pub use model::{Joint, JointKind, JointLimits, Link, SerialChain, DEFAULT_GRAVITY, INERTIA_TOL};
pub use output::{FramePointMap, Ta81TaskMap};
pub use presets::{
    planar_2link, planar_2link_with_tip, ta81_arm, ta81_arm_with_task_map, ChainWithOutput,
};
pub use urdf::{UrdfModel, UrdfOptions, UrdfWarning};
