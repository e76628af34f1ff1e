//! `agon simulate`'s folder: `timeseries.csv`, `summary.json`, one PNG per figure of
//! the [`Simulation`], and an index (`index.md`, `index.html`) that shows them.

use std::path::PathBuf;

use agon_verify::{FigureSpec, Simulation};

use crate::error::ReportError;
use crate::index::{Index, Section};
use crate::output::{Destination, ReportDir};
use crate::plot::{LinePlot, LineStyle, PanelPlot, Series, PALETTE};

/// A figure of the simulation: one plot, or panels stacked over one time axis.
enum Drawn {
    One(LinePlot),
    Stacked(PanelPlot),
}

impl Drawn {
    fn write_png(&self, path: &std::path::Path) -> Result<(), ReportError> {
        match self {
            Drawn::One(p) => p.write_png(path),
            Drawn::Stacked(p) => p.write_png(path),
        }
    }

    fn render(&self) -> Result<(u32, u32, Vec<u8>), ReportError> {
        match self {
            Drawn::One(p) => {
                let (w, h) = p.dimensions();
                Ok((w, h, p.render_rgb()?))
            }
            Drawn::Stacked(p) => {
                let (w, h) = p.dimensions();
                Ok((w, h, p.render_rgb()?))
            }
        }
    }
}

/// Renders the figure `file` of a simulation as [`write_simulation`] writes it, into an
/// RGB buffer: `(width, height, pixels)`, 3 bytes per pixel, row by row.
///
/// # Errors
/// [`ReportError::InvalidInput`] when the simulation has no such figure or a figure
/// names a missing column; the drawing's errors.
pub fn render_simulation_figure(
    sim: &Simulation,
    file: &str,
) -> Result<(u32, u32, Vec<u8>), ReportError> {
    let f =
        sim.figures.iter().find(|f| f.file == file).ok_or_else(|| {
            ReportError::invalid("simulation figure", format!("no figure {file}"))
        })?;
    draw(sim, f)?.render()
}

/// Draws one figure (or, for a stacked one, each of its panels) from the table.
fn draw(sim: &Simulation, f: &FigureSpec) -> Result<Drawn, ReportError> {
    if f.panels.is_empty() {
        return figure(sim, f).map(Drawn::One);
    }
    let panels = f
        .panels
        .iter()
        .map(|p| figure(sim, p))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Drawn::Stacked(
        PanelPlot::stacked(f.title.clone(), panels).x_label(f.x_label.clone()),
    ))
}

/// Draws one plot from the simulation's table.
fn figure(sim: &Simulation, f: &FigureSpec) -> Result<LinePlot, ReportError> {
    let mut plot = LinePlot::new(f.title.clone())
        .x_label(f.x_label.clone())
        .y_label(f.y_label.clone())
        .equal_aspect(f.equal_aspect);
    let col = |name: &str| {
        sim.timeseries.column(name).ok_or_else(|| {
            ReportError::invalid(
                "simulation figure",
                format!("{}: no column \"{name}\" in timeseries.csv", f.file),
            )
        })
    };
    for s in &f.series {
        let (x, mut y) = (col(&s.x)?, col(&s.y)?);
        if let Some(m) = &s.minus {
            y.iter_mut().zip(col(m)?).for_each(|(a, b)| *a -= b);
        }
        let y = if f.log_abs {
            // log10 |y|, with exact zeros left out (no finite logarithm).
            y.iter()
                .map(|v| if *v == 0.0 { f64::NAN } else { v.abs().log10() })
                .collect()
        } else {
            y
        };
        let mut line = Series::new(s.name.clone(), x, y);
        if s.dashed {
            line = line.with_style(LineStyle::Dashed);
        }
        if let Some(k) = s.color {
            line = line.with_color(PALETTE[k % PALETTE.len()]);
        }
        plot = plot.series(line);
    }
    for (y, label) in &f.hlines {
        // On a log figure a reference line is drawn at log10 |y| like the data (a line
        // at zero has no logarithm and is left out).
        let y = if f.log_abs {
            if *y == 0.0 {
                continue;
            }
            y.abs().log10()
        } else {
            *y
        };
        plot = plot.hline(y, label.clone());
    }
    Ok(plot)
}

/// Writes a simulation's `timeseries.csv`, `summary.json` (with the design's `name`
/// and `source`) and one PNG per figure into `dir`; returns the "Run" section that
/// shows them.
///
/// # Errors
/// [`ReportError`] for I/O or drawing failures, or a figure naming a missing column.
pub fn simulation_section(
    dir: &ReportDir,
    name: &str,
    source: &str,
    sim: &Simulation,
) -> Result<Section, ReportError> {
    dir.write("timeseries.csv", sim.timeseries.to_csv().as_bytes())?;
    let mut summary = sim.summary.clone();
    summary.insert("design".into(), name.into());
    summary.insert("source".into(), source.into());
    let text = serde_json::to_string_pretty(&summary)
        .map_err(|e| ReportError::invalid("summary.json", e.to_string()))?;
    dir.write("summary.json", text.as_bytes())?;
    let mut section = Section::new("Run").paragraph(format!(
        "{} plant, {} samples; timeseries.csv holds every sample ({}), summary.json the figures of merit.",
        sim.kind,
        sim.timeseries.rows().len(),
        sim.timeseries.columns().join(", ")
    ));
    for f in &sim.figures {
        let plot = draw(sim, f)?;
        dir.write_png_with(&f.file, |p| plot.write_png(p))?;
        section = section.figure(f.file.clone(), f.caption_text().to_string());
    }
    Ok(section)
}

/// Writes the simulation of design `name` (read from `source`) into `out`, replaced
/// whole on success; returns the final path.
///
/// # Errors
/// [`ReportError`] for I/O or drawing failures, or a figure naming a missing column.
pub fn write_simulation(
    out: &Destination,
    name: &str,
    source: &str,
    sim: &Simulation,
) -> Result<PathBuf, ReportError> {
    let dir = ReportDir::create(out)?;
    let section = simulation_section(&dir, name, source, sim)?;
    Index::new(format!("agon simulate: {name}"))
        .section(Section::new("Design").paragraph(format!("Design file: {source}.")))
        .section(section)
        .write_to(&dir)?;
    dir.commit()
}
