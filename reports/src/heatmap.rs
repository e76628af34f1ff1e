//! Heat maps of a scalar over a rectangular grid, with a colour bar and contours.
//!
//! Made for maps such as the wrench-feasible workspace margin: cells where the value
//! is not available (NaN, or any non-finite value) are drawn light grey, and the level-0
//! contour marks the boundary between feasible and infeasible.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::ReportError;
use crate::font::FONT_FAMILY;
use crate::plot::{
    equalize, finite_range, pad_range, render_rgb_with, tick_formatter, titled, write_png_with, Rgb,
};

/// Colour of cells whose value is not available.
pub const NOT_AVAILABLE: Rgb = Rgb(211, 211, 211);

const MARGIN: u32 = 12;
const X_LABEL_AREA: u32 = 45;
const Y_LABEL_AREA: u32 = 75;
const BAR_WIDTH: u32 = 115;
const BAR_STEPS: usize = 128;

/// A colour scale.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[non_exhaustive]
pub enum ColorMap {
    /// Perceptually uniform, dark purple (low) to yellow (high).
    #[default]
    Viridis,
    /// Red (negative) through white (zero) to blue (positive), with a range symmetric
    /// about zero: for signed margins.
    Diverging,
}

const VIRIDIS: [Rgb; 9] = [
    Rgb(68, 1, 84),
    Rgb(71, 44, 122),
    Rgb(59, 81, 139),
    Rgb(44, 113, 142),
    Rgb(33, 144, 141),
    Rgb(39, 173, 129),
    Rgb(92, 200, 99),
    Rgb(170, 220, 50),
    Rgb(253, 231, 37),
];

const RDBU: [Rgb; 5] = [
    Rgb(103, 0, 31),
    Rgb(214, 96, 77),
    Rgb(247, 247, 247),
    Rgb(67, 147, 195),
    Rgb(5, 48, 97),
];

impl ColorMap {
    /// The colour at `t` in `[0, 1]` (clamped; NaN gives the low end).
    pub fn color(self, t: f64) -> Rgb {
        let anchors: &[Rgb] = match self {
            Self::Viridis => &VIRIDIS,
            Self::Diverging => &RDBU,
        };
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        #[allow(clippy::cast_precision_loss)]
        let pos = t * (anchors.len() - 1) as f64;
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let i = (pos.floor() as usize).min(anchors.len() - 2);
        #[allow(clippy::cast_precision_loss)]
        let f = pos - i as f64;
        let lerp = |a: u8, b: u8| {
            let v = f64::from(a) + f * (f64::from(b) - f64::from(a));
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            let v = v.round().clamp(0.0, 255.0) as u8;
            v
        };
        let (a, b) = (anchors[i], anchors[i + 1]);
        Rgb(lerp(a.0, b.0), lerp(a.1, b.1), lerp(a.2, b.2))
    }
}

/// A contour line drawn over a heat map.
#[derive(Debug, Clone, PartialEq)]
pub struct Contour {
    /// The value the line follows.
    pub level: f64,
    /// Legend entry; empty keeps it out of the legend.
    pub label: String,
    /// Line colour.
    pub color: Rgb,
}

/// A heat map of `z` over grid centres `x` (columns) and `y` (rows).
///
/// `z` is row-major with `y.len()` rows of `x.len()` values: `z[j * nx + i]` is the
/// value at `(x[i], y[j])`. The centres must be finite and strictly increasing.
///
/// # Examples
///
/// ```
/// use agon_reports::HeatMap;
///
/// let x = vec![-1.0, 0.0, 1.0];
/// let y = vec![0.0, 1.0];
/// let z = vec![-1.0, 0.0, 1.0, f64::NAN, 0.5, 2.0];
/// let map = HeatMap::new("Margin", x, y, z)
///     .colorbar_label("margin [N]")
///     .contour_zero("boundary")
///     .size(300, 200);
/// assert_eq!(map.render_rgb()?.len(), 300 * 200 * 3);
/// # Ok::<(), agon_reports::ReportError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct HeatMap {
    title: String,
    x_label: String,
    y_label: String,
    colorbar_label: String,
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    contours: Vec<Contour>,
    colormap: ColorMap,
    z_range: Option<(f64, f64)>,
    equal_aspect: bool,
    width: u32,
    height: u32,
}

struct Validated {
    x_edges: Vec<f64>,
    y_edges: Vec<f64>,
    z_range: (f64, f64),
    any_missing: bool,
}

