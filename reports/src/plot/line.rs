//! Line plots: series, reference lines, legend and grid on one pair of axes.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::ReportError;
use crate::font::FONT_FAMILY;

use super::axes::{checked_range, equalize_in, pad_range, tick_formatter, Bounds, BoundsAcc};
use super::canvas::{
    self, axes_setters, draw_legend, figure_name, legend_entry, size_setter, titled, Figure,
    DESC_SIZE, MARGIN, TICK_SIZE, TITLE_SIZE, X_LABEL_AREA, X_TICKS_AREA, Y_LABEL_AREA,
};
use super::style::{legend_glyph, LineStyle, RefLine, Series, DEFAULT_REF_COLOR, PALETTE};

/// A line plot: several series, a legend, reference lines and a grid.
///
/// # Examples
///
/// ```
/// use agon_reports::{LinePlot, Series, LineStyle};
///
/// let t: Vec<f64> = (0..50).map(|i| f64::from(i) * 0.1).collect();
/// let u: Vec<f64> = t.iter().map(|t| 30.0 * (-t).exp()).collect();
/// let plot = LinePlot::new("Motor voltage")
///     .x_label("time [s]")
///     .y_label("voltage [V]")
///     .series(Series::new("u", t.clone(), u))
///     .hline(24.0, "bound")
///     .size(320, 240);
/// let rgb = plot.render_rgb()?;
/// assert_eq!(rgb.len(), 320 * 240 * 3);
/// # Ok::<(), agon_reports::ReportError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct LinePlot {
    title: String,
    x_label: String,
    y_label: String,
    series: Vec<Series>,
    ref_lines: Vec<RefLine>,
    equal_aspect: bool,
    width: u32,
    height: u32,
    x_range: Option<(f64, f64)>,
    y_range: Option<(f64, f64)>,
}

