//! Reference trajectories `q_d(t)` with their first two derivatives.

use serde::Serialize;

use crate::error::{check_len, check_positive, Result};

/// A reference `(q_d, qd_d, qdd_d)` at one instant.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReferencePoint {
    /// Desired position.
    pub q: Vec<f64>,
    /// Desired velocity.
    pub qd: Vec<f64>,
    /// Desired acceleration.
    pub qdd: Vec<f64>,
}

/// A reference trajectory.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub enum Trajectory {
    /// A circle `c + R (cos(w t + phase), sin(w t + phase))` in the plane of the first two coordinates.
    Circle {
        /// Centre (m).
        center: [f64; 2],
        /// Radius (m).
        radius: f64,
        /// Angular rate (rad/s).
        omega: f64,
        /// Phase at t = 0 (rad).
        phase: f64,
    },
    /// A constant set point.
    SetPoint {
        /// The target.
        q: Vec<f64>,
    },
}

impl Trajectory {
    /// A circle, checked.
    ///
    /// # Errors
    /// Non-finite centre, or a radius that is not positive.
    pub fn circle(center: [f64; 2], radius: f64, omega: f64, phase: f64) -> Result<Self> {
        check_len("trajectory.center", &center, 2)?;
        check_positive("trajectory.radius", radius)?;
        check_len("trajectory.omega", &[omega, phase], 2)?;
        Ok(Self::Circle {
            center,
            radius,
            omega,
            phase,
        })
    }

    /// Dimension of the reference.
    pub fn dim(&self) -> usize {
        match self {
            Self::Circle { .. } => 2,
            Self::SetPoint { q } => q.len(),
        }
    }

    /// The reference at time `t`.
    pub fn at(&self, t: f64) -> ReferencePoint {
        match self {
            Self::Circle {
                center,
                radius,
                omega,
                phase,
            } => {
                let (s, c) = (omega * t + phase).sin_cos();
                let w2 = omega * omega;
                ReferencePoint {
                    q: vec![center[0] + radius * c, center[1] + radius * s],
                    qd: vec![-radius * omega * s, radius * omega * c],
                    qdd: vec![-radius * w2 * c, -radius * w2 * s],
                }
            }
            Self::SetPoint { q } => ReferencePoint {
                q: q.clone(),
                qd: vec![0.0; q.len()],
                qdd: vec![0.0; q.len()],
            },
        }
    }

    /// Radial error `|q - c| - R` of a planar point from a circle (zero for other references).
    pub fn radial_error(&self, q: &[f64]) -> f64 {
        match self {
            Self::Circle { center, radius, .. } if q.len() >= 2 => {
                ((q[0] - center[0]).powi(2) + (q[1] - center[1]).powi(2)).sqrt() - radius
            }
            _ => 0.0,
        }
    }
}
