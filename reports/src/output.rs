//! Atomic output: single files and whole report directories.
//!
//! A report is either there completely, as written by one run, or not changed at all:
//! files are written to a temporary name in the destination directory and renamed
//! into place, and a report directory is assembled in a staging directory beside the
//! final one and swapped in by [`ReportDir::commit`].

use std::path::{Component, Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::ReportError;

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// A fresh hidden name beside `path`: `.{file name}.{tag}-{pid}-{n}[.{ext}]`.
fn sibling(path: &Path, tag: &str, ext: Option<&str>) -> Result<PathBuf, ReportError> {
    let name = path.file_name().ok_or_else(|| {
        ReportError::invalid(
            "output path",
            format!("{} has no file name", path.display()),
        )
    })?;
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let mut tmp = format!(
        ".{}.{tag}-{}-{n}",
        name.to_string_lossy(),
        std::process::id()
    );
    if let Some(ext) = ext {
        tmp.push('.');
        tmp.push_str(ext);
    }
    Ok(parent_of(path).join(tmp))
}

/// The directory containing `path` (`.` for a bare file name).
fn parent_of(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// A temporary file name in the same directory as `path`, ending in `.{ext}`.
pub(crate) fn temp_sibling(path: &Path, ext: &str) -> Result<PathBuf, ReportError> {
    sibling(path, "tmp", Some(ext))
}

/// Writes `bytes` to `path` atomically: into a temporary file in the same directory,
/// flushed to disk, then renamed over `path`. Readers see the old content or the new
/// one, never a part.
///
/// # Errors
///
/// [`ReportError::Io`] if the directory is missing or not writable;
/// [`ReportError::InvalidInput`] if `path` has no file name.
///
/// # Examples
///
/// ```
/// let dir = std::env::temp_dir().join(format!("agon-doc-atomic-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// agon_reports::write_atomic(dir.join("a.txt"), b"hello")?;
/// assert_eq!(std::fs::read(dir.join("a.txt")).unwrap(), b"hello");
/// # std::fs::remove_dir_all(&dir).unwrap();
/// # Ok::<(), agon_reports::ReportError>(())
/// ```
pub fn write_atomic(path: impl AsRef<Path>, bytes: &[u8]) -> Result<(), ReportError> {
    use std::io::Write;
    let path = path.as_ref();
    let tmp = sibling(path, "tmp", None)?;
    let result = (|| {
        let mut f = std::fs::File::create(&tmp).map_err(|e| ReportError::io(&tmp, e))?;
        f.write_all(bytes).map_err(|e| ReportError::io(&tmp, e))?;
        f.sync_all().map_err(|e| ReportError::io(&tmp, e))?;
        drop(f);
        std::fs::rename(&tmp, path).map_err(|e| ReportError::io(path, e))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// A report directory being assembled.
///
/// [`ReportDir::create`] makes a hidden staging directory beside the final one; all
/// files go there; [`ReportDir::commit`] swaps it in place of the final directory.
/// Dropping a `ReportDir` without committing deletes the staging directory, so a
/// failed run leaves the previous report untouched and no partial output behind.
///
/// # Examples
///
/// ```
/// use agon_reports::ReportDir;
///
/// let out = std::env::temp_dir().join(format!("agon-doc-report-{}", std::process::id()));
/// let dir = ReportDir::create(&out)?;
/// dir.write("summary.md", b"# Summary\n")?;
/// let final_path = dir.commit()?;
/// assert_eq!(std::fs::read_to_string(final_path.join("summary.md")).unwrap(), "# Summary\n");
/// # std::fs::remove_dir_all(&out).unwrap();
/// # Ok::<(), agon_reports::ReportError>(())
/// ```
#[derive(Debug)]
pub struct ReportDir {
    final_path: PathBuf,
    staging: PathBuf,
    committed: bool,
}

impl ReportDir {
    /// Starts a report that will replace `final_path` on commit. The parent directory
    /// is created if missing; `final_path` itself is not touched until commit.
    ///
    /// # Errors
    ///
    /// [`ReportError::Io`] if the staging directory cannot be created;
    /// [`ReportError::InvalidInput`] if `final_path` has no file name.
    pub fn create(final_path: impl AsRef<Path>) -> Result<Self, ReportError> {
        let final_path = final_path.as_ref().to_path_buf();
        let parent = parent_of(&final_path);
        std::fs::create_dir_all(parent).map_err(|e| ReportError::io(parent, e))?;
        let staging = sibling(&final_path, "tmp", None)?;
        if staging.exists() {
            // Left by a crashed process that had our pid.
            std::fs::remove_dir_all(&staging).map_err(|e| ReportError::io(&staging, e))?;
        }
        std::fs::create_dir(&staging).map_err(|e| ReportError::io(&staging, e))?;
        Ok(Self {
            final_path,
            staging,
            committed: false,
        })
    }

    /// The staging directory, where files are written until commit.
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// Where the report will be after commit.
    pub fn final_path(&self) -> &Path {
        &self.final_path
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
        let path = self.prepare(name)?;
        std::fs::write(&path, bytes).map_err(|e| ReportError::io(&path, e))?;
        Ok(path)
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
        let path = self.prepare(name)?;
        write(&path)?;
        Ok(path)
    }

    fn prepare(&self, name: &str) -> Result<PathBuf, ReportError> {
        let path = self.file_path(name)?;
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|e| ReportError::io(dir, e))?;
        }
        Ok(path)
    }

    /// Puts the report in place: the old final directory (if any) is renamed to a
    /// backup, the staging directory renamed to the final path, and the backup
    /// deleted. If the second rename fails the backup is renamed back. Returns the
    /// final path.
    ///
    /// Deleting the backup is best effort: if it fails, the new report is in place and
    /// a hidden `.{name}.old-*` directory is left beside it.
    ///
    /// # Errors
    ///
    /// [`ReportError::Io`] if a rename fails; the staging directory is then removed
    /// and the old report, if any, is where it was.
    pub fn commit(mut self) -> Result<PathBuf, ReportError> {
        let backup = if std::fs::symlink_metadata(&self.final_path).is_ok() {
            let backup = sibling(&self.final_path, "old", None)?;
            std::fs::rename(&self.final_path, &backup)
                .map_err(|e| ReportError::io(&self.final_path, e))?;
            Some(backup)
        } else {
            None
        };
        if let Err(e) = std::fs::rename(&self.staging, &self.final_path) {
            if let Some(backup) = &backup {
                let _ = std::fs::rename(backup, &self.final_path);
            }
            return Err(ReportError::io(&self.final_path, e));
        }
        self.committed = true;
        if let Some(backup) = backup {
            let _ = if backup.is_dir() {
                std::fs::remove_dir_all(&backup)
            } else {
                std::fs::remove_file(&backup)
            };
        }
        Ok(self.final_path.clone())
    }
}

impl Drop for ReportDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}
