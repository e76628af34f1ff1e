//! The registry of staging folders and temporary files that exist right now, and
//! their removal by a signal handler ([`abandon_staging`]).

use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

/// Staging folders and temporary files that exist right now. Every file-system step
/// of a staged write holds this lock, so [`abandon_staging`] never races a write.
static ACTIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

pub(super) fn active() -> MutexGuard<'static, Vec<PathBuf>> {
    ACTIVE
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

pub(super) fn unregister(list: &mut Vec<PathBuf>, path: &Path) {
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
