//! agon-reports: the figures and tables of an agon design report.
//!
//! - [`LinePlot`], [`PanelPlot`] and [`HeatMap`] draw PNG figures from plain `Vec<f64>`
//!   data, with text in an embedded font (no system fonts needed, see [`ensure_fonts`]).
//! - [`Table`] renders to Markdown, CSV (RFC 4180) and JSON.
//! - [`ReportDir`] stages a whole report directory and swaps it in on
//!   [`ReportDir::commit`]; [`write_atomic`] does the same for a single file.
//! - [`Index`] writes `index.md` and a self-contained `index.html` from [`Section`]s.
//!
//! The drawing and table types take plain slices and vectors; [`write_design_report`]
//! assembles them for the runs `agon-verify` made and checked; this crate runs nothing.
#![deny(missing_docs)]
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

mod design_report;
mod error;
mod font;
mod heatmap;
mod index;
mod output;
mod plot;
mod simulation_page;
mod synthesis_page;
mod table;
mod table_files;
mod verification_page;
mod workspace_page;

pub use design_report::{
    comparison_section, plant_section, stiff_run_sections, workspace_map_section,
    write_design_report, DesignReport,
};
pub use error::{io_cause, ReportError};
pub use font::{ensure_fonts, FONT_FAMILY};
pub use heatmap::{contour_segments, ColorMap, Contour, HeatMap, Segment, NOT_AVAILABLE};
pub use index::{html_escape, Figure, Index, Section};
pub use output::{abandon_staging, utc_now, write_atomic, Destination, ReportDir, RUN_INFO};
pub use plot::{LinePlot, LineStyle, PanelPlot, RefLine, Rgb, Series, PALETTE};
pub use simulation_page::{render_simulation_figure, simulation_section, write_simulation};
pub use synthesis_page::{synthesis_section, POLES_TABLE};
pub use table::{format_significant, Cell, Table, DEFAULT_DIGITS};
pub use table_files::{table_slug, write_section_tables};
pub use verification_page::{
    counterexample_table, is_baseline, margin_heat_map, margin_map_name, property_label,
    property_tags, verdict_table, verification_sections, write_margin_maps, VerificationRun,
    MARGIN_MAP_SIZE, VERDICT_COLUMNS, VERDICT_TABLE,
};
pub use workspace_page::{workspace_caption, write_workspace_map};