impl HeatMap {
    /// A heat map titled `title` (empty for none), 800 x 600 pixels, Viridis colours.
    pub fn new(title: impl Into<String>, x: Vec<f64>, y: Vec<f64>, z: Vec<f64>) -> Self {
        Self {
            title: title.into(),
            x_label: String::new(),
            y_label: String::new(),
            colorbar_label: String::new(),
            x,
            y,
            z,
            contours: Vec::new(),
            colormap: ColorMap::Viridis,
            z_range: None,
            equal_aspect: false,
            width: 800,
            height: 600,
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

    /// Sets the label of the colour bar.
    #[must_use]
    pub fn colorbar_label(mut self, label: impl Into<String>) -> Self {
        self.colorbar_label = label.into();
        self
    }

    /// Adds a black contour at level 0, drawn as a boundary line.
    #[must_use]
    pub fn contour_zero(self, label: impl Into<String>) -> Self {
        self.contour(Contour {
            level: 0.0,
            label: label.into(),
            color: Rgb(0, 0, 0),
        })
    }

    /// Adds a contour line.
    #[must_use]
    pub fn contour(mut self, contour: Contour) -> Self {
        self.contours.push(contour);
        self
    }

    /// Sets the colour scale.
    #[must_use]
    pub fn colormap(mut self, map: ColorMap) -> Self {
        self.colormap = map;
        self
    }

    /// Fixes the value range of the colour scale (values outside take the end colours).
    #[must_use]
    pub fn z_range(mut self, min: f64, max: f64) -> Self {
        self.z_range = Some((min, max));
        self
    }

    /// Makes one unit on x as long as one unit on y.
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

    /// Renders the map and writes it as a PNG file (atomically).
    ///
    /// # Errors
    ///
    /// [`ReportError::DimensionMismatch`] if `z.len() != x.len() * y.len()`;
    /// [`ReportError::InvalidInput`] if the centres are empty, non-finite or not
    /// strictly increasing, or the size or `z_range` is bad;
    /// [`ReportError::NoFiniteData`] if no value of `z` is finite;
    /// [`ReportError::Plot`] or [`ReportError::Io`] if drawing or writing fails.
    pub fn write_png(&self, path: impl AsRef<Path>) -> Result<(), ReportError> {
        let v = self.validate()?;
        write_png_with(path.as_ref(), (self.width, self.height), |area| {
            self.draw_on(area, &v)
        })
    }

    /// Renders the map into an in-memory RGB buffer.
    ///
    /// # Errors
    ///
    /// As [`HeatMap::write_png`], without the I/O.
    pub fn render_rgb(&self) -> Result<Vec<u8>, ReportError> {
        let v = self.validate()?;
        render_rgb_with((self.width, self.height), |area| self.draw_on(area, &v))
    }

    fn what(&self) -> String {
        if self.title.is_empty() {
            "heat map".to_string()
        } else {
            format!("heat map '{}'", self.title)
        }
    }

    fn validate(&self) -> Result<Validated, ReportError> {
        check_grid(&self.x, &self.y, &self.z)?;
        let Some(data_range) = finite_range(&self.z) else {
            return Err(ReportError::NoFiniteData { what: self.what() });
        };
        let z_range = match (self.z_range, self.colormap) {
            (Some((lo, hi)), _) => {
                if lo.is_finite() && hi.is_finite() && lo < hi {
                    (lo, hi)
                } else {
                    return Err(ReportError::invalid(
                        "heat map z range",
                        format!("expected finite min < max, got [{lo}, {hi}]"),
                    ));
                }
            }
            (None, ColorMap::Diverging) => {
                let m = data_range.0.abs().max(data_range.1.abs());
                if m > 0.0 {
                    (-m, m)
                } else {
                    (-1.0, 1.0)
                }
            }
            (None, _) => {
                if data_range.1 > data_range.0 {
                    data_range
                } else {
                    pad_range(data_range)
                }
            }
        };
        Ok(Validated {
            x_edges: edges(&self.x),
            y_edges: edges(&self.y),
            z_range,
            any_missing: self.z.iter().any(|v| !v.is_finite()),
        })
    }

    fn draw_on<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        v: &Validated,
    ) -> Result<(), ReportError> {
        let what = self.what();
        let what = what.as_str();
        let area = titled(area, &self.title, 22, what)?;
        let (w, _) = area.dim_in_pixel();
        let (main, bar) = area.split_horizontally(w.saturating_sub(BAR_WIDTH));

        let nx = self.x.len();
        let mut xr = (v.x_edges[0], v.x_edges[nx]);
        let mut yr = (v.y_edges[0], v.y_edges[self.y.len()]);
        if self.equal_aspect {
            let (mw, mh) = main.dim_in_pixel();
            let pw = f64::from(mw.saturating_sub(2 * MARGIN + Y_LABEL_AREA).max(1));
            let ph = f64::from(mh.saturating_sub(2 * MARGIN + X_LABEL_AREA).max(1));
            (xr, yr) = equalize(xr, yr, pw, ph);
        }
        let mut chart = ChartBuilder::on(&main)
            .margin(MARGIN)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
            .map_err(|e| ReportError::plot(what, e))?;
        let x_fmt = tick_formatter(xr);
        let y_fmt = tick_formatter(yr);
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .label_style((FONT_FAMILY, 13))
            .axis_desc_style((FONT_FAMILY, 16))
            .draw()
            .map_err(|e| ReportError::plot(what, e))?;

        let (lo, hi) = v.z_range;
        let cells = self.z.iter().enumerate().map(|(k, &z)| {
            let (j, i) = (k / nx, k % nx);
            let color = if z.is_finite() {
                self.colormap.color((z - lo) / (hi - lo))
            } else {
                NOT_AVAILABLE
            };
            Rectangle::new(
                [
                    (v.x_edges[i], v.y_edges[j]),
                    (v.x_edges[i + 1], v.y_edges[j + 1]),
                ],
                color.to_plotters().filled(),
            )
        });
        chart
            .draw_series(cells)
            .map_err(|e| ReportError::plot(what, e))?;

        let mut labelled = false;
        if v.any_missing {
            labelled = true;
            let na = NOT_AVAILABLE.to_plotters();
            chart
                .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
                .map_err(|e| ReportError::plot(what, e))?
                .label("not available")
                .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 18, y + 6)], na.filled()));
        }
        for c in &self.contours {
            let segments = contour_segments(&self.x, &self.y, &self.z, c.level)?;
            let color = c.color.to_plotters();
            let style = color.stroke_width(2);
            chart
                .draw_series(
                    segments
                        .iter()
                        .map(|s| PathElement::new(vec![s[0], s[1]], style)),
                )
                .map_err(|e| ReportError::plot(what, e))?;
            if !c.label.is_empty() {
                labelled = true;
                chart
                    .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
                    .map_err(|e| ReportError::plot(what, e))?
                    .label(c.label.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style));
            }
        }
        if labelled {
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(160, 160, 160))
                .label_font((FONT_FAMILY, 13))
                .draw()
                .map_err(|e| ReportError::plot(what, e))?;
        }

        self.draw_colorbar(&bar, v.z_range, what)
    }

    fn draw_colorbar<DB: DrawingBackend>(
        &self,
        bar: &DrawingArea<DB, Shift>,
        (lo, hi): (f64, f64),
        what: &str,
    ) -> Result<(), ReportError> {
        let mut chart = ChartBuilder::on(bar)
            .margin(MARGIN)
            .margin_left(2)
            .x_label_area_size(X_LABEL_AREA)
            .right_y_label_area_size(BAR_WIDTH.saturating_sub(45))
            .build_cartesian_2d(0.0..1.0, lo..hi)
            .map_err(|e| ReportError::plot(what, e))?;
        let fmt = tick_formatter((lo, hi));
        chart
            .configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(self.colorbar_label.as_str())
            .y_label_formatter(&fmt)
            .label_style((FONT_FAMILY, 13))
            .axis_desc_style((FONT_FAMILY, 16))
            .draw()
            .map_err(|e| ReportError::plot(what, e))?;
        #[allow(clippy::cast_precision_loss)]
        let step = (hi - lo) / BAR_STEPS as f64;
        let map = self.colormap;
        let boxes = (0..BAR_STEPS).map(|k| {
            #[allow(clippy::cast_precision_loss)]
            let a = lo + step * k as f64;
            let t = (k as f64 + 0.5) / BAR_STEPS as f64;
            Rectangle::new(
                [(0.0, a), (1.0, a + step)],
                map.color(t).to_plotters().filled(),
            )
        });
        chart
            .draw_series(boxes)
            .map_err(|e| ReportError::plot(what, e))?;
        Ok(())
    }
}

