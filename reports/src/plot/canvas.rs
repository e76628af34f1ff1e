//! The canvas every figure draws on: the layout constants, the image size check, the
//! title, the legend box, the PNG and in-memory renderers and the builder methods the
//! figures share.

use std::path::Path;

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::IntoDynElement;
use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::error::ReportError;
use crate::font::{ensure_fonts, FONT_FAMILY};
use crate::output::temp_sibling;

pub(crate) const MIN_PIXELS: u32 = 64;
pub(crate) const MAX_PIXELS: u32 = 16_384;
pub(crate) const MARGIN: u32 = 12;
pub(crate) const X_LABEL_AREA: u32 = 45;
pub(crate) const X_TICKS_AREA: u32 = 25;
pub(crate) const Y_LABEL_AREA: u32 = 75;
pub(crate) const TITLE_SIZE: u32 = 22;
pub(crate) const PANEL_TITLE_SIZE: u32 = 16;
pub(crate) const DESC_SIZE: u32 = 16;
pub(crate) const TICK_SIZE: u32 = 13;

/// A chart with linear axes on both sides, as all figures draw.
pub(crate) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A figure: it validates its data once ([`Figure::prepare`]) and then draws on a
/// white bitmap of its size.
pub(crate) trait Figure {
    /// What validation hands to drawing.
    type Prepared;

    /// The image size in pixels, `(width, height)`.
    fn pixels(&self) -> (u32, u32);

    /// Validates the data.
    fn prepare(&self) -> Result<Self::Prepared, ReportError>;

    /// Draws on `area`, the whole image.
    fn draw(
        &self,
        area: &DrawingArea<BitMapBackend<'_>, Shift>,
        prepared: &Self::Prepared,
    ) -> Result<(), ReportError>;
}

/// Validates `figure`, renders it and writes it as PNG to `path` (atomically).
pub(crate) fn write_png<F: Figure>(figure: &F, path: &Path) -> Result<(), ReportError> {
    let prepared = figure.prepare()?;
    write_png_with(path, figure.pixels(), |area| figure.draw(area, &prepared))
}

/// Validates `figure` and renders it into an RGB buffer.
pub(crate) fn render_rgb<F: Figure>(figure: &F) -> Result<Vec<u8>, ReportError> {
    let prepared = figure.prepare()?;
    render_rgb_with(figure.pixels(), |area| figure.draw(area, &prepared))
}

/// The figure's name in messages: `untitled` without a title, else `kind 'title'`.
pub(crate) fn figure_name(title: &str, untitled: &str, kind: &str) -> String {
    if title.is_empty() {
        untitled.to_string()
    } else {
        format!("{kind} '{title}'")
    }
}

fn check_size((w, h): (u32, u32)) -> Result<(), ReportError> {
    let ok = |v: u32| (MIN_PIXELS..=MAX_PIXELS).contains(&v);
    if ok(w) && ok(h) {
        Ok(())
    } else {
        Err(ReportError::invalid(
            "image size",
            format!("expected {MIN_PIXELS}..={MAX_PIXELS} pixels per side, got {w} x {h}"),
        ))
    }
}

/// Draws `title` (bold, centred) at the top of `area` and returns the rest; an empty
/// title takes no space.
pub(crate) fn titled<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    size: u32,
    what: &str,
) -> Result<DrawingArea<DB, Shift>, ReportError> {
    if title.is_empty() {
        return Ok(area.clone());
    }
    let style = (FONT_FAMILY, size).into_font().style(FontStyle::Bold);
    area.titled(title, style)
        .map_err(|e| ReportError::plot(what, e))
}

