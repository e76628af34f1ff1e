//! A report folder being assembled in a staging folder and swapped in on commit.

use std::path::{Component, Path, PathBuf};

use super::destination::{Destination, RUN_INFO};
use super::names::{parent_of, remove_stale, sibling};
use super::registry::{active, unregister};
use crate::error::ReportError;

/// A report folder being assembled.
///
/// [`ReportDir::create`] makes a hidden staging folder beside the final one; all
/// files go there; [`ReportDir::commit`] writes the [`RUN_INFO`] marker and swaps the
/// staging folder in place of the final one. Dropping a `ReportDir` without committing
/// deletes the staging folder, so a failed run leaves the previous report untouched
/// and no partial output behind. Errors name the user's path, never the staging one.
///
/// # Examples
///
/// ```
/// use agon_reports::{Destination, ReportDir};
///
/// let out = std::env::temp_dir().join(format!("agon-doc-report-{}", std::process::id()));
/// let dir = ReportDir::create(&Destination::new(&out, false)?)?;
/// dir.write("summary.md", b"# Summary\n")?;
/// let final_path = dir.commit()?;
/// assert_eq!(std::fs::read_to_string(final_path.join("summary.md")).unwrap(), "# Summary\n");
/// assert!(final_path.join("run-info.json").exists());
/// // agon wrote it, so a later run may replace it without force:
/// assert!(Destination::new(&out, false).is_ok());
/// # std::fs::remove_dir_all(&out).unwrap();
/// # Ok::<(), agon_reports::ReportError>(())
/// ```
#[derive(Debug)]
pub struct ReportDir {
    dest: Destination,
    staging: PathBuf,
    committed: bool,
}

impl ReportDir {
    /// Starts a report that will replace `dest` on commit. The parent folder is
    /// created if missing; `dest` itself is not touched until commit. Stale staging
    /// folders of dead runs beside it are removed.
    ///
    /// # Errors
    ///
    /// [`ReportError::Io`] if the staging folder cannot be created;
    /// [`ReportError::OutputExists`] if `dest` changed into something agon must not
    /// replace since it was checked.
    pub fn create(dest: &Destination) -> Result<Self, ReportError> {
        dest.check()?;
        let final_path = dest.path();
        let parent = parent_of(final_path);
        std::fs::create_dir_all(parent).map_err(|e| ReportError::io(parent, e))?;
        remove_stale(final_path);
        let staging = sibling(final_path, "tmp", None)?;
        let mut guard = active();
        if staging.exists() {
            // Left by a crashed process that had our pid.
            std::fs::remove_dir_all(&staging).map_err(|e| ReportError::io(final_path, e))?;
        }
        std::fs::create_dir(&staging).map_err(|e| ReportError::io(final_path, e))?;
        guard.push(staging.clone());
        Ok(Self {
            dest: dest.clone(),
            staging,
            committed: false,
        })
    }

    /// The staging folder, where files are written until commit.
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// Where the report will be after commit.
    pub fn final_path(&self) -> &Path {
        self.dest.path()
    }

    /// The user's name for a path inside the staging folder (for messages).
    fn user_path(&self, p: &Path) -> PathBuf {
        match p.strip_prefix(&self.staging) {
            Ok(rel) => self.final_path().join(rel),
            Err(_) => p.to_path_buf(),
        }
    }

    /// `e` with every staging path replaced by the user's path.
    fn user_error(&self, e: ReportError) -> ReportError {
        let staging = self.staging.display().to_string();
        let fin = self.final_path().display().to_string();
        match e {
            ReportError::Io { path, source } => ReportError::Io {
                path: self.user_path(&path),
                source,
            },
            ReportError::Plot { what, reason } => ReportError::Plot {
                what: what.replace(&staging, &fin),
                reason: reason.replace(&staging, &fin),
            },
            other => other,
        }
    }

    /// The staging path of `name` (a relative path inside the report, subdirectories
    /// allowed), after checking that it stays inside the report.
    ///
    /// # Errors
    ///
    /// [`ReportError::InvalidInput`] if `name` is empty, absolute or contains `..`.
    pub fn file_path(&self, name: &str) -> Result<PathBuf, ReportError> {
        let rel = Path::new(name);
        let inside = !name.is_empty()
            && rel
                .components()
                .all(|c| matches!(c, Component::Normal(_) | Component::CurDir));
        if !inside {
            return Err(ReportError::invalid(
                "report file name",
                format!("expected a relative path inside the report, got {name:?}"),
            ));
        }
        Ok(self.staging.join(rel))
    }

