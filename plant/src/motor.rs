//! The DC motor of [Y97] 3.3: torque, current and voltage with back EMF.

use crate::error::{check_positive, Result};

/// A permanent-magnet DC motor with armature inductance neglected:
///
/// ```text
/// T = k_t i,     u_V = R i + k_e thetad = (R / k_t) T + k_e thetad,     |u_V| <= u_max
/// ```
///
/// # References
/// [Y97] 3.3; docs/models.md 2.4 (constants in N m/A, not the thesis's kgf m/A).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DcMotor {
    /// Armature resistance `R` (ohm).
    pub resistance: f64,
    /// Torque constant `k_t` (N m/A).
    pub torque_constant: f64,
    /// Back-EMF constant `k_e` (V s/rad); equal to `k_t` in SI units.
    pub back_emf_constant: f64,
    /// Supply limit `u_max` (V).
    pub voltage_limit: f64,
}

impl DcMotor {
    /// A motor with checked constants.
    ///
    /// # Errors
    /// [`crate::PlantError::NonPositive`] naming a non-positive or non-finite constant.
    pub fn new(
        resistance: f64,
        torque_constant: f64,
        back_emf_constant: f64,
        voltage_limit: f64,
    ) -> Result<Self> {
        check_positive("resistance (R)", resistance)?;
        check_positive("torque_constant (k_t)", torque_constant)?;
        check_positive("back_emf_constant (k_e)", back_emf_constant)?;
        check_positive("voltage_limit", voltage_limit)?;
        Ok(Self {
            resistance,
            torque_constant,
            back_emf_constant,
            voltage_limit,
        })
    }

    /// Clifton JDTH-2250 of the thesis rig: R = 1.2 ohm, k_t = k_e = 8 oz in/A =
    /// 0.0565 N m/A, 24 V supply [Y97 3.3], docs/models.md 2.4.
    pub fn clifton_jdth_2250() -> Self {
        Self {
            resistance: 1.2,
            torque_constant: 0.0565,
            back_emf_constant: 0.0565,
            voltage_limit: 24.0,
        }
    }

    /// Armature current `i = T / k_t` (A) for a shaft torque `T` (N m).
    pub fn current(&self, torque: f64) -> f64 {
        torque / self.torque_constant
    }

    /// Shaft torque `T = k_t i` (N m) for a current `i` (A).
    pub fn torque(&self, current: f64) -> f64 {
        self.torque_constant * current
    }

    /// Terminal voltage `u_V = (R / k_t) T + k_e thetad` (V).
    pub fn voltage(&self, torque: f64, speed: f64) -> f64 {
        self.resistance / self.torque_constant * torque + self.back_emf_constant * speed
    }

    /// Torque that a voltage `u_V` gives at speed `thetad`: `T = k_t (u_V - k_e thetad) / R`.
    pub fn torque_from_voltage(&self, voltage: f64, speed: f64) -> f64 {
        self.torque_constant * (voltage - self.back_emf_constant * speed) / self.resistance
    }

    /// Whether the voltage for `(T, thetad)` is within the supply limit.
    pub fn within_limit(&self, torque: f64, speed: f64) -> bool {
        self.voltage(torque, speed).abs() <= self.voltage_limit
    }

    /// The torque the supply can deliver at `thetad`, as `[T_min, T_max]`:
    /// `k_t (+-u_max - k_e thetad) / R`.
    pub fn torque_range(&self, speed: f64) -> [f64; 2] {
        [
            self.torque_from_voltage(-self.voltage_limit, speed),
            self.torque_from_voltage(self.voltage_limit, speed),
        ]
    }
}
