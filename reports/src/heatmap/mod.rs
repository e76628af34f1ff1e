//! Heat maps of a scalar over a rectangular grid, with a colour bar and contours.
//!
//! Made for maps such as the wrench-feasible workspace margin: cells where the value
//! is not available (NaN, or any non-finite value) are drawn light grey, and the level-0
//! contour marks the boundary between feasible and infeasible.
//!
//! - `colormap.rs`: the colour scales; `contour.rs`: contour lines by marching squares;
//! - `grid.rs`: the grid checks and cell edges; `draw.rs`: drawing the map and its
//!   colour bar.

mod colormap;
mod contour;
mod draw;
mod grid;

pub use colormap::{ColorMap, NOT_AVAILABLE};
pub use contour::{contour_segments, Contour, Segment};

use std::path::Path;

use crate::error::ReportError;
use crate::plot::axes::{finite_range, pad_range};
use crate::plot::canvas::{self, axes_setters, figure_name, size_setter};
use crate::plot::style::Rgb;
use grid::{check_grid, edges};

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
    markers: Vec<Marker>,
    colormap: ColorMap,
    z_range: Option<(f64, f64)>,
    equal_aspect: bool,
    width: u32,
    height: u32,
}

/// A marked point of a [`HeatMap`].
#[derive(Debug, Clone, PartialEq)]
struct Marker {
    x: f64,
    y: f64,
    label: String,
}

/// The checked grid: cell edges, the colour scale's range, whether cells lack a value.
pub(crate) struct Validated {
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
            markers: Vec::new(),
            colormap: ColorMap::Viridis,
            z_range: None,
            equal_aspect: false,
            width: 800,
            height: 600,
        }
    }

    axes_setters!();
    size_setter!();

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

    /// Marks the point `(x, y)` with a cross and its legend entry (e.g. a
    /// counterexample, which a coarse grid can miss); a point outside the axes is not
    /// drawn.
    #[must_use]
    pub fn marker(mut self, x: f64, y: f64, label: impl Into<String>) -> Self {
        self.markers.push(Marker {
            x,
            y,
            label: label.into(),
        });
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
        canvas::write_png(self, path.as_ref())
    }

    /// Renders the map into an in-memory RGB buffer.
    ///
    /// # Errors
    ///
    /// As [`HeatMap::write_png`], without the I/O.
    pub fn render_rgb(&self) -> Result<Vec<u8>, ReportError> {
        canvas::render_rgb(self)
    }

    fn what(&self) -> String {
        figure_name(&self.title, "heat map", "heat map")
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
}
