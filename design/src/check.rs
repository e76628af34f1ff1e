//! Checking a design file's values: the context that places an error at its key's
//! line, TOML syntax errors, and the checks every table shares (lengths, finite,
//! positive).

use agon_plant::error::Num;
use agon_plant::PlantError;
use agon_synth::SynthError;

use crate::error::{DesignError, Location};
use crate::spans::{line_of, KeyIndex};

/// A TOML syntax or type error as a [`DesignError`]. Type errors are placed at the
/// innermost key whose value holds the error's position. A syntax error is placed
/// at the parser's position, except for an array that is never closed, which the
/// parser notices only at the next key: that is blamed on the line where the
/// array opened.
pub(crate) fn toml_error(
    text: &str,
    file: &str,
    keys: &KeyIndex,
    e: &toml::de::Error,
) -> DesignError {
    let start = e.span().map(|s| s.start);
    if let Some((key, line)) = start.and_then(|at| keys.key_at(at)) {
        return DesignError::Toml {
            at: Location {
                file: file.to_string(),
                line: Some(line),
                key: key.to_string(),
            },
            message: e.message().trim().to_string(),
        };
    }
    if let Some((line, key)) = start.and_then(|at| unclosed_array(text, at)) {
        return DesignError::Toml {
            at: Location {
                file: file.to_string(),
                line: Some(line),
                key,
            },
            message: "array opened here is not closed: expected `]`".into(),
        };
    }
    DesignError::Toml {
        at: Location {
            file: file.to_string(),
            line: start.map(|s| line_of(text, s)),
            key: key_at(text, start),
        },
        message: e.message().trim().to_string(),
    }
}

/// If a `key = [` before byte `at` opens an array that no `]` closes before `at`,
/// its line and dotted key.
pub(crate) fn unclosed_array(text: &str, at: usize) -> Option<(usize, String)> {
    let before = &text[..at.min(text.len())];
    let mut depth = 0i32;
    let mut opened: Option<usize> = None;
    let mut in_str = false;
    let mut in_comment = false;
    let mut line_start = true;
    let bytes = before.as_bytes();
    for (i, &c) in bytes.iter().enumerate() {
        if in_comment {
            if c == b'\n' {
                in_comment = false;
                line_start = true;
            }
            continue;
        }
        if in_str {
            if c == b'"' {
                in_str = false;
            }
            continue;
        }
        match c {
            b'#' => in_comment = true,
            b'"' => in_str = true,
            // A table header at the start of a line is not an array.
            b'[' if line_start && depth == 0 => {}
            b'[' => {
                if depth == 0 {
                    opened = Some(i);
                }
                depth += 1;
            }
            b']' if depth > 0 => depth -= 1,
            _ => {}
        }
        if c == b'\n' {
            line_start = true;
        } else if !c.is_ascii_whitespace() {
            line_start = false;
        }
    }
    let o = opened.filter(|_| depth > 0)?;
    Some((line_of(text, o), key_at(text, Some(o))))
}

pub(crate) struct Ctx<'a> {
    pub(crate) file: &'a str,
    pub(crate) keys: KeyIndex,
}

