//! Where a report folder goes: the checks that nothing but a folder agon wrote itself
//! is ever replaced, and the [`RUN_INFO`] marker that tells agon's folders apart.

use std::path::{Component, Path, PathBuf};

use crate::error::ReportError;

/// The marker file agon writes into every report folder it commits: JSON with
/// `"tool": "agon"`, the version and the time of writing (UTC). A folder that holds it
/// may be replaced by a later run.
pub const RUN_INFO: &str = "run-info.json";

/// itself is ever replaced.
///
/// The path may be absent, an empty folder, or a folder holding agon's [`RUN_INFO`]
/// marker. A non-empty folder without the marker is replaced only with `force`; a
/// file, a device, a pipe, a socket or a symbolic link is never replaced.
///
/// # Examples
///
/// ```
/// use agon_reports::Destination;
///
/// let dir = std::env::temp_dir().join(format!("agon-doc-dest-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// std::fs::write(dir.join("notes.txt"), b"x").unwrap();
/// assert!(Destination::new(dir.join("notes.txt"), true).is_err()); // a file: never
/// assert!(Destination::new(&dir, false).is_err()); // not agon's folder
/// assert!(Destination::new(&dir, true).is_ok()); // unless forced
/// assert!(Destination::new(dir.join("new"), false).is_ok());
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Destination {
    path: PathBuf,
    force: bool,
}

impl Destination {
    /// Checks `path` now (so a refused path costs no work) and again at commit.
    ///
    /// # Errors
    ///
    /// [`ReportError::OutputExists`] for a path that must not be replaced;
    /// [`ReportError::InvalidInput`] for a path with no folder name (`.`, `/`);
    /// [`ReportError::Io`] if the path cannot be inspected.
    pub fn new(path: impl Into<PathBuf>, force: bool) -> Result<Self, ReportError> {
        let d = Self {
            path: path.into(),
            force,
        };
        d.check()?;
        Ok(d)
    }

    /// The folder's path as the user gave it.
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn refuse(&self, reason: &str) -> ReportError {
        ReportError::OutputExists {
            path: self.path.clone(),
            reason: reason.to_owned(),
        }
    }

    pub(super) fn check(&self) -> Result<(), ReportError> {
        let named = matches!(
            self.path.components().next_back(),
            Some(Component::Normal(_))
        );
        if !named {
            return Err(ReportError::invalid(
                "output path",
                format!(
                    "{} is not a folder name agon can write (expected e.g. agon-report)",
                    self.path.display()
                ),
            ));
        }
        let meta = match std::fs::symlink_metadata(&self.path) {
            Ok(m) => m,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
            Err(e) => return Err(ReportError::io(&self.path, e)),
        };
        let t = meta.file_type();
        if t.is_symlink() {
            return Err(self.refuse(
                "is a symbolic link; agon does not replace links (give another output folder)",
            ));
        }
        if t.is_file() {
            return Err(self.refuse(
                "is a file; agon never replaces a file with a report folder (give another output folder)",
            ));
        }
        if !t.is_dir() {
            return Err(self.refuse(
                "is not a folder (a device, pipe or socket); agon never replaces it (give another output folder)",
            ));
        }
        if is_agon_folder(&self.path) || self.force {
            return Ok(());
        }
        let empty = std::fs::read_dir(&self.path)
            .map_err(|e| ReportError::io(&self.path, e))?
            .next()
            .is_none();
        if empty {
            return Ok(());
        }
        Err(self.refuse(&format!(
            "is a folder that agon did not write (it has no {RUN_INFO}); agon will not replace it: pass --force to replace it, or give another output folder"
        )))
    }
}

/// Whether `dir` holds agon's [`RUN_INFO`] marker.
pub(super) fn is_agon_folder(dir: &Path) -> bool {
    let Ok(text) = std::fs::read_to_string(dir.join(RUN_INFO)) else {
        return false;
    };
    serde_json::from_str::<serde_json::Value>(&text)
        .ok()
        .is_some_and(|v| v.get("tool").and_then(|t| t.as_str()) == Some("agon"))
}
