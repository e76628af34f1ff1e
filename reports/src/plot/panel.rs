//! Figures of several line plots in a grid of panels, optionally over one shared x range.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::ReportError;

use super::axes::{pad_range, Bounds};
use super::canvas::{self, size_setter, titled, Figure, MAX_PIXELS, PANEL_TITLE_SIZE, TITLE_SIZE};
use super::line::LinePlot;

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

    size_setter!();

    /// The image size in pixels, `(width, height)`.
    pub fn dimensions(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// Renders the figure and writes it as a PNG file (atomically).
    ///
    /// # Errors
    ///
    /// As [`LinePlot::write_png`] for any panel; [`ReportError::DimensionMismatch`] if
    /// there are more plots than `rows * cols`; [`ReportError::InvalidInput`] if there
    /// are no plots or the grid is empty.
    pub fn write_png(&self, path: impl AsRef<Path>) -> Result<(), ReportError> {
        canvas::write_png(self, path.as_ref())
    }

    /// Renders the figure into an in-memory RGB buffer.
    ///
    /// # Errors
    ///
    /// As [`PanelPlot::write_png`], without the I/O.
    pub fn render_rgb(&self) -> Result<Vec<u8>, ReportError> {
        canvas::render_rgb(self)
    }
}

/// Validated panel bounds and the shared x range, if any.
pub(crate) struct Prepared {
    bounds: Vec<Bounds>,
    shared: Option<(f64, f64)>,
}

impl Figure for PanelPlot {
    type Prepared = Prepared;

    fn draw(
        &self,
        area: &DrawingArea<BitMapBackend<'_>, Shift>,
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

    fn pixels(&self) -> (u32, u32) {
        (self.width, self.height)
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
}
