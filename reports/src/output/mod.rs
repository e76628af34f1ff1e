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
//! stale staging folders of runs that died (SIGKILL, power loss).//!
//! - `destination.rs`: [`Destination`] and the [`RUN_INFO`] marker;
//! - `report_dir.rs`: [`ReportDir`], staging and the swap;
//! - `atomic.rs`: [`write_atomic`] for a single file;
//! - `names.rs`: the hidden sibling names and the removal of stale ones;
//! - `registry.rs`: what exists right now, for [`abandon_staging`].

mod atomic;
mod destination;
mod names;
mod registry;
mod report_dir;
#[cfg(test)]
mod tests;

pub use atomic::write_atomic;
pub use destination::{Destination, RUN_INFO};
pub(crate) use names::temp_sibling;
pub use registry::abandon_staging;
pub use report_dir::{utc_now, ReportDir};
