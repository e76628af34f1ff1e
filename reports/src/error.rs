//! The error type of the crate.

use std::path::PathBuf;

/// Everything that can go wrong while writing a report.
///
/// Malformed input (mismatched lengths, nothing finite to plot) and failures of the
/// file system or of the plotting backend are errors; there are no "outcomes" here.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// A file-system operation failed.
    #[error("{}: {}", path.display(), io_cause(source))]
    Io {
        /// The file or directory the operation was about.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The plotting backend failed to draw or encode a figure.
    #[error("plotting {what} failed: {reason}")]
    Plot {
        /// What was being drawn.
        what: String,
        /// The backend's message.
        reason: String,
    },
    /// The embedded font could not be registered with the plotting backend.
    #[error("font {family} could not be registered: {reason}")]
    Font {
        /// The font family name.
        family: String,
        /// Why it failed.
        reason: String,
    },
    /// The output path holds something agon must not replace: a file, a device, a
    /// link, or a folder that agon did not write (without `force`).
    #[error("{}: {reason}", path.display())]
    OutputExists {
        /// The path the user gave.
        path: PathBuf,
        /// What is there and what to do.
        reason: String,
    },
    /// Running or synthesizing what a report shows failed; `context` says for what
    /// (e.g. the design file, or `[workspace]`).
    #[error("{context}: {source}")]
    Synth {
        /// What was being computed.
        context: String,
        /// The synthesis or simulation error.
        #[source]
        source: agon_synth::SynthError,
    },
    /// A plot was given no finite data point at all.
    #[error("{what} has no finite data to plot")]
    NoFiniteData {
        /// The plot or series concerned.
        what: String,
    },
    /// Two lengths that must agree do not.
    #[error("dimension mismatch in {what}: expected {expected}, got {got}")]
    DimensionMismatch {
        /// The argument concerned.
        what: String,
        /// The length that was expected.
        expected: usize,
        /// The length that was given.
        got: usize,
    },
    /// Some other argument is invalid (a file name escaping its directory, a
    /// duplicate column name, a zero-sized image, ...).
    #[error("invalid {what}: {reason}")]
    InvalidInput {
        /// The argument concerned.
        what: String,
        /// What was expected.
        reason: String,
    },
}

/// The cause of an I/O error once, without Rust's ` (os error N)` suffix.
pub fn io_cause(e: &std::io::Error) -> String {
    let s = e.to_string();
    match s.find(" (os error ") {
        Some(i) => s[..i].to_owned(),
        None => s,
    }
}

impl ReportError {
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            source,
        }
    }

    pub(crate) fn plot(what: &str, reason: impl std::fmt::Display) -> Self {
        Self::Plot {
            what: what.to_string(),
            reason: reason.to_string(),
        }
    }

    pub(crate) fn invalid(what: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::InvalidInput {
            what: what.into(),
            reason: reason.into(),
        }
    }
}
