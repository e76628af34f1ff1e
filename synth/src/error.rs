//! The errors of `agon-synth`: [`SynthError`] for malformed input to a synthesis routine,
//! and [`BoundsError`] (one of its variants) for torque bounds.

use agon_plant::error::Num;
use agon_plant::PlantError;
use thiserror::Error;

/// Malformed input to a synthesis routine or a control law.
///
/// Well-posed problems without a good answer (a wrench outside the feasible set,
/// a singular configuration the law must refuse) are outcomes, not errors.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SynthError {
    /// The model rejected a state or parameter.
    #[error(transparent)]
    Plant(#[from] PlantError),
    /// Torque bounds broke the rule of [`crate::TorqueBounds`].
    #[error(transparent)]
    TorqueBounds(#[from] BoundsError),
    /// A vector or matrix had the wrong shape.
    #[error("{what}: expected {expected}, got {got}")]
    DimensionMismatch {
        /// Which argument.
        what: String,
        /// The expected length or shape.
        expected: String,
        /// The given length or shape.
        got: String,
    },
    /// A value was NaN or infinite.
    #[error("{what}: value {} is not finite", Num(*value))]
    NonFinite {
        /// Which argument.
        what: String,
        /// The value.
        value: f64,
    },
    /// A matrix that must be square is not.
    #[error("{what}: must be square, got {rows}x{cols}")]
    NotSquare {
        /// Which matrix (e.g. `A`).
        what: String,
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
    },
    /// A matrix that must be symmetric is not.
    #[error("{what}: must be symmetric (relative asymmetry |X - X^T|_F / |X|_F = {asymmetry:e})")]
    NotSymmetric {
        /// Which matrix (e.g. `Q`).
        what: String,
        /// Relative asymmetry.
        asymmetry: f64,
    },
    /// A matrix that must be symmetric positive definite (or semidefinite) is not.
    #[error("{what}: must be {required}, smallest eigenvalue {min_eigenvalue:e}")]
    NotPositiveDefinite {
        /// Which matrix (e.g. `R`).
        what: String,
        /// "positive definite" or "positive semidefinite".
        required: String,
        /// Its smallest eigenvalue.
        min_eigenvalue: f64,
    },
    /// A parameter was outside its admissible range.
    #[error("{what}: expected {expected}, got {}", Num(*got))]
    OutOfRange {
        /// Which parameter.
        what: String,
        /// The admissible range, in words.
        expected: String,
        /// The given value.
        got: f64,
    },
    /// A task-space law asked for a configuration where the task Jacobian `J` is
    /// not onto (or nearly not): the law refuses rather than return huge torques
    /// [K87 Theorem LEL]. Carries the configuration and the smallest singular value.
    #[error(
        "{law}: the task Jacobian J(q) is singular at q = ({}): smallest singular value {sigma_min:.3e} is below the guard {guard:.3e}; a linearizing, decoupling feedback exists only where J is onto [K87 Theorem LEL]",
        fmt_q(q)
    )]
    SingularJacobian {
        /// Which law refused.
        law: String,
        /// The configuration.
        q: Vec<f64>,
        /// The smallest singular value of `J(q)` (from an SVD).
        sigma_min: f64,
        /// The guard it fell below.
        guard: f64,
    },
    /// A task-space law was asked for without an output map `y = h(q)`.
    #[error("{law}: needs a chain plant with an output map y = h(q): the law tracks y_d(t) in task space")]
    MissingOutputMap {
        /// Which law.
        law: String,
    },
    /// A dense decomposition (SVD, eigenvalues) failed to converge on finite input.
    #[error("{what}: {routine} did not converge")]
    Decomposition {
        /// Which matrix.
        what: String,
        /// Which decomposition.
        routine: String,
    },
}

/// `q` as `0.1000, -0.3000, ...` for an error message.
fn fmt_q(q: &[f64]) -> String {
    let parts: Vec<String> = q.iter().map(|v| format!("{v:.4}")).collect();
    parts.join(", ")
}

/// Which of a motor's two torque bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bound {
    /// The lower bound `T_min` (the pretension).
    Min,
    /// The upper bound `T_max`.
    Max,
}

impl std::fmt::Display for Bound {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Min => "T_min",
            Self::Max => "T_max",
        })
    }
}

/// Torque bounds that break the rule `0 <= T_min <= T_max`, `T_min` finite,
/// `T_max` finite or `+inf` (docs/models.md 6.1): which bound, which motor, and why.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum BoundsError {
    /// A bound vector has another length than the other one or the rig.
    #[error("{bound}: expected length {expected}, got length {got}")]
    Length {
        /// The bound vector of the wrong length.
        bound: Bound,
        /// The length expected (motors).
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// `T_min` is NaN or infinite, or `T_max` is NaN or `-inf`.
    #[error("{bound}[{motor}]: value {} is not finite", Num(*value))]
    NotFinite {
        /// Which bound.
        bound: Bound,
        /// Motor index (0-based).
        motor: usize,
        /// The value.
        value: f64,
    },
    /// `T_min < 0`: a tendon can only pull.
    #[error(
        "T_min[{motor}] (pretension): expected T_min >= 0 (tendons can only pull), got {}",
        Num(*value)
    )]
    Negative {
        /// Motor index (0-based).
        motor: usize,
        /// The value.
        value: f64,
    },
    /// `T_min > T_max`.
    #[error("T_min[{motor}]: expected T_min <= T_max = {}, got {}", Num(*max), Num(*min))]
    Crossed {
        /// Motor index (0-based).
        motor: usize,
        /// Its `T_min`.
        min: f64,
        /// Its `T_max`.
        max: f64,
    },
    /// `T_max = +inf` where a path needs a finite upper bound.
    #[error("T_max[{motor}]: value inf is not finite (a finite upper bound is needed here)")]
    Unbounded {
        /// Motor index (0-based).
        motor: usize,
    },
}

impl BoundsError {
    /// The bound that is wrong: `T_min` for a crossed pair (it is the one
    /// checked against `T_max`).
    pub fn bound(&self) -> Bound {
        match self {
            Self::Length { bound, .. } | Self::NotFinite { bound, .. } => *bound,
            Self::Negative { .. } | Self::Crossed { .. } => Bound::Min,
            Self::Unbounded { .. } => Bound::Max,
        }
    }
}

/// Shorthand for results in this crate.
pub type Result<T, E = SynthError> = std::result::Result<T, E>;

/// Checks that `v` has length `n` and only finite entries.
pub(crate) fn check_len(what: &str, v: &[f64], n: usize) -> Result<()> {
    if v.len() != n {
        return Err(SynthError::DimensionMismatch {
            what: what.to_string(),
            expected: format!("length {n}"),
            got: format!("length {}", v.len()),
        });
    }
    match v.iter().find(|x| !x.is_finite()) {
        Some(&value) => Err(SynthError::NonFinite {
            what: what.to_string(),
            value,
        }),
        None => Ok(()),
    }
}

/// Checks `lo < value < hi` style ranges: finite and strictly positive.
pub(crate) fn check_positive(what: &str, value: f64) -> Result<()> {
    if !value.is_finite() || value <= 0.0 {
        return Err(SynthError::OutOfRange {
            what: what.to_string(),
            expected: "a finite number > 0".into(),
            got: value,
        });
    }
    Ok(())
}