impl Ctx<'_> {
    /// Where `table.key` is: at the key's own line when it is written, else at the
    /// nearest written enclosing key or table.
    pub(crate) fn at(&self, table: &str, key: &str) -> Location {
        let path = if table.is_empty() {
            key.to_string()
        } else {
            format!("{table}.{key}")
        };
        Location {
            file: self.file.to_string(),
            line: self.line_near(&path),
            key: path,
        }
    }

    /// A value at `table.key` this format does not accept.
    pub(crate) fn err(&self, table: &str, key: &str, message: impl Into<String>) -> DesignError {
        DesignError::Value {
            at: self.at(table, key),
            message: message.into(),
        }
    }

    /// The plant model refused the value at `table.key`.
    pub(crate) fn plant_at(&self, table: &str, key: &str, source: PlantError) -> DesignError {
        self.plant_ctx(table, key, "", source)
    }

    /// The plant model refused the value at `table.key`, used as `context` says.
    pub(crate) fn plant_ctx(
        &self,
        table: &str,
        key: &str,
        context: &str,
        source: PlantError,
    ) -> DesignError {
        DesignError::Plant {
            at: self.at(table, key),
            context: context.to_string(),
            source: Box::new(source),
        }
    }

    /// A synthesis routine refused the value at `table.key`.
    pub(crate) fn synth_at(
        &self,
        table: &str,
        key: &str,
        source: impl Into<SynthError>,
    ) -> DesignError {
        DesignError::Synth {
            at: self.at(table, key),
            source: Box::new(source.into()),
        }
    }

    pub(crate) fn line_near(&self, path: &str) -> Option<usize> {
        let mut p = path;
        loop {
            if let Some(l) = self.keys.line(p) {
                return Some(l);
            }
            let cut = p.rfind(['.', '['])?;
            p = &p[..cut];
        }
    }

    pub(crate) fn plant_err(&self, key: &str, e: PlantError) -> DesignError {
        self.plant_at("plant", key, e)
    }

    /// Refuses each of `keys` that is present in `table`: `why` says for what it is.
    pub(crate) fn refuse(
        &self,
        table: &str,
        keys: &[(&str, bool)],
        why: &str,
    ) -> Result<(), DesignError> {
        match keys.iter().find(|(_, present)| *present) {
            Some((k, _)) => Err(self.err(table, k, format!("does not apply here: {why}"))),
            None => Ok(()),
        }
    }
}

/// The dotted key at a byte offset, from the table header above it and the key on
/// its line (for text the TOML parser rejected, so no key index exists).
pub(crate) fn key_at(text: &str, byte: Option<usize>) -> String {
    let Some(byte) = byte else {
        return "(file)".into();
    };
    let line_no = line_of(text, byte);
    let mut table = String::new();
    let mut key = String::new();
    for (i, line) in text.lines().enumerate() {
        let t = line.trim();
        if t.starts_with('[') && i < line_no && !t.contains('=') {
            table = t.trim_matches(|c| c == '[' || c == ']').trim().to_string();
        }
        if i + 1 == line_no {
            if let Some((k, _)) = t.split_once('=') {
                key = k.trim().to_string();
            }
            break;
        }
    }
    match (table.is_empty(), key.is_empty()) {
        (true, true) => "(file)".into(),
        (true, false) => key,
        (false, true) => table,
        (false, false) => format!("{table}.{key}"),
    }
}

pub(crate) fn checked_vec(
    ctx: &Ctx<'_>,
    table: &str,
    key: &str,
    v: &[f64],
    n: usize,
) -> Result<Vec<f64>, DesignError> {
    if v.len() != n {
        return Err(ctx.err(table, key, format!("expected {n} numbers, got {}", v.len())));
    }
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(ctx.err(
            table,
            key,
            format!("expected finite numbers, got {}", Num(*x)),
        ));
    }
    Ok(v.to_vec())
}

/// As [`checked_vec`], as a fixed-size array.
pub(crate) fn checked_arr<const N: usize>(
    ctx: &Ctx<'_>,
    table: &str,
    key: &str,
    v: &[f64],
) -> Result<[f64; N], DesignError> {
    let v = checked_vec(ctx, table, key, v, N)?;
    let mut out = [0.0; N];
    out.copy_from_slice(&v);
    Ok(out)
}

/// An optional fixed-size array, `default` when absent.
pub(crate) fn opt_arr<const N: usize>(
    ctx: &Ctx<'_>,
    table: &str,
    key: &str,
    v: Option<&Vec<f64>>,
    default: [f64; N],
) -> Result<[f64; N], DesignError> {
    match v {
        Some(v) => checked_arr(ctx, table, key, v),
        None => Ok(default),
    }
}

pub(crate) fn finite(ctx: &Ctx<'_>, table: &str, key: &str, v: f64) -> Result<f64, DesignError> {
    if !v.is_finite() {
        return Err(ctx.err(
            table,
            key,
            format!("expected a finite number, got {}", Num(v)),
        ));
    }
    Ok(v)
}

pub(crate) fn positive(ctx: &Ctx<'_>, table: &str, key: &str, v: f64) -> Result<f64, DesignError> {
    if !v.is_finite() || v <= 0.0 {
        return Err(ctx.err(
            table,
            key,
            format!("expected a finite number > 0, got {}", Num(v)),
        ));
    }
    Ok(v)
}
