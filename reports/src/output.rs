//! Atomic, non-destructive output: single files and whole report folders.
//!
//! A report is either there completely, as written by one run, or not changed at all:
//! files are written to a temporary name in the destination directory and renamed
//! into place, and a report folder is assembled in a staging folder beside the
//! final one and swapped in by [`ReportDir::commit`].
//!
//! agon replaces only what it wrote itself. Every folder it commits holds a
//! [`RUN_INFO`] marker; a [`Destination`] refuses, before any work is done and again at
//! the swap, a file, a device, a link, or a folder without the marker (a non-empty one,
//! unless `force` is given). Staging folders are registered while they exist, so a
//! signal handler can remove them ([`abandon_staging`]), and a new run removes the
//! stale staging folders of runs that died (SIGKILL, power loss).

use std::path::{Component, Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard};

use crate::error::ReportError;

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// Staging folders and temporary files that exist right now. Every file-system step
/// of a staged write holds this lock, so [`abandon_staging`] never races a write.
static ACTIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// The marker file agon writes into every report folder it commits: JSON with
/// `"tool": "agon"`, the version and the time of writing (UTC). A folder that holds it
/// may be replaced by a later run.
pub const RUN_INFO: &str = "run-info.json";

fn active() -> MutexGuard<'static, Vec<PathBuf>> {
    ACTIVE
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

fn unregister(list: &mut Vec<PathBuf>, path: &Path) {
    list.retain(|p| p != path);
}

/// Removes every staging folder and temporary file of this process, for a signal
/// handler that is about to exit (SIGINT, SIGTERM, SIGHUP).
///
/// Afterwards every staged write of this process blocks forever: call it only right
/// before `std::process::exit`.
pub fn abandon_staging() {
    let guard = active();
    for p in guard.iter() {
        let _ = if p.is_dir() {
            std::fs::remove_dir_all(p)
        } else {
            std::fs::remove_file(p)
        };
    }
    // Keep the lock: no write of the main thread may recreate what was just removed.
    std::mem::forget(guard);
}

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

/// Whether process `pid` is alive. `None` where the platform gives no cheap answer
/// (no `/proc`): then nothing is treated as stale.
fn alive(pid: u32) -> Option<bool> {
    let proc = Path::new("/proc");
    if !proc.join("self").exists() {
        return None;
    }
    Some(proc.join(pid.to_string()).exists())
}

/// Removes the hidden staging folders and temporary files beside `path` that runs
/// which died left behind: `.{name}.tmp-{pid}-{n}*` and `.{name}.old-{pid}-{n}*`
/// whose `pid` is no longer alive. Best effort: errors are ignored.
fn remove_stale(path: &Path) {
    let Some(name) = path.file_name() else { return };
    let name = name.to_string_lossy();
    let Ok(entries) = std::fs::read_dir(parent_of(path)) else {
        return;
    };
    let me = std::process::id();
    for entry in entries.flatten() {
        let file = entry.file_name();
        let file = file.to_string_lossy();
        let Some(rest) = file
            .strip_prefix('.')
            .and_then(|f| f.strip_prefix(name.as_ref()))
            .and_then(|f| f.strip_prefix(".tmp-").or_else(|| f.strip_prefix(".old-")))
        else {
            continue;
        };
        let Some((pid, counter)) = rest.split_once('-') else {
            continue;
        };
        let counter = counter.split('.').next().unwrap_or("");
        let (Ok(pid), true) = (
            pid.parse::<u32>(),
            !counter.is_empty() && counter.bytes().all(|b| b.is_ascii_digit()),
        ) else {
            continue;
        };
        if pid == me || alive(pid) != Some(false) {
            continue;
        }
        let p = entry.path();
        let _ = match entry.file_type() {
            Ok(t) if t.is_dir() => std::fs::remove_dir_all(&p),
            Ok(_) => std::fs::remove_file(&p),
            Err(_) => continue,
        };
    }
}

