//! Line plots and stacked multi-panel figures, written as PNG.
//!
//! Data come in as plain `Vec<f64>`; non-finite points are skipped (a line is broken
//! at them), and axis ranges are chosen automatically with a small margin.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::error::ReportError;
use crate::font::{ensure_fonts, FONT_FAMILY};
use crate::output::temp_sibling;
use crate::table::format_significant;

/// The pieces of a legend glyph: two path segments and a marker style (transparent
/// when the series has no markers), relative to the glyph's anchor.
type GlyphParts = (Vec<(i32, i32)>, Vec<(i32, i32)>, ShapeStyle);

fn glyph_parts(style: LineStyle, color: RGBColor) -> GlyphParts {
    let stroke = color.stroke_width(2);
    match style {
        LineStyle::Line => (vec![(0, 0), (20, 0)], Vec::new(), color.mix(0.0).filled()),
        LineStyle::Dashed => (
            vec![(0, 0), (7, 0)],
            vec![(12, 0), (19, 0)],
            color.mix(0.0).filled(),
        ),
        LineStyle::Points => (Vec::new(), Vec::new(), stroke.filled()),
    }
}

/// Draws a legend glyph anchored at `(x, y)`.
macro_rules! legend_glyph {
    ($style:expr, $color:expr, $x:expr, $y:expr) => {{
        let (a, b, marker) = glyph_parts($style, $color);
        let stroke = $color.stroke_width(2);
        EmptyElement::at(($x, $y))
            + PathElement::new(a, stroke)
            + PathElement::new(b, stroke)
            + Circle::new((10, 0), 3, marker)
    }};
}

/// A colour, as 8-bit red, green and blue.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    pub(crate) fn to_plotters(self) -> RGBColor {
        RGBColor(self.0, self.1, self.2)
    }
}

/// The colours given, in order, to series without an explicit colour (Tableau 10).
pub const PALETTE: [Rgb; 10] = [
    Rgb(31, 119, 180),
    Rgb(255, 127, 14),
    Rgb(44, 160, 44),
    Rgb(214, 39, 40),
    Rgb(148, 103, 189),
    Rgb(140, 86, 75),
    Rgb(227, 119, 194),
    Rgb(127, 127, 127),
    Rgb(188, 189, 34),
    Rgb(23, 190, 207),
];

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum LineStyle {
    /// A solid line through the points.
    #[default]
    Line,
    /// A dashed line through the points.
    Dashed,
    /// Markers only.
    Points,
}

/// One data series of a [`LinePlot`].
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry; an empty name keeps the series out of the legend.
    pub name: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates, as many as `x`.
    pub y: Vec<f64>,
    /// Line, dashed line or markers.
    pub style: LineStyle,
    /// Colour; `None` takes the next one of [`PALETTE`].
    pub color: Option<Rgb>,
}

impl Series {
    /// A solid-line series with an automatic colour.
    pub fn new(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self {
            name: name.into(),
            x,
            y,
            style: LineStyle::Line,
            color: None,
        }
    }

    /// The same series drawn with `style`.
    #[must_use]
    pub fn with_style(mut self, style: LineStyle) -> Self {
        self.style = style;
        self
    }

    /// The same series drawn in `color`.
    #[must_use]
    pub fn with_color(mut self, color: Rgb) -> Self {
        self.color = Some(color);
        self
    }
}

/// A horizontal reference line (a bound, zero, a set point), drawn dashed across the
/// whole plot. Its value is included in the automatic y range.
#[derive(Debug, Clone, PartialEq)]
pub struct RefLine {
    /// Ordinate of the line.
    pub y: f64,
    /// Legend entry; empty keeps it out of the legend.
    pub label: String,
    /// Colour; `None` is dark grey.
    pub color: Option<Rgb>,
}

const DEFAULT_REF_COLOR: Rgb = Rgb(90, 90, 90);
const MIN_PIXELS: u32 = 64;
const MAX_PIXELS: u32 = 16_384;
const MARGIN: u32 = 12;
const X_LABEL_AREA: u32 = 45;
const X_TICKS_AREA: u32 = 25;
const Y_LABEL_AREA: u32 = 75;
const TITLE_SIZE: u32 = 22;
const PANEL_TITLE_SIZE: u32 = 16;
const DESC_SIZE: u32 = 16;
const TICK_SIZE: u32 = 13;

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

