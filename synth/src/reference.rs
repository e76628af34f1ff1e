//! The reference `q_d(t)` a control law tracks, with its first two derivatives.
//!
//! [`Reference`] (a circle or an n-dimensional set point) is what a design asks
//! for; [`ReferencePoint`] is its value at one instant, which the laws read.
//! [`Reference::at_into`] refills a caller's point, so a closed loop evaluates
//! the reference at every integrator stage without allocating.

use serde::Serialize;

use crate::error::{check_len, check_positive, Result};

/// The coordinates a reference is written in, as the law that tracks it reads them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Space {
    /// The plant's generalized coordinates `q` (joint angles; for a tendon rig, the
    /// workpiece position, which is also its task position).
    Configuration,
    /// The output `y = h(q)` of an output map (a hand's position and orientation,
    /// [TA81] eq. 32, [K87]): the task-space laws track `y_d(t)`.
    Task,
}

impl Space {
    /// The dimension a reference in this space has for a plant with `nq`
    /// coordinates and `ny` outputs.
    pub fn dim(self, nq: usize, ny: usize) -> usize {
        match self {
            Self::Configuration => nq,
            Self::Task => ny,
        }
    }
}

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

impl ReferencePoint {
    /// The point `q_d = qd_d = qdd_d = 0` of dimension `n`.
    pub fn zeros(n: usize) -> Self {
        Self {
            q: vec![0.0; n],
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
        }
    }

    /// Dimension.
    pub fn dim(&self) -> usize {
        self.q.len()
    }

    fn set(&mut self, q: &[f64], qd: &[f64], qdd: &[f64]) {
        for (dst, src) in [(&mut self.q, q), (&mut self.qd, qd), (&mut self.qdd, qdd)] {
            dst.clear();
            dst.extend_from_slice(src);
        }
    }
}

/// A reference `q_d(t)` for a control law (not a simulation record, which is
/// [`agon_plant::sim::Trajectory`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub enum Reference {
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

impl Reference {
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
        let mut out = ReferencePoint::zeros(self.dim());
        self.at_into(t, &mut out);
        out
    }

    /// The reference at time `t`, into `out` (resized to [`Reference::dim`] if it
    /// has another length; no allocation once it has the right capacity).
    pub fn at_into(&self, t: f64, out: &mut ReferencePoint) {
        match self {
            Self::Circle {
                center,
                radius,
                omega,
                phase,
            } => {
                let (s, c) = (omega * t + phase).sin_cos();
                let w2 = omega * omega;
                out.set(
                    &[center[0] + radius * c, center[1] + radius * s],
                    &[-radius * omega * s, radius * omega * c],
                    &[-radius * w2 * c, -radius * w2 * s],
                );
            }
            Self::SetPoint { q } => {
                out.q.clear();
                out.q.extend_from_slice(q);
                out.qd.clear();
                out.qd.resize(q.len(), 0.0);
                out.qdd.clear();
                out.qdd.resize(q.len(), 0.0);
            }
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