impl LinePlot {
    /// An empty plot titled `title` (empty for no title), 800 x 500 pixels.
    pub fn new(title: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            x_label: String::new(),
            y_label: String::new(),
            series: Vec::new(),
            ref_lines: Vec::new(),
            equal_aspect: false,
            width: 800,
            height: 500,
            x_range: None,
            y_range: None,
        }
    }

    axes_setters!();
    size_setter!();

    /// Adds a series.
    #[must_use]
    pub fn series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// Adds a dashed horizontal reference line at `y` (empty `label`: no legend entry).
    #[must_use]
    pub fn hline(self, y: f64, label: impl Into<String>) -> Self {
        self.ref_line(RefLine {
            y,
            label: label.into(),
            color: None,
        })
    }

    /// Adds a reference line with full control over its appearance.
    #[must_use]
    pub fn ref_line(mut self, line: RefLine) -> Self {
        self.ref_lines.push(line);
        self
    }

    /// Fixes the x range instead of choosing it from the data.
    #[must_use]
    pub fn x_range(mut self, min: f64, max: f64) -> Self {
        self.x_range = Some((min, max));
        self
    }

    /// Fixes the y range instead of choosing it from the data.
    #[must_use]
    pub fn y_range(mut self, min: f64, max: f64) -> Self {
        self.y_range = Some((min, max));
        self
    }

    /// The title.
    pub fn title(&self) -> &str {
        &self.title
    }

    /// The image size in pixels, `(width, height)`.
    pub fn dimensions(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// Renders the plot and writes it as a PNG file to `path` (atomically: through a
    /// temporary file in the same directory, renamed into place).
    ///
    /// # Errors
    ///
    /// [`ReportError::DimensionMismatch`] if a series has `x` and `y` of different
    /// lengths, [`ReportError::NoFiniteData`] if no series has a finite point,
    /// [`ReportError::InvalidInput`] for a bad size or range, [`ReportError::Plot`] or
    /// [`ReportError::Io`] if drawing or writing fails.
    pub fn write_png(&self, path: impl AsRef<Path>) -> Result<(), ReportError> {
        canvas::write_png(self, path.as_ref())
    }

    /// Renders the plot into an in-memory RGB buffer (`width * height * 3` bytes,
    /// row-major, top row first).
    ///
    /// # Errors
    ///
    /// As [`LinePlot::write_png`], without the I/O.
    pub fn render_rgb(&self) -> Result<Vec<u8>, ReportError> {
        canvas::render_rgb(self)
    }

    /// Validates the series and returns the finite data bounds (before padding),
    /// including reference lines in the y range.
    pub(crate) fn bounds(&self) -> Result<Bounds, ReportError> {
        let mut b = BoundsAcc::default();
        for s in &self.series {
            if s.x.len() != s.y.len() {
                return Err(ReportError::DimensionMismatch {
                    what: format!("series '{}' y (length of x)", s.name),
                    expected: s.x.len(),
                    got: s.y.len(),
                });
            }
            for (&x, &y) in s.x.iter().zip(&s.y) {
                if x.is_finite() && y.is_finite() {
                    b.add_x(x);
                    b.add_y(y);
                }
            }
        }
        let Some(x) = b.x else {
            return Err(ReportError::NoFiniteData { what: self.what() });
        };
        for r in &self.ref_lines {
            if r.y.is_finite() {
                b.add_y(r.y);
            }
        }
        let y = b.y.unwrap_or(x);
        Ok(Bounds { x, y })
    }

    fn what(&self) -> String {
        figure_name(&self.title, "line plot", "plot")
    }

    /// Draws the plot on `area`. `shared_x` overrides the x range (already padded);
    /// `show_x_label` is false for the upper panels of a stacked figure.
    pub(crate) fn draw_on<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        title_size: u32,
        bounds: Bounds,
        shared_x: Option<(f64, f64)>,
        show_x_label: bool,
    ) -> Result<(), ReportError> {
        let what = self.what();
        let what = what.as_str();
        let area = titled(area, &self.title, title_size, what)?;
        let mut xr = match (shared_x, self.x_range) {
            (Some(r), _) => r,
            (None, Some(r)) => checked_range(r, "x range")?,
            (None, None) => pad_range(bounds.x),
        };
        let mut yr = match self.y_range {
            Some(r) => checked_range(r, "y range")?,
            None => pad_range(bounds.y),
        };
        // Without an x description the label area only needs room for tick labels.
        let x_label_area = if show_x_label && !self.x_label.is_empty() {
            X_LABEL_AREA
        } else {
            X_TICKS_AREA
        };
        if self.equal_aspect {
            (xr, yr) = equalize_in(area.dim_in_pixel(), x_label_area, xr, yr);
        }

        let mut chart = ChartBuilder::on(&area)
            .margin(MARGIN)
            .margin_right(MARGIN + 8)
            .x_label_area_size(x_label_area)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
            .map_err(|e| ReportError::plot(what, e))?;

        let x_desc = if show_x_label {
            self.x_label.as_str()
        } else {
            ""
        };
        let x_fmt = tick_formatter(xr);
        let y_fmt = tick_formatter(yr);
        chart
            .configure_mesh()
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .x_desc(x_desc)
            .y_desc(self.y_label.as_str())
            .label_style((FONT_FAMILY, TICK_SIZE))
            .axis_desc_style((FONT_FAMILY, DESC_SIZE))
            .bold_line_style(RGBColor(200, 200, 200))
            .light_line_style(RGBColor(238, 238, 238))
            .x_labels(8)
            .y_labels(8)
            .draw()
            .map_err(|e| ReportError::plot(what, e))?;

        let mut labelled = false;
        for r in &self.ref_lines {
            if !r.y.is_finite() {
                continue;
            }
            let color = r.color.unwrap_or(DEFAULT_REF_COLOR).to_plotters();
            let style = color.stroke_width(2);
            let anno = chart
                .draw_series(DashedLineSeries::new(
                    [(xr.0, r.y), (xr.1, r.y)],
                    10,
                    6,
                    style,
                ))
                .map_err(|e| ReportError::plot(what, e))?;
            if !r.label.is_empty() {
                labelled = true;
                anno.label(r.label.as_str())
                    .legend(move |(x, y)| legend_glyph!(LineStyle::Dashed, color, x, y));
            }
        }

        for (i, s) in self.series.iter().enumerate() {
            let color = s.color.unwrap_or(PALETTE[i % PALETTE.len()]).to_plotters();
            let style = color.stroke_width(2);
            match s.style {
                LineStyle::Line | LineStyle::Dashed => {
                    for run in finite_runs(&s.x, &s.y) {
                        if s.style == LineStyle::Line {
                            chart
                                .draw_series(LineSeries::new(run, style))
                                .map_err(|e| ReportError::plot(what, e))?;
                        } else {
                            chart
                                .draw_series(DashedLineSeries::new(run, 8, 5, style))
                                .map_err(|e| ReportError::plot(what, e))?;
                        }
                    }
                }
                LineStyle::Points => {
                    let pts =
                        s.x.iter()
                            .zip(&s.y)
                            .filter(|(x, y)| x.is_finite() && y.is_finite())
                            .map(|(&x, &y)| Circle::new((x, y), 3, style.filled()));
                    chart
                        .draw_series(pts)
                        .map_err(|e| ReportError::plot(what, e))?;
                }
            }
            if !s.name.is_empty() {
                labelled = true;
                let line_style = s.style;
                legend_entry(
                    &mut chart,
                    &s.name,
                    move |(x, y)| legend_glyph!(line_style, color, x, y),
                    what,
                )?;
            }
        }

        if labelled {
            draw_legend(&mut chart, what)?;
        }
        Ok(())
    }
}

/// Maximal runs of consecutive points with both coordinates finite.
fn finite_runs(x: &[f64], y: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut cur = Vec::new();
    for (&a, &b) in x.iter().zip(y) {
        if a.is_finite() && b.is_finite() {
            cur.push((a, b));
        } else if !cur.is_empty() {
            runs.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        runs.push(cur);
    }
    runs
}

impl Figure for LinePlot {
    type Prepared = Bounds;

    fn pixels(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    fn prepare(&self) -> Result<Bounds, ReportError> {
        self.bounds()
    }

    fn draw(
        &self,
        area: &DrawingArea<BitMapBackend<'_>, Shift>,
        bounds: &Bounds,
    ) -> Result<(), ReportError> {
        self.draw_on(area, TITLE_SIZE, *bounds, None, true)
    }
}
