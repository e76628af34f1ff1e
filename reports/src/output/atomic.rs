//! Writing one file atomically: a temporary file beside it, flushed and renamed over it.

use std::path::Path;

use super::names::{remove_stale, sibling};
use super::registry::{active, unregister};
use crate::error::ReportError;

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
