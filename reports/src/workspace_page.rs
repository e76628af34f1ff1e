//! The wrench-feasible workspace page: the words for a design's force set, and the
//! folder `agon workspace` writes.

use std::path::PathBuf;

use agon_design::Design;
use agon_synth::{WrenchFeasibleMap, WrenchSet};

use crate::design_report::workspace_section;
use crate::error::ReportError;
use crate::index::Index;
use crate::output::{Destination, ReportDir};

/// What the design's workspace map shows, in one sentence: the force set and the
/// torque bounds.
pub fn workspace_caption(design: &Design) -> String {
    let [t_min, t_max] = design.setup.controller.torque_bounds;
    format!(
        "Required net forces: {}; motor torques in [{t_min}, {t_max}] N m (tensions T / r).",
        describe(&design.workspace.wrench)
    )
}

fn describe(set: &WrenchSet) -> String {
    match set {
        WrenchSet::Box { fx, fy } => {
            format!(
                "the box Fx in [{}, {}] N, Fy in [{}, {}] N",
                fx[0], fx[1], fy[0], fy[1]
            )
        }
        WrenchSet::Disk { center, radius } => {
            format!(
                "the disk of radius {radius} N about ({}, {}) N",
                center[0], center[1]
            )
        }
        WrenchSet::List(l) => format!(
            "{} forces along the reference trajectory (m qdd_d)",
            l.len()
        ),
    }
}

/// Writes the design's wrench-feasible workspace `map` to the folder `out`:
/// `workspace.csv` (x, y, margin, feasible), `workspace.png` and `index.md`/`index.html`.
///
/// # Errors
/// Drawing and I/O failures.
pub fn write_workspace_map(
    design: &Design,
    map: &WrenchFeasibleMap,
    out: &Destination,
) -> Result<PathBuf, ReportError> {
    let dir = ReportDir::create(out)?;
    let section = workspace_section(&dir, map, &workspace_caption(design))?;
    Index::new(format!("agon wrench-feasible workspace: {}", design.name))
        .section(section)
        .write_to(&dir)?;
    dir.commit()
}
