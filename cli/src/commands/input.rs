//! Reading users' JSON input files: one place for the BOM, the error form
//! `FILE:LINE: key: what was expected`, and the line of a key.

use std::path::Path;

use serde::de::DeserializeOwned;

/// A JSON input file, read and kept as text so that later checks can name a key's line.
#[derive(Debug)]
pub struct JsonFile {
    /// The path as the user gave it (for messages).
    pub name: String,
    /// The text, without a UTF-8 byte-order mark.
    pub text: String,
}

impl JsonFile {
    /// Reads `path`; a leading UTF-8 BOM is dropped (editors on Windows write one).
    pub fn read(path: &Path) -> anyhow::Result<Self> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| anyhow::anyhow!("{name}: cannot read: {}", super::io_cause(&e)))?;
        let text = text.strip_prefix('\u{feff}').unwrap_or(&text).to_owned();
        Ok(Self { name, text })
    }

    /// Parses the whole file as `T`; a syntax or type error is `FILE:LINE: message`.
    pub fn parse<T: DeserializeOwned>(&self) -> anyhow::Result<T> {
        serde_json::from_str(&self.text).map_err(|e| {
            let msg = e.to_string();
            // serde_json appends " at line L column C"; the line goes in front instead.
            let msg = match msg.rfind(" at line ") {
                Some(i) => msg[..i].to_owned(),
                None => msg,
            };
            anyhow::anyhow!("{}:{}: {msg}", self.name, e.line())
        })
    }

    /// The 1-based line where `"key":` first appears (None if it does not).
    pub fn key_line(&self, key: &str) -> Option<usize> {
        self.key_line_nth(key, 0)
    }

    /// The 1-based line where `"key":` appears for the `n`-th time (0-based
    /// `n`; e.g. the key of the `n`-th element of an array of objects).
    pub fn key_line_nth(&self, key: &str, n: usize) -> Option<usize> {
        let quoted = format!("\"{key}\"");
        let mut from = 0;
        let mut seen = 0;
        while let Some(i) = self.text[from..].find(&quoted) {
            let at = from + i;
            let rest = self.text[at + quoted.len()..].trim_start();
            if rest.starts_with(':') {
                if seen == n {
                    return Some(self.text[..at].matches('\n').count() + 1);
                }
                seen += 1;
            }
            from = at + quoted.len();
        }
        None
    }

    /// `FILE:LINE: key: message` (or `FILE: key: message` when the key is not found).
    pub fn error(&self, key: &str, message: impl std::fmt::Display) -> anyhow::Error {
        self.error_nth(key, 0, key, message)
    }

    /// `FILE:LINE: label: message` with the line of the `n`-th `"key":` (see
    /// [`JsonFile::key_line_nth`]); `label` names it, e.g. `cases[3].q`.
    pub fn error_nth(
        &self,
        key: &str,
        n: usize,
        label: &str,
        message: impl std::fmt::Display,
    ) -> anyhow::Error {
        match self.key_line_nth(key, n) {
            Some(line) => anyhow::anyhow!("{}:{line}: {label}: {message}", self.name),
            None => anyhow::anyhow!("{}: {label}: {message}", self.name),
        }
    }
}
