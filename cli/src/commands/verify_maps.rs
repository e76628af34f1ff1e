//! `agon verify --heatmaps DIR`: one PNG per sampled property, its margin over the
//! configuration plane with the zero contour, written as one folder (the drawing is
//! [`agon_reports::margin_heat_map`], the one `agon report` uses too).

use std::path::Path;

use agon_reports::{Destination, ReportDir};
use agon_verify::PropertyReport;

/// Writes every report's margin map under `dir` (replaced whole, as `agon report`'s
/// folder is; `force` as its `--force`) and returns the files written.
///
/// # Errors
/// The destination's refusal, drawing and I/O failures.
pub fn write(dir: &Path, force: bool, reports: &[PropertyReport]) -> anyhow::Result<Vec<String>> {
    let dest = Destination::new(dir, force).map_err(|e| anyhow::anyhow!("--heatmaps {e}"))?;
    let out = ReportDir::create(&dest)?;
    let written = agon_reports::write_margin_maps(&out, "", reports)?
        .into_iter()
        .flatten()
        .collect();
    out.commit()?;
    Ok(written)
}