    /// Writes `bytes` to `name` inside the report; returns the staging path.
    ///
    /// # Errors
    ///
    /// As [`ReportDir::file_path`]; [`ReportError::Io`] if writing fails.
    pub fn write(&self, name: &str, bytes: &[u8]) -> Result<PathBuf, ReportError> {
        self.write_png_with(name, |path| {
            std::fs::write(path, bytes).map_err(|e| ReportError::io(path, e))
        })
    }

    /// Lets `write` produce the file `name` inside the report (e.g.
    /// `|p| plot.write_png(p)`); returns the staging path.
    ///
    /// # Errors
    ///
    /// As [`ReportDir::file_path`], or whatever `write` returns.
    pub fn write_png_with<F>(&self, name: &str, write: F) -> Result<PathBuf, ReportError>
    where
        F: FnOnce(&Path) -> Result<(), ReportError>,
    {
        let path = self.file_path(name)?;
        let _guard = active();
        (|| {
            if let Some(dir) = path.parent() {
                std::fs::create_dir_all(dir).map_err(|e| ReportError::io(dir, e))?;
            }
            write(&path)
        })()
        .map_err(|e| self.user_error(e))?;
        Ok(path)
    }

    /// Puts the report in place: writes the [`RUN_INFO`] marker (unless the report
    /// wrote its own), checks the destination again, renames the old folder (if any)
    /// to a backup, the staging folder to the final path, and deletes the backup. If
    /// the second rename fails the backup is renamed back. No signal handler can
    /// interrupt the swap half-way ([`abandon_staging`](super::abandon_staging) waits for it). Returns the
    /// final path.
    ///
    /// Deleting the backup is best effort: if it fails, the new report is in place and
    /// a hidden `.{name}.old-*` folder is left beside it (removed by the next run).
    ///
    /// # Errors
    ///
    /// [`ReportError::Io`] if a rename fails; [`ReportError::OutputExists`] if the
    /// destination became something agon must not replace. The staging folder is then
    /// removed and the old report, if any, is where it was.
    pub fn commit(mut self) -> Result<PathBuf, ReportError> {
        let marker = self.staging.join(RUN_INFO);
        if !marker.exists() {
            let info = serde_json::json!({
                "tool": "agon",
                "version": env!("CARGO_PKG_VERSION"),
                "written_utc": utc_now(),
            });
            let text = format!("{info:#}\n");
            self.write(RUN_INFO, text.as_bytes())?;
        }
        let mut guard = active();
        self.dest.check()?;
        let final_path = self.final_path().to_path_buf();
        let backup = if std::fs::symlink_metadata(&final_path).is_ok() {
            let backup = sibling(&final_path, "old", None)?;
            std::fs::rename(&final_path, &backup).map_err(|e| ReportError::io(&final_path, e))?;
            Some(backup)
        } else {
            None
        };
        if let Err(e) = std::fs::rename(&self.staging, &final_path) {
            if let Some(backup) = &backup {
                let _ = std::fs::rename(backup, &final_path);
            }
            return Err(ReportError::io(&final_path, e));
        }
        self.committed = true;
        unregister(&mut guard, &self.staging);
        if let Some(backup) = backup {
            let _ = if backup.is_dir() {
                std::fs::remove_dir_all(&backup)
            } else {
                std::fs::remove_file(&backup)
            };
        }
        Ok(final_path)
    }
}

impl Drop for ReportDir {
    fn drop(&mut self) {
        if !self.committed {
            let mut guard = active();
            let _ = std::fs::remove_dir_all(&self.staging);
            unregister(&mut guard, &self.staging);
        }
    }
}

/// The current time (UTC) as `YYYY-MM-DDTHH:MM:SSZ`, as `run-info.json`'s
/// `written_utc` gives it (the Unix epoch if the clock is before it).
pub fn utc_now() -> String {
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    utc_timestamp(now)
}

/// Seconds since the Unix epoch as `YYYY-MM-DDTHH:MM:SSZ` (proleptic Gregorian, UTC;
/// H. Hinnant's `civil_from_days`).
pub(crate) fn utc_timestamp(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        (rem / 60) % 60,
        rem % 60
    )
}
