//! The one error type of `agon-design`: a design file (or model argument) that cannot be
//! used, with where in it and, when a library refused a value, that library's error.

use std::sync::Arc;

use agon_plant::PlantError;
use agon_synth::SynthError;
use thiserror::Error;

/// Where in a design file: the file, the line of the key (when known) and the dotted key.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The design file (or `<built-in>`, `--model`).
    pub file: String,
    /// 1-based line of the offending key, when known.
    pub line: Option<usize>,
    /// Dotted key path, e.g. `plant.mass`.
    pub key: String,
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(l) = self.line {
            write!(f, ":{l}")?;
        }
        write!(f, ": {}", self.key)
    }
}

/// A design file that could not be used: where, and why.
///
/// Each variant's message is complete on its own (`FILE:LINE: key: what is wrong`);
/// a library's refusal is also kept, typed, as the [`std::error::Error::source`].
#[derive(Debug, Clone, Error)]
#[non_exhaustive]
pub enum DesignError {
    /// The file could not be read.
    #[error("{at}: cannot read: {}", io_cause(source))]
    Read {
        /// The file (key `(file)`).
        at: Location,
        /// The I/O error.
        #[source]
        source: Arc<std::io::Error>,
    },
    /// TOML syntax, an unknown key or a value of the wrong type, as the parser said.
    #[error("{at}: {message}")]
    Toml {
        /// Where.
        at: Location,
        /// The parser's message.
        message: String,
    },
    /// A value this format does not accept (the message says what it expects).
    #[error("{at}: {message}")]
    Value {
        /// Where.
        at: Location,
        /// What is wrong and what was expected.
        message: String,
    },
    /// The plant model refused a value.
    #[error("{at}: {context}{}", without_key(&at.key, source))]
    Plant {
        /// Where.
        at: Location,
        /// What the value was used for, when it is not the key itself (or empty).
        context: String,
        /// The model's error.
        #[source]
        source: Box<PlantError>,
    },
    /// A synthesis routine refused a value (gains, bounds, the reference).
    #[error("{at}: {source}")]
    Synth {
        /// Where.
        at: Location,
        /// The routine's error.
        #[source]
        source: Box<SynthError>,
    },
    /// A URDF file: located in that file ([`PlantError::Urdf`]: file, line, element),
    /// then, when a design file named it, that file and key:
    /// `arm.urdf:17: joint "elbow" <limit>: ... (from d.toml:5 plant.urdf)`.
    #[error("{source}{}", from.as_ref().map(from_suffix).unwrap_or_default())]
    Urdf {
        /// The URDF error.
        #[source]
        source: Box<PlantError>,
        /// The design file's `urdf` key that named the file, if any.
        from: Option<Location>,
    },
}

impl DesignError {
    /// Where the error is, in the design file or in the URDF file it names.
    pub fn file(&self) -> &str {
        match self {
            Self::Urdf { source, .. } => match source.as_ref() {
                PlantError::Urdf { file, .. } => file,
                _ => "",
            },
            other => other.location().map_or("", |at| at.file.as_str()),
        }
    }

    /// 1-based line of the offending key or element, when known.
    pub fn line(&self) -> Option<usize> {
        match self {
            Self::Urdf { source, .. } => match source.as_ref() {
                PlantError::Urdf { line, .. } => *line,
                _ => None,
            },
            other => other.location().and_then(|at| at.line),
        }
    }

    /// The dotted key (or, for a URDF file, the element) the error is about.
    pub fn key(&self) -> &str {
        match self {
            Self::Urdf { source, .. } => match source.as_ref() {
                PlantError::Urdf { what, .. } => what,
                _ => "",
            },
            other => other.location().map_or("", |at| at.key.as_str()),
        }
    }

    /// The location in the design file (`None` for an error inside a URDF file).
    pub fn location(&self) -> Option<&Location> {
        match self {
            Self::Read { at, .. }
            | Self::Toml { at, .. }
            | Self::Value { at, .. }
            | Self::Plant { at, .. }
            | Self::Synth { at, .. } => Some(at),
            Self::Urdf { .. } => None,
        }
    }

    /// What is wrong, without the location.
    pub fn message(&self) -> String {
        let full = self.to_string();
        let prefix = match self.location() {
            Some(at) => at.to_string(),
            None => return full,
        };
        full.strip_prefix(&prefix)
            .and_then(|m| m.strip_prefix(": "))
            .map_or_else(|| full.clone(), str::to_owned)
    }

    /// A URDF error located in the URDF file itself ([`PlantError::Urdf`]: its file,
    /// element and line) as a design error; any other plant error is given back.
    ///
    /// # Errors
    /// The error itself when it carries no URDF location.
    pub(crate) fn at_urdf_line(e: PlantError, from: Option<Location>) -> Result<Self, PlantError> {
        match e {
            e @ PlantError::Urdf { .. } => Ok(Self::Urdf {
                source: Box::new(e),
                from,
            }),
            other => Err(other),
        }
    }
}

/// ` (from d.toml:5 plant.urdf)`: the design file and key that named a URDF file.
fn from_suffix(at: &Location) -> String {
    match at.line {
        Some(l) => format!(" (from {}:{l} {})", at.file, at.key),
        None => format!(" (from {} {})", at.file, at.key),
    }
}

/// A plant error's message without its leading argument name when that is the key's
/// last part: the location names it already (`plant.pretension: tensions ...`, not
/// `plant.pretension: pretension: tensions ...`).
fn without_key(key: &str, e: &PlantError) -> String {
    let msg = e.to_string();
    let last = key.rsplit('.').next().unwrap_or(key);
    msg.strip_prefix(&format!("{last}: "))
        .map_or_else(|| msg.clone(), str::to_owned)
}

/// The cause of an I/O error once, without Rust's ` (os error N)` suffix.
pub(crate) fn io_cause(e: &std::io::Error) -> String {
    let s = e.to_string();
    match s.find(" (os error") {
        Some(i) => s[..i].to_string(),
        None => s,
    }
}
