//! Hidden names beside a destination (`.{name}.tmp-{pid}-{n}`), and the removal of
//! those that runs which died left behind.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::ReportError;

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// A fresh hidden name beside `path`: `.{file name}.{tag}-{pid}-{n}[.{ext}]`.
pub(super) fn sibling(path: &Path, tag: &str, ext: Option<&str>) -> Result<PathBuf, ReportError> {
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
pub(super) fn parent_of(path: &Path) -> &Path {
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
pub(super) fn alive(pid: u32) -> Option<bool> {
    let proc = Path::new("/proc");
    if !proc.join("self").exists() {
        return None;
    }
    Some(proc.join(pid.to_string()).exists())
}

/// Removes the hidden staging folders and temporary files beside `path` that runs
/// which died left behind: `.{name}.tmp-{pid}-{n}*` and `.{name}.old-{pid}-{n}*`
/// whose `pid` is no longer alive. Best effort: errors are ignored.
pub(super) fn remove_stale(path: &Path) {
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