/// Where a report folder goes, checked so that nothing but a folder agon wrote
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

    fn check(&self) -> Result<(), ReportError> {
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
fn is_agon_folder(dir: &Path) -> bool {
    let Ok(text) = std::fs::read_to_string(dir.join(RUN_INFO)) else {
        return false;
    };
    serde_json::from_str::<serde_json::Value>(&text)
        .ok()
        .is_some_and(|v| v.get("tool").and_then(|t| t.as_str()) == Some("agon"))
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

/// Writes `bytes` to `path` atomically: into a temporary file in the same directory,
/// flushed to disk, then renamed over `path`. Readers see the old content or the new
/// one, never a part. Errors name `path`, never the temporary name.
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
    remove_stale(path);
    let tmp = sibling(path, "tmp", None)?;
    let mut guard = active();
    guard.push(tmp.clone());
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        drop(f);
        std::fs::rename(&tmp, path)
    })()
    .map_err(|e| ReportError::io(path, e));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    unregister(&mut guard, &tmp);
    result
}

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
    /// interrupt the swap half-way ([`abandon_staging`] waits for it). Returns the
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
            let now = std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_secs());
            let info = serde_json::json!({
                "tool": "agon",
                "version": env!("CARGO_PKG_VERSION"),
                "written_utc": utc_timestamp(now),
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

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("agon-output-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_file_is_never_replaced_even_with_force() {
        let d = scratch("file");
        let f = d.join("notes.txt");
        std::fs::write(&f, b"x").unwrap();
        for force in [false, true] {
            let e = Destination::new(&f, force).unwrap_err();
            assert!(e.to_string().contains("is a file"), "{e}");
        }
        assert_eq!(std::fs::read(&f).unwrap(), b"x");
    }

    #[test]
    fn a_device_is_never_replaced() {
        let e = Destination::new("/dev/null", true).unwrap_err();
        assert!(e.to_string().contains("not a folder"), "{e}");
    }

    #[test]
    fn a_foreign_folder_needs_force_and_an_agon_folder_does_not() {
        let d = scratch("foreign");
        let thesis = d.join("thesis");
        std::fs::create_dir_all(&thesis).unwrap();
        std::fs::write(thesis.join("ch1.tex"), b"x").unwrap();
        let e = Destination::new(&thesis, false).unwrap_err();
        assert!(e.to_string().contains("--force"), "{e}");
        assert!(thesis.join("ch1.tex").exists());
        // Forced: replaced whole, and now carries the marker.
        let dir = ReportDir::create(&Destination::new(&thesis, true).unwrap()).unwrap();
        dir.write("a.txt", b"a").unwrap();
        dir.commit().unwrap();
        assert!(!thesis.join("ch1.tex").exists());
        assert!(is_agon_folder(&thesis));
        assert!(Destination::new(&thesis, false).is_ok());
    }

    #[test]
    fn an_empty_folder_may_be_used() {
        let d = scratch("empty");
        let e = d.join("out");
        std::fs::create_dir_all(&e).unwrap();
        assert!(Destination::new(&e, false).is_ok());
    }

    #[test]
    fn a_path_that_became_a_file_is_refused_at_commit() {
        let d = scratch("race");
        let out = d.join("r");
        let dir = ReportDir::create(&Destination::new(&out, false).unwrap()).unwrap();
        std::fs::write(&out, b"precious").unwrap();
        assert!(dir.commit().is_err());
        assert_eq!(std::fs::read(&out).unwrap(), b"precious");
        let left: Vec<_> = std::fs::read_dir(&d).unwrap().flatten().collect();
        assert_eq!(left.len(), 1, "staging folder removed");
    }

    #[test]
    fn stale_staging_of_dead_runs_is_removed() {
        let d = scratch("stale");
        let out = d.join("r");
        // pid 0 is never a user process; u32::MAX - 1 is above Linux's pid_max.
        let dead = d.join(format!(".r.tmp-{}-0", u32::MAX - 1));
        std::fs::create_dir_all(dead.join("sub")).unwrap();
        let dead_old = d.join(format!(".r.old-{}-3", u32::MAX - 1));
        std::fs::create_dir_all(&dead_old).unwrap();
        let foreign = d.join(".r.tmp-notes");
        std::fs::write(&foreign, b"x").unwrap();
        let dir = ReportDir::create(&Destination::new(&out, false).unwrap()).unwrap();
        dir.commit().unwrap();
        if alive(1) == Some(true) {
            assert!(!dead.exists());
            assert!(!dead_old.exists());
        }
        assert!(foreign.exists(), "a name agon did not make is left alone");
    }

    #[test]
    fn errors_name_the_users_path_once() {
        let d = scratch("names");
        let out = d.join("r");
        let dir = ReportDir::create(&Destination::new(&out, false).unwrap()).unwrap();
        let e = dir
            .write_png_with("x.png", |p| {
                Err(ReportError::io(p, std::io::Error::from_raw_os_error(1)))
            })
            .unwrap_err();
        let text = e.to_string();
        assert!(
            text.contains(&out.join("x.png").display().to_string()),
            "{text}"
        );
        assert!(!text.contains(".tmp-"), "{text}");
        assert!(!text.contains("os error"), "{text}");
    }

    #[test]
    fn abandoning_removes_registered_staging() {
        // Only the registry is exercised here: abandon_staging keeps the lock and
        // would block every later test in this process.
        let d = scratch("abandon");
        let out = d.join("r");
        let dir = ReportDir::create(&Destination::new(&out, false).unwrap()).unwrap();
        assert!(active().contains(&dir.path().to_path_buf()));
        let staging = dir.path().to_path_buf();
        drop(dir);
        assert!(!active().contains(&staging));
        assert!(!staging.exists());
    }

    #[test]
    fn timestamps_are_utc_civil_dates() {
        // 2026-12-16T15:08:39Z is 1797433719 s after the epoch (`date -u -d @1797433719`).
        assert_eq!(utc_timestamp(0), "1970-01-01T00:00:00Z");
        assert_eq!(utc_timestamp(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(utc_timestamp(1_797_433_719), "2026-12-16T15:08:39Z");
    }
}
