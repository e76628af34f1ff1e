//! Line plots and stacked multi-panel figures, written as PNG.
//!
//! Data come in as plain `Vec<f64>`; non-finite points are skipped (a line is broken
//! at them), and axis ranges are chosen automatically with a small margin.
//!
//! - `style.rs`: colours, line styles, series and reference lines.
//! - `line.rs`: [`LinePlot`]; `panel.rs`: [`PanelPlot`].
//! - `axes.rs`: data bounds, padding, equal aspect, tick labels.
//! - `canvas.rs`: what every figure shares (also [`crate::HeatMap`]): layout, title,
//!   legend, the PNG and in-memory renderers.

pub(crate) mod axes;
pub(crate) mod canvas;
mod line;
mod panel;
pub(crate) mod style;

pub use line::LinePlot;
pub use panel::PanelPlot;
pub use style::{LineStyle, RefLine, Rgb, Series, PALETTE};
