//! The one error type of `agon-verify`.

use agon_plant::PlantError;
use agon_synth::SynthError;
use thiserror::Error;

/// Malformed input to a check (the check itself failing is an outcome, not an error).
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum VerifyError {
    /// The model rejected a state.
    #[error(transparent)]
    Plant(#[from] PlantError),
    /// A synthesis routine rejected its input.
    #[error(transparent)]
    Synth(#[from] SynthError),
    /// A check was asked with a bad option.
    #[error("{what}: {reason}")]
    InvalidOption {
        /// Which option.
        what: String,
        /// Why.
        reason: String,
    },
}

/// Shorthand for results in this crate.
pub type Result<T, E = VerifyError> = std::result::Result<T, E>;