fn check_grid(x: &[f64], y: &[f64], z: &[f64]) -> Result<(), ReportError> {
    for (name, c) in [("heat map x", x), ("heat map y", y)] {
        if c.is_empty() {
            return Err(ReportError::invalid(
                name,
                "expected at least one grid centre",
            ));
        }
        if c.iter().any(|v| !v.is_finite()) || c.windows(2).any(|w| w[1] <= w[0]) {
            return Err(ReportError::invalid(
                name,
                "expected finite, strictly increasing grid centres",
            ));
        }
    }
    let expected = x.len().saturating_mul(y.len());
    if z.len() != expected {
        return Err(ReportError::DimensionMismatch {
            what: "heat map z (y.len() * x.len(), row-major)".to_string(),
            expected,
            got: z.len(),
        });
    }
    Ok(())
}

/// Cell edges around centres: midpoints between neighbours, and half a spacing
/// beyond the first and last centre (half a unit for a single centre).
fn edges(c: &[f64]) -> Vec<f64> {
    let n = c.len();
    if n == 1 {
        return vec![c[0] - 0.5, c[0] + 0.5];
    }
    let mut e = Vec::with_capacity(n + 1);
    e.push(c[0] - 0.5 * (c[1] - c[0]));
    e.extend(c.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    e.push(c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]));
    e
}