/// Adds a legend entry `label` drawn by `glyph` (anchored at the entry's position),
/// without drawing any data.
pub(crate) fn legend_entry<'a, DB, E, G>(
    chart: &mut Chart<'a, DB>,
    label: &str,
    glyph: G,
    what: &str,
) -> Result<(), ReportError>
where
    DB: DrawingBackend + 'a,
    E: IntoDynElement<'a, DB, (i32, i32)>,
    G: Fn((i32, i32)) -> E + 'a,
{
    chart
        .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
        .map_err(|e| ReportError::plot(what, e))?
        .label(label)
        .legend(glyph);
    Ok(())
}

/// Draws the legend box of the labelled series, in the upper right corner.
pub(crate) fn draw_legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    what: &str,
) -> Result<(), ReportError> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(160, 160, 160))
        .label_font((FONT_FAMILY, TICK_SIZE))
        .draw()
        .map_err(|e| ReportError::plot(what, e))
}

/// Renders with `draw` on a white bitmap and writes it as PNG to `path`, through a
/// temporary file beside it that is renamed into place.
pub(crate) fn write_png_with<F>(path: &Path, size: (u32, u32), draw: F) -> Result<(), ReportError>
where
    F: FnOnce(&DrawingArea<BitMapBackend<'_>, Shift>) -> Result<(), ReportError>,
{
    check_size(size)?;
    ensure_fonts()?;
    let tmp = temp_sibling(path, "png")?;
    if let Some(dir) = tmp.parent() {
        // The encoder's own error would only say "plotting failed"; name the directory.
        std::fs::metadata(dir).map_err(|e| ReportError::io(dir, e))?;
    }
    let result = (|| {
        let root = BitMapBackend::new(&tmp, size).into_drawing_area();
        root.fill(&WHITE)
            .map_err(|e| ReportError::plot("background", e))?;
        draw(&root)?;
        root.present()
            .map_err(|e| ReportError::plot(&path.display().to_string(), e))
    })();
    let result =
        result.and_then(|()| std::fs::rename(&tmp, path).map_err(|e| ReportError::io(path, e)));
    if result.is_err() {
        // Best effort: the temporary file may not even exist.
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Renders with `draw` into an RGB buffer of `size`.
pub(crate) fn render_rgb_with<F>(size: (u32, u32), draw: F) -> Result<Vec<u8>, ReportError>
where
    F: FnOnce(&DrawingArea<BitMapBackend<'_>, Shift>) -> Result<(), ReportError>,
{
    check_size(size)?;
    ensure_fonts()?;
    let len = usize::try_from(u64::from(size.0) * u64::from(size.1) * 3)
        .map_err(|_| ReportError::invalid("image size", "too large for memory"))?;
    let mut buf = vec![255u8; len];
    {
        let root = BitMapBackend::with_buffer(&mut buf, size).into_drawing_area();
        root.fill(&WHITE)
            .map_err(|e| ReportError::plot("background", e))?;
        draw(&root)?;
        root.present()
            .map_err(|e| ReportError::plot("in-memory bitmap", e))?;
    }
    Ok(buf)
}

/// The builder method `size` of a figure with `width` and `height` fields.
macro_rules! size_setter {
    () => {
        /// Sets the image size in pixels.
        #[must_use]
        pub fn size(mut self, width: u32, height: u32) -> Self {
            self.width = width;
            self.height = height;
            self
        }
    };
}
pub(crate) use size_setter;

/// The builder methods of a figure with axes: `x_label`, `y_label` and `equal_aspect`
/// (fields of those names).
macro_rules! axes_setters {
    () => {
        /// Sets the x-axis label.
        #[must_use]
        pub fn x_label(mut self, label: impl Into<String>) -> Self {
            self.x_label = label.into();
            self
        }

        /// Sets the y-axis label.
        #[must_use]
        pub fn y_label(mut self, label: impl Into<String>) -> Self {
            self.y_label = label.into();
            self
        }

        /// Makes one unit on x as long as one unit on y (for x-y trajectories and maps).
        #[must_use]
        pub fn equal_aspect(mut self, on: bool) -> Self {
            self.equal_aspect = on;
            self
        }
    };
}
pub(crate) use axes_setters;
