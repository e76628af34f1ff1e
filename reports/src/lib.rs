//! agon-reports: the figures and tables of an agon design report.
//!
//! - [`LinePlot`], [`PanelPlot`] and [`HeatMap`] draw PNG figures from plain `Vec<f64>`
//!   data, with text in an embedded font (no system fonts needed, see [`ensure_fonts`]).
//! - [`Table`] renders to Markdown, CSV (RFC 4180) and JSON.
//! - [`ReportDir`] stages a whole report directory and swaps it in on
//!   [`ReportDir::commit`]; [`write_atomic`] does the same for a single file.
//! - [`Index`] writes `index.md` and a self-contained `index.html` from [`Section`]s.
//!
//! The crate takes no types of the model crates: callers pass slices and vectors.
#![deny(missing_docs)]

mod error;
mod font;
mod heatmap;
mod index;
mod output;
mod plot;
mod table;

pub use error::ReportError;
pub use font::{ensure_fonts, FONT_FAMILY};
pub use heatmap::{contour_segments, ColorMap, Contour, HeatMap, Segment, NOT_AVAILABLE};
pub use index::{html_escape, Figure, Index, Section};
pub use output::{write_atomic, ReportDir};
pub use plot::{LinePlot, LineStyle, PanelPlot, RefLine, Rgb, Series, PALETTE};
pub use table::{format_significant, Cell, Table, DEFAULT_DIGITS};
