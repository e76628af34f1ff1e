//! The planar tendon ("agonistic") positioner of [Y97]: a point workpiece pulled
//! by `n_t >= 3` tendons through fixed passage points by DC motors.
//!
//! - [`TendonGeometry`]: passage points, the workspace, and (in
//!   [`TendonGeometry::tendons`] and [`Tendon::direction_rate`], the one place each) `l_i`,
//!   `b_i`, `bdot_i`, hence `W(q)` and `Wdot`.
//! - [`StiffTendonPositioner`]: inextensible tendons, a 2-DOF natural system [Y97 2.1].
//! - [`ElasticTendonPositioner`]: elastic tendons with slack, `2 + n_t` DOF [Y97 2.2].

mod dynamics;
mod elastic;
mod geometry;
mod stiff;

pub use dynamics::{ElasticTendonDynamics, StiffTendonDynamics, LEFT_WORKSPACE};
pub use elastic::ElasticTendonPositioner;
pub use geometry::{LengthFormula, Tendon, TendonGeometry, TendonKinematics, MIN_TENDON_LENGTH};
pub use stiff::StiffTendonPositioner;

use crate::error::{check_nonnegative, check_positive, Result};

/// Physical parameters shared by the stiff and elastic tendon models.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TendonParams {
    /// Workpiece mass `m` (kg).
    pub mass: f64,
    /// Pulley radius `r` (m).
    pub pulley_radius: f64,
    /// Rotor (plus pulley) inertia `J` (kg m^2).
    pub rotor_inertia: f64,
    /// Coulomb friction force `alpha` (N) at each pulley rim; 0 for none [Y97 5.1].
    pub coulomb_friction: f64,
}

impl TendonParams {
    /// The thesis rig [Y97 5.1]: m = 0.01 kg, r = 0.01 m, J = 1e-6 kg m^2 (10 g cm^2), no friction.
    pub fn thesis() -> Self {
        Self {
            mass: 0.01,
            pulley_radius: 0.01,
            rotor_inertia: 1e-6,
            coulomb_friction: 0.0,
        }
    }

    /// Checks the parameters for physical sense.
    ///
    /// # Errors
    /// [`crate::PlantError::NonPositive`] or [`crate::PlantError::NonFinite`]
    /// naming the parameter; [`crate::PlantError::Negative`] for negative friction.
    pub fn check(&self) -> Result<()> {
        check_positive("mass (workpiece mass m)", self.mass)?;
        check_positive("pulley_radius (r)", self.pulley_radius)?;
        check_positive("rotor_inertia (J)", self.rotor_inertia)?;
        check_nonnegative("coulomb_friction (alpha)", self.coulomb_friction)
    }
}

/// Half-width of the thesis rig's passage-point square, a = 0.08 m [Y97 5.1].
pub const THESIS_A: f64 = 0.08;

/// Elastic tendon stiffness of the thesis rig, k = 1000 N/m (deliberately soft) [Y97 5.1].
pub const THESIS_STIFFNESS: f64 = 1000.0;

/// The thesis rig's passage points `(-a,0), (0,-a), (a,0), (0,a)` with a = 0.08 m.
pub(crate) fn thesis_geometry() -> TendonGeometry {
    TendonGeometry::square_unchecked(THESIS_A)
}
