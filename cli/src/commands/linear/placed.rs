//! Errors of the linear solvers placed at the line of the key they are about
//! (`FILE:LINE: key: message`), and the checks of which keys a solver needs or forbids.

use faer::Mat;

use super::problem::KEYS;
use crate::commands::input::JsonFile;

/// `FILE:LINE: label: message`, the line being that of `key`.
pub(super) fn error_at(
    input: &JsonFile,
    key: &str,
    label: &str,
    message: impl std::fmt::Display,
) -> anyhow::Error {
    match input.key_line(key) {
        Some(line) => anyhow::anyhow!("{}:{line}: {label}: {message}", input.name),
        None => anyhow::anyhow!("{}: {label}: {message}", input.name),
    }
}

/// A library error, placed at the line of the key it names (its first word, e.g. `Q`
/// of "Q: must be ..."), or at `fallback`'s line.
pub(super) fn synth_error(
    input: &JsonFile,
    fallback: &str,
    e: &agon_synth::SynthError,
) -> anyhow::Error {
    let msg = e.to_string();
    let word: String = msg
        .chars()
        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
        .collect();
    let key = if KEYS.contains(&word.as_str()) && input.key_line(&word).is_some() {
        word
    } else {
        fallback.to_string()
    };
    match input.key_line(&key) {
        Some(line) => anyhow::anyhow!("{}:{line}: {msg}", input.name),
        None => anyhow::anyhow!("{}: {msg}", input.name),
    }
}

pub(super) fn need<'a>(
    input: &JsonFile,
    key: &str,
    what: &str,
    m: &'a Option<Mat<f64>>,
) -> anyhow::Result<&'a Mat<f64>> {
    m.as_ref().ok_or_else(|| {
        anyhow::anyhow!(
            "{}: key \"{key}\" missing: expected {what} as a row-major nested array",
            input.name
        )
    })
}

pub(super) fn forbid(input: &JsonFile, solver: &str, keys: &[(&str, bool)]) -> anyhow::Result<()> {
    for (k, present) in keys {
        if *present {
            return Err(input.error(k, format!("not used by {solver}: remove it")));
        }
    }
    Ok(())
}

/// A library error about the cross term named `lib` ("S"), reported under the user's
/// key `user` ("S" or "N").
pub(super) fn cross_named(
    input: &JsonFile,
    user: &str,
    lib: &str,
    e: &agon_synth::SynthError,
) -> anyhow::Error {
    let msg = e.to_string();
    match msg.strip_prefix(&format!("{lib}:")) {
        Some(rest) if user != lib => match input.key_line(user) {
            Some(line) => anyhow::anyhow!("{}:{line}: {user}:{rest}", input.name),
            None => anyhow::anyhow!("{}: {user}:{rest}", input.name),
        },
        _ => synth_error(input, "A", e),
    }
}
