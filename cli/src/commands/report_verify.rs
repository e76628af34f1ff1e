//! `agon report`'s verification stage: what `agon verify DESIGN` runs (the design's
//! `[verify]` options, no flag), with margin maps on a grid coarser than
//! `agon verify --heatmaps`'s so that the whole report stays fast.

use anyhow::Context;

use agon_reports::{ReportDir, Section};

/// The report's margin-map grid (`agon verify --heatmaps`: 61 x 61).
pub const REPORT_MAP_GRID: (usize, usize) = (31, 31);
/// Draws of the other coordinates per grid cell of the report's maps (`agon verify
/// --heatmaps`: [`agon_verify::MAP_INNER_DRAWS`]).
pub const REPORT_MAP_INNER: u64 = 16;

/// The design's properties as `agon verify` checks them (the verdicts do not depend
/// on the maps, which are computed after each verdict), as the report's section.
///
/// # Errors
/// A property that does not apply to the plan, a region the plant rejects, the runs'
/// errors; drawing and I/O failures.
pub fn stage(
    dir: &ReportDir,
    design: &agon_design::Design,
    text: &mut String,
) -> anyhow::Result<Vec<Section>> {
    let mut opts = design.verify.suite_options();
    opts.map = Some(REPORT_MAP_GRID);
    opts.map_inner = REPORT_MAP_INNER;
    // The built-in design is what `agon verify` checks with no file.
    let command = if design.source.starts_with('<') {
        "agon verify".to_string()
    } else {
        format!("agon verify {}", design.source)
    };
    let reports = agon_design::verify(design, Some(&design.workspace.wrench), &opts)
        .with_context(|| command.clone())?;
    let fails = reports.iter().filter(|r| r.fails()).count();
    text.push_str(&format!(
        "verification: {} properties, {fails} fail ({command} is the gate)\n",
        reports.len()
    ));
    let run = agon_reports::VerificationRun {
        options: &opts,
        command,
    };
    Ok(agon_reports::verification_sections(dir, &reports, &run)?)
}
