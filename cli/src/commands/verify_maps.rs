//! `agon verify --heatmaps DIR`: one PNG per sampled property, its margin over the
//! configuration plane with the zero contour, written as one folder.

use std::path::Path;

use agon_reports::{ColorMap, Destination, HeatMap, ReportDir};
use agon_verify::PropertyReport;

/// The file name of a report's heat map: the property, then its allocation and mode.
fn file_name(r: &PropertyReport) -> String {
    let mut name = r.property.clone();
    for k in ["allocation", "mode"] {
        if let Some(serde_json::Value::String(v)) = r.details.get(k) {
            name.push('-');
            name.push_str(&v.replace(' ', "_"));
        }
    }
    format!("{name}.png")
}

/// Writes every report's margin map under `dir` (replaced whole, as `agon report`'s
/// folder is; `force` as its `--force`) and returns the files written.
///
/// # Errors
/// The destination's refusal, drawing and I/O failures.
pub fn write(dir: &Path, force: bool, reports: &[PropertyReport]) -> anyhow::Result<Vec<String>> {
    let dest = Destination::new(dir, force).map_err(|e| anyhow::anyhow!("--heatmaps {e}"))?;
    let out = ReportDir::create(&dest)?;
    let mut written = Vec::new();
    for r in reports {
        let Some(m) = &r.map else { continue };
        if !m.margin.iter().any(|v| v.is_finite()) {
            continue;
        }
        let heat = HeatMap::new(
            format!("{}: margin (> 0 holds)", r.property),
            m.x.clone(),
            m.y.clone(),
            m.margin.clone(),
        )
        .x_label(m.axes[0].clone())
        .y_label(m.axes[1].clone())
        .colorbar_label(format!(
            "margin: the smallest over {} draws of the other coordinates",
            m.inner
        ))
        .colormap(ColorMap::Diverging)
        .contour_zero("margin 0")
        .size(900, 800);
        let name = file_name(r);
        out.write_png_with(&name, |p| heat.write_png(p))?;
        written.push(name);
    }
    out.commit()?;
    Ok(written)
}