/// Data bounds of a plot: `(x_min, x_max, y_min, y_max)` over finite points.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Bounds {
    pub(crate) x: (f64, f64),
    pub(crate) y: (f64, f64),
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

    /// Makes one unit on x as long as one unit on y (for x-y trajectories).
    #[must_use]
    pub fn equal_aspect(mut self, on: bool) -> Self {
        self.equal_aspect = on;
        self
    }

    /// Sets the image size in pixels.
    #[must_use]
    pub fn size(mut self, width: u32, height: u32) -> Self {
        self.width = width;
        self.height = height;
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
        let bounds = self.bounds()?;
        write_png_with(path.as_ref(), (self.width, self.height), |area| {
            self.draw_on(area, TITLE_SIZE, bounds, None, true)
        })
    }

    /// Renders the plot into an in-memory RGB buffer (`width * height * 3` bytes,
    /// row-major, top row first).
    ///
    /// # Errors
    ///
    /// As [`LinePlot::write_png`], without the I/O.
    pub fn render_rgb(&self) -> Result<Vec<u8>, ReportError> {
        let bounds = self.bounds()?;
        render_rgb_with((self.width, self.height), |area| {
            self.draw_on(area, TITLE_SIZE, bounds, None, true)
        })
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
        if self.title.is_empty() {
            "line plot".to_string()
        } else {
            format!("plot '{}'", self.title)
        }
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
            let (w, h) = area.dim_in_pixel();
            let pw = f64::from(w.saturating_sub(2 * MARGIN + Y_LABEL_AREA).max(1));
            let ph = f64::from(h.saturating_sub(2 * MARGIN + x_label_area).max(1));
            (xr, yr) = equalize(xr, yr, pw, ph);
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
                chart
                    .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
                    .map_err(|e| ReportError::plot(what, e))?
                    .label(s.name.as_str())
                    .legend(move |(x, y)| legend_glyph!(line_style, color, x, y));
            }
        }

        if labelled {
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(160, 160, 160))
                .label_font((FONT_FAMILY, TICK_SIZE))
                .draw()
                .map_err(|e| ReportError::plot(what, e))?;
        }
        Ok(())
    }
}

/// A figure of several [`LinePlot`]s in a grid of panels, e.g. four motor torques
/// stacked over a shared time axis.
///
/// # Examples
///
/// ```
/// use agon_reports::{LinePlot, PanelPlot, Series};
///
/// let t = vec![0.0, 1.0, 2.0];
/// let panels = (1..=4)
///     .map(|k| {
///         LinePlot::new(format!("motor {k}"))
///             .y_label("torque [N m]")
///             .series(Series::new("", t.clone(), vec![0.0, f64::from(k), 0.5]))
///     })
///     .collect();
/// let fig = PanelPlot::stacked("Motor torques", panels).x_label("time [s]").size(300, 480);
/// assert_eq!(fig.render_rgb()?.len(), 300 * 480 * 3);
/// # Ok::<(), agon_reports::ReportError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct PanelPlot {
    title: String,
    x_label: Option<String>,
    plots: Vec<LinePlot>,
    rows: usize,
    cols: usize,
    share_x: bool,
    width: u32,
    height: u32,
}

impl PanelPlot {
    /// The plots stacked in one column, sharing one x range; only the bottom panel
    /// carries an x label. Each panel's title is drawn above it.
    pub fn stacked(title: impl Into<String>, plots: Vec<LinePlot>) -> Self {
        let n = plots.len();
        let height = u32::try_from(n)
            .unwrap_or(u32::MAX)
            .saturating_mul(220)
            .saturating_add(40)
            .min(MAX_PIXELS);
        Self {
            title: title.into(),
            x_label: None,
            plots,
            rows: n,
            cols: 1,
            share_x: true,
            width: 800,
            height,
        }
    }

    /// The plots in a `rows x cols` grid, filled row by row, each with its own ranges.
    pub fn grid(title: impl Into<String>, rows: usize, cols: usize, plots: Vec<LinePlot>) -> Self {
        Self {
            title: title.into(),
            x_label: None,
            plots,
            rows,
            cols,
            share_x: false,
            width: 400u32.saturating_mul(u32::try_from(cols).unwrap_or(1)),
            height: 300u32.saturating_mul(u32::try_from(rows).unwrap_or(1)),
        }
    }

    /// Whether all panels use one x range (the union of theirs).
    #[must_use]
    pub fn share_x(mut self, on: bool) -> Self {
        self.share_x = on;
        self
    }

    /// Sets one x label for every panel (overriding theirs).
    #[must_use]
    pub fn x_label(mut self, label: impl Into<String>) -> Self {
        self.x_label = Some(label.into());
        self
    }

    /// Sets the image size in pixels.
    #[must_use]
    pub fn size(mut self, width: u32, height: u32) -> Self {
        self.width = width;
        self.height = height;
        self
    }

    /// Renders the figure and writes it as a PNG file (atomically).
    ///
    /// # Errors
    ///
    /// As [`LinePlot::write_png`] for any panel; [`ReportError::DimensionMismatch`] if
    /// there are more plots than `rows * cols`; [`ReportError::InvalidInput`] if there
    /// are no plots or the grid is empty.
    pub fn write_png(&self, path: impl AsRef<Path>) -> Result<(), ReportError> {
        let prepared = self.prepare()?;
        write_png_with(path.as_ref(), (self.width, self.height), |area| {
            self.draw_on(area, &prepared)
        })
    }

    /// Renders the figure into an in-memory RGB buffer.
    ///
    /// # Errors
    ///
    /// As [`PanelPlot::write_png`], without the I/O.
    pub fn render_rgb(&self) -> Result<Vec<u8>, ReportError> {
        let prepared = self.prepare()?;
        render_rgb_with((self.width, self.height), |area| {
            self.draw_on(area, &prepared)
        })
    }

