//! The wrench-feasible workspace section of a report: its heat map and grid file.

use crate::error::ReportError;
use crate::index::Section;
use crate::output::ReportDir;

/// Draws `workspace.png` and writes `workspace.csv` into `dir`; returns the index section.
///
/// # Errors
/// Drawing and I/O failures.
pub(crate) fn workspace_section(
    dir: &ReportDir,
    map: &agon_synth::WrenchFeasibleMap,
    what: &str,
) -> Result<Section, ReportError> {
    let (ny, nx) = map.margin.dim();
    let z: Vec<f64> = map.margin.iter().copied().collect();
    let heat = crate::heatmap::HeatMap::new(
        "Wrench-feasible workspace: margin [N]",
        map.x.clone(),
        map.y.clone(),
        z,
    )
    .x_label("x [m]")
    .y_label("y [m]")
    .colorbar_label("margin [N] (> 0: every force of the set is producible)")
    .colormap(crate::heatmap::ColorMap::Diverging)
    .contour_zero("boundary (margin 0)")
    .equal_aspect(true)
    .size(900, 800);
    dir.write_png_with("workspace.png", |p| heat.write_png(p))?;
    dir.write("workspace.csv", map.to_csv().as_bytes())?;
    let feasible = map.feasible.iter().filter(|&&f| f).count();
    let inside = map.margin.iter().filter(|m| m.is_finite()).count();
    Ok(Section::new("Wrench-feasible workspace")
        .paragraph(what.to_string())
        .paragraph(format!(
            "{feasible} of the {inside} grid points inside the workspace ({nx} x {ny} grid) can produce every force of the set; workspace.csv holds the grid (x, y, margin, feasible)."
        ))
        .figure("workspace.png", "Margin of the wrench-feasible workspace: how much the required force set could grow (N) and still be produced, with the boundary where it is zero. Grey: outside the workspace."))
}
