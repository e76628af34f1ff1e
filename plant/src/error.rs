//! The one error type of `agon-plant`: malformed or non-physical input.

use thiserror::Error;

/// A number as messages print it: the shortest text that reads back to the same
/// `f64`, in exponent form outside `[1e-4, 1e15)` (so `1e300` is `1e300`, not 301
/// digits).
///
/// # Examples
/// ```
/// use agon_plant::error::Num;
/// assert_eq!(Num(1e300).to_string(), "1e300");
/// assert_eq!(Num(-2.5e-7).to_string(), "-2.5e-7");
/// assert_eq!(Num(0.125).to_string(), "0.125");
/// assert_eq!(Num(f64::NAN).to_string(), "NaN");
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = self.0;
        let a = v.abs();
        if v == 0.0 || !v.is_finite() || (1e-4..1e15).contains(&a) {
            write!(f, "{v}")
        } else {
            write!(f, "{v:e}")
        }
    }
}

/// Malformed or non-physical input to a model or a simulation.
///
/// Every variant names what was wrong (`what`) so that a caller can report the
/// offending field; a front end adds the file and line.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum PlantError {
    /// A vector or matrix had the wrong length or shape.
    #[error("{what}: expected length {expected}, got {got}")]
    DimensionMismatch {
        /// Which argument or field.
        what: String,
        /// The length that was expected.
        expected: usize,
        /// The length that was given.
        got: usize,
    },
    /// A value was NaN or infinite.
    #[error("{what}: value {} is not finite", Num(*value))]
    NonFinite {
        /// Which argument or field.
        what: String,
        /// The offending value.
        value: f64,
    },
    /// A physical parameter that must be strictly positive was not.
    #[error("{what}: must be positive, got {}", Num(*value))]
    NonPositive {
        /// Which parameter.
        what: String,
        /// The offending value.
        value: f64,
    },
    /// A parameter that must be non-negative was negative.
    #[error("{what}: must be non-negative, got {}", Num(*value))]
    Negative {
        /// Which parameter.
        what: String,
        /// The offending value.
        value: f64,
    },
    /// An inertia (or mass) matrix that must be symmetric positive definite is not.
    #[error("{what}: inertia must be symmetric positive definite (smallest eigenvalue {min_eigenvalue:e})")]
    NotPositiveDefinite {
        /// Which inertia.
        what: String,
        /// Smallest eigenvalue of its symmetric part.
        min_eigenvalue: f64,
    },
    /// A rigid-body inertia violates the triangle inequality (no physical body has it).
    #[error("{what}: principal moments {moments:?} violate the triangle inequality")]
    TriangleInequality {
        /// Which inertia.
        what: String,
        /// The principal moments.
        moments: [f64; 3],
    },
    /// Too few tendons to pull a planar workpiece in every direction.
    #[error("a planar tendon positioner needs at least 3 tendons, got {got}")]
    TooFewTendons {
        /// How many were given.
        got: usize,
    },
    /// The passage points do not surround any workspace (the origin of positive
    /// tension combinations is not reached: the points lie in a half plane).
    #[error("passage points do not enclose a workspace: {reason}")]
    NoWorkspace {
        /// Why.
        reason: String,
    },
    /// The configuration lies outside the model's workspace.
    #[error("state q = {q:?} is outside the workspace: {reason}")]
    OutsideWorkspace {
        /// The configuration.
        q: Vec<f64>,
        /// Why (which constraint is violated, by how much).
        reason: String,
    },
    /// A model description (URDF, joint list) is malformed.
    #[error("{what}: {reason}")]
    InvalidModel {
        /// Which part of the description.
        what: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A URDF description is malformed: the file, the line of the offending
    /// element (when known), the element and what is wrong.
    #[error("{file}{}: {what}: {reason}", line.map(|l| format!(":{l}")).unwrap_or_default())]
    Urdf {
        /// The URDF file (or `<URDF text>`).
        file: String,
        /// 1-based line of the element.
        line: Option<usize>,
        /// The element and attribute, e.g. `joint 'j1' <limit>`.
        what: String,
        /// What is wrong and what was expected.
        reason: String,
    },
    /// Simulation or solver options that are individually valid but inconsistent
    /// (for example a fixed step that does not divide the output interval).
    #[error("{what}: {reason}")]
    InvalidOptions {
        /// Which option.
        what: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A numerical factorization failed where the model guarantees it should not
    /// (for example a mass matrix that is not positive definite at this state).
    #[error("{what}: numerical failure: {reason}")]
    Numerical {
        /// Which computation.
        what: String,
        /// What failed.
        reason: String,
    },
}

/// Shorthand for results in this crate.
pub type Result<T, E = PlantError> = std::result::Result<T, E>;

/// Checks that `v` has length `expected` and only finite entries.
pub(crate) fn check_vec(what: &str, v: &[f64], expected: usize) -> Result<()> {
    if v.len() != expected {
        return Err(PlantError::DimensionMismatch {
            what: what.to_string(),
            expected,
            got: v.len(),
        });
    }
    check_finite(what, v)
}

/// Checks that every entry of `v` is finite.
pub(crate) fn check_finite(what: &str, v: &[f64]) -> Result<()> {
    match v.iter().find(|x| !x.is_finite()) {
        Some(&value) => Err(PlantError::NonFinite {
            what: what.to_string(),
            value,
        }),
        None => Ok(()),
    }
}

/// Checks that a scalar parameter is finite and strictly positive.
pub(crate) fn check_positive(what: &str, value: f64) -> Result<()> {
    if !value.is_finite() {
        return Err(PlantError::NonFinite {
            what: what.to_string(),
            value,
        });
    }
    if value <= 0.0 {
        return Err(PlantError::NonPositive {
            what: what.to_string(),
            value,
        });
    }
    Ok(())
}

/// Checks that a scalar parameter is finite and non-negative.
pub(crate) fn check_nonnegative(what: &str, value: f64) -> Result<()> {
    if !value.is_finite() {
        return Err(PlantError::NonFinite {
            what: what.to_string(),
            value,
        });
    }
    if value < 0.0 {
        return Err(PlantError::Negative {
            what: what.to_string(),
            value,
        });
    }
    Ok(())
}