    fn prepare(&self) -> Result<Prepared, ReportError> {
        if self.plots.is_empty() || self.rows == 0 || self.cols == 0 {
            return Err(ReportError::invalid(
                "panel plot",
                "needs at least one plot and a non-empty grid",
            ));
        }
        let cells = self.rows.saturating_mul(self.cols);
        if self.plots.len() > cells {
            return Err(ReportError::DimensionMismatch {
                what: "panel plot: number of plots (rows * cols)".to_string(),
                expected: cells,
                got: self.plots.len(),
            });
        }
        let bounds = self
            .plots
            .iter()
            .map(LinePlot::bounds)
            .collect::<Result<Vec<_>, _>>()?;
        let shared = if self.share_x {
            let lo = bounds.iter().map(|b| b.x.0).fold(f64::INFINITY, f64::min);
            let hi = bounds
                .iter()
                .map(|b| b.x.1)
                .fold(f64::NEG_INFINITY, f64::max);
            Some(pad_range((lo, hi)))
        } else {
            None
        };
        Ok(Prepared { bounds, shared })
    }

    fn draw_on<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        Prepared { bounds, shared }: &Prepared,
    ) -> Result<(), ReportError> {
        let area = titled(area, &self.title, TITLE_SIZE, "panel plot")?;
        let cells = area.split_evenly((self.rows, self.cols));
        for (k, ((plot, b), cell)) in self.plots.iter().zip(bounds).zip(&cells).enumerate() {
            let row = k / self.cols;
            let last_row = row + 1 == self.rows || k + self.cols >= self.plots.len();
            let show_x = !self.share_x || last_row;
            let panel;
            let plot = match &self.x_label {
                Some(l) => {
                    panel = plot.clone().x_label(l.clone());
                    &panel
                }
                None => plot,
            };
            plot.draw_on(cell, PANEL_TITLE_SIZE, *b, *shared, show_x)?;
        }
        Ok(())
    }
}

/// Validated panel bounds and the shared x range, if any.
struct Prepared {
    bounds: Vec<Bounds>,
    shared: Option<(f64, f64)>,
}

#[derive(Default)]
struct BoundsAcc {
    x: Option<(f64, f64)>,
    y: Option<(f64, f64)>,
}

impl BoundsAcc {
    fn add_x(&mut self, v: f64) {
        self.x = Some(extend(self.x, v));
    }
    fn add_y(&mut self, v: f64) {
        self.y = Some(extend(self.y, v));
    }
}

fn extend(r: Option<(f64, f64)>, v: f64) -> (f64, f64) {
    match r {
        Some((lo, hi)) => (lo.min(v), hi.max(v)),
        None => (v, v),
    }
}

/// Tick labels with up to 6 significant digits; values that are zero up to rounding
/// noise relative to the axis span print as `0` (not `-0.0` or `1e-17`).
pub(crate) fn tick_formatter((lo, hi): (f64, f64)) -> impl Fn(&f64) -> String {
    let tiny = (hi - lo).abs() * 1e-9;
    move |v: &f64| {
        if v.abs() <= tiny {
            "0".to_string()
        } else {
            format_significant(*v, 6)
        }
    }
}

/// The finite range `(lo, hi)` of `values`, if any value is finite.
pub(crate) fn finite_range(values: &[f64]) -> Option<(f64, f64)> {
    values
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(None, |r, v| Some(extend(r, v)))
}

/// Widens a finite data range by 5 % on each side; a degenerate (constant) range is
/// widened by 10 % of its magnitude, or by 1 around zero.
pub(crate) fn pad_range((lo, hi): (f64, f64)) -> (f64, f64) {
    let span = hi - lo;
    let (lo, hi) = if span.is_finite() && span > f64::EPSILON * lo.abs().max(hi.abs()) {
        (lo - 0.05 * span, hi + 0.05 * span)
    } else if span.is_finite() {
        let mid = 0.5 * (lo + hi);
        let d = if mid == 0.0 { 1.0 } else { 0.1 * mid.abs() };
        (mid - d, mid + d)
    } else {
        (lo, hi)
    };
    (lo.max(-f64::MAX), hi.min(f64::MAX))
}

fn checked_range((lo, hi): (f64, f64), what: &str) -> Result<(f64, f64), ReportError> {
    if lo.is_finite() && hi.is_finite() && lo < hi {
        Ok((lo, hi))
    } else {
        Err(ReportError::invalid(
            what,
            format!("expected finite min < max, got [{lo}, {hi}]"),
        ))
    }
}

/// Expands one of the two ranges so that a unit has the same length in pixels on both
/// axes of a `pw x ph` plotting area.
pub(crate) fn equalize(
    xr: (f64, f64),
    yr: (f64, f64),
    pw: f64,
    ph: f64,
) -> ((f64, f64), (f64, f64)) {
    let ux = (xr.1 - xr.0) / pw;
    let uy = (yr.1 - yr.0) / ph;
    let u = ux.max(uy);
    let grow = |r: (f64, f64), len: f64| {
        let mid = 0.5 * (r.0 + r.1);
        (mid - 0.5 * len, mid + 0.5 * len)
    };
    (grow(xr, u * pw), grow(yr, u * ph))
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