/// A line segment of a contour, between two points `(x, y)`.
pub type Segment = [(f64, f64); 2];

/// The contour of `z` at `level`, by marching squares over the grid of centres.
///
/// Each square of four neighbouring centres whose values are all finite contributes
/// up to two segments, with end points linearly interpolated along its edges; a
/// value counts as inside when `z >= level`. Saddle squares are resolved by the mean
/// of the four corners. Squares touching a non-finite value contribute nothing, so the
/// contour stops at missing data.
///
/// # Errors
///
/// As the grid checks of [`HeatMap::write_png`]: [`ReportError::InvalidInput`] or
/// [`ReportError::DimensionMismatch`].
///
/// # Examples
///
/// ```
/// // z = x on a 3 x 2 grid: the zero contour is the line x = 0.
/// let segs = agon_reports::contour_segments(
///     &[-1.0, 0.5, 2.0],
///     &[0.0, 1.0],
///     &[-1.0, 0.5, 2.0, -1.0, 0.5, 2.0],
///     0.0,
/// )?;
/// assert_eq!(segs.len(), 1);
/// assert!(segs[0].iter().all(|p| p.0.abs() < 1e-12));
/// # Ok::<(), agon_reports::ReportError>(())
/// ```
pub fn contour_segments(
    x: &[f64],
    y: &[f64],
    z: &[f64],
    level: f64,
) -> Result<Vec<Segment>, ReportError> {
    check_grid(x, y, z)?;
    let nx = x.len();
    let mut out = Vec::new();
    for j in 0..y.len().saturating_sub(1) {
        for i in 0..nx.saturating_sub(1) {
            // Corners counter-clockwise from bottom left.
            let p = [
                (x[i], y[j]),
                (x[i + 1], y[j]),
                (x[i + 1], y[j + 1]),
                (x[i], y[j + 1]),
            ];
            let v = [
                z[j * nx + i],
                z[j * nx + i + 1],
                z[(j + 1) * nx + i + 1],
                z[(j + 1) * nx + i],
            ];
            if v.iter().any(|v| !v.is_finite()) {
                continue;
            }
            let inside = v.map(|v| v >= level);
            // Edge k joins corner k and corner k+1.
            let cross = |k: usize| -> Option<(f64, f64)> {
                let (a, b) = (k, (k + 1) % 4);
                if inside[a] == inside[b] {
                    return None;
                }
                let t = (level - v[a]) / (v[b] - v[a]);
                Some((
                    p[a].0 + t * (p[b].0 - p[a].0),
                    p[a].1 + t * (p[b].1 - p[a].1),
                ))
            };
            let e: Vec<(usize, (f64, f64))> =
                (0..4).filter_map(|k| cross(k).map(|q| (k, q))).collect();
            match e.len() {
                2 => out.push([e[0].1, e[1].1]),
                4 => {
                    let pt = |k: usize| e[k].1;
                    let centre_inside = v.iter().sum::<f64>() / 4.0 >= level;
                    if centre_inside == inside[0] {
                        // Corners 0 and 2 connect through the centre: cut off 1 and 3.
                        out.push([pt(0), pt(1)]);
                        out.push([pt(2), pt(3)]);
                    } else {
                        // Cut off corners 0 and 2.
                        out.push([pt(3), pt(0)]);
                        out.push([pt(1), pt(2)]);
                    }
                }
                _ => {}
            }
        }
    }
    Ok(out)
}
