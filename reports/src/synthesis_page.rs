//! The report's synthesis section: a design's gain tables, matrix gains and pole maps
//! ([`agon_design::Synthesis`], computed by the design layer), rendered as tables and
//! one PNG per pole map.

use agon_design::synthesis::{GainTable, MatrixTable, PoleMap};
use agon_design::Synthesis;

use crate::error::ReportError;
use crate::index::Section;
use crate::output::ReportDir;
use crate::plot::{LinePlot, LineStyle, Rgb, Series, PALETTE};
use crate::table::{Cell, Table};

/// Title of the table that lists every pole of every map.
pub const POLES_TABLE: &str = "Poles";

/// Writes the pole maps' figures into `dir` and returns the "Synthesis" section: the
/// paragraphs, every gain table, every matrix gain, the pole maps and one table of
/// all their poles (map, set, real and imaginary part, natural frequency `|s|`, damping
/// ratio `-Re s / |s|`).
///
/// # Errors
/// [`ReportError`] for a drawing or I/O failure, or a pole map without a finite pole.
pub fn synthesis_section(dir: &ReportDir, s: &Synthesis) -> Result<Section, ReportError> {
    let mut section = Section::new("Synthesis").paragraph(
        "What the design synthesizes from its file: the gains with the equations they come from, and the poles of the plant and of its closed loops.",
    );
    for p in &s.paragraphs {
        section = section.paragraph(p.clone());
    }
    for t in &s.tables {
        section = section.table(gain_table(t)?);
    }
    for m in &s.matrices {
        section = section.table(matrix_table(m)?);
    }
    for map in &s.pole_maps {
        let plot = pole_plot(map);
        dir.write_png_with(&map.file, |p| plot.write_png(p))?;
        section = section.figure(map.file.clone(), map.caption.clone());
    }
    if !s.pole_maps.is_empty() {
        section = section.table(poles_table(&s.pole_maps)?);
    }
    Ok(section)
}

fn gain_table(t: &GainTable) -> Result<Table, ReportError> {
    let rows = t
        .rows
        .iter()
        .map(|r| {
            vec![
                Cell::from(r.item.as_str()),
                r.value
                    .map_or_else(|| Cell::Text(r.text.clone()), Cell::Number),
                Cell::from(r.unit.as_str()),
                Cell::from(r.source.as_str()),
            ]
        })
        .collect();
    Table::from_rows(t.title.clone(), ["item", "value", "unit", "source"], rows)
}

fn matrix_table(m: &MatrixTable) -> Result<Table, ReportError> {
    let mut columns = vec!["state".to_string()];
    columns.extend(m.columns.iter().cloned());
    let rows = m
        .rows
        .iter()
        .enumerate()
        .map(|(i, name)| {
            let mut row = vec![Cell::from(name.as_str())];
            row.extend((0..m.values.ncols()).map(|j| Cell::Number(m.values[(i, j)])));
            row
        })
        .collect();
    Table::from_rows(m.title.clone(), columns, rows)
}

fn poles_table(maps: &[PoleMap]) -> Result<Table, ReportError> {
    let mut rows = Vec::new();
    for map in maps {
        for set in &map.sets {
            for &(re, im) in &set.poles {
                let wn = re.hypot(im);
                let zeta = if wn > 0.0 { -re / wn } else { f64::NAN };
                rows.push(vec![
                    Cell::from(map.file.as_str()),
                    Cell::from(set.name.as_str()),
                    Cell::Number(re),
                    Cell::Number(im),
                    Cell::Number(wn),
                    Cell::Number(zeta),
                ]);
            }
        }
    }
    Table::from_rows(
        POLES_TABLE,
        [
            "map",
            "set",
            "re [1/s]",
            "im [rad/s]",
            "|s| [rad/s]",
            "damping ratio",
        ],
        rows,
    )
}

/// The complex plane with one marker set per pole set and the imaginary axis dashed.
fn pole_plot(map: &PoleMap) -> LinePlot {
    let extent = |part: fn(&(f64, f64)) -> f64| {
        map.sets
            .iter()
            .flat_map(|s| &s.poles)
            .map(part)
            .filter(|v| v.is_finite())
            .fold(0.0, f64::max)
    };
    // The imaginary axis spans the poles' imaginary parts, and at least a tenth of
    // their real extent (so that real poles get a readable strip).
    let ext = extent(|p| p.1.abs()).max(0.1 * extent(|p| p.0.abs()));
    let half = if ext > 0.0 { 1.1 * ext } else { 1.0 };
    let mut plot = LinePlot::new(map.title.clone())
        .x_label("Re s [1/s]")
        .y_label("Im s [rad/s]")
        .size(800, 600)
        .series(
            Series::new("Re s = 0", vec![0.0, 0.0], vec![-half, half])
                .with_style(LineStyle::Dashed)
                .with_color(Rgb(90, 90, 90)),
        );
    for (k, set) in map.sets.iter().enumerate() {
        let (x, y): (Vec<f64>, Vec<f64>) = set.poles.iter().copied().unzip();
        plot = plot.series(
            Series::new(set.name.clone(), x, y)
                .with_style(LineStyle::Points)
                .with_color(PALETTE[k % PALETTE.len()]),
        );
    }
    plot
}
