//! The one error type of `agon-synth`: malformed input to a synthesis routine.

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
    /// A dense decomposition (SVD, eigenvalues) failed to converge on finite input.
    #[error("{what}: {routine} did not converge")]
    Decomposition {
        /// Which matrix.
        what: String,
        /// Which decomposition.
        routine: String,
    },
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
