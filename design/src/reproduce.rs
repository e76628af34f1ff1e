//! `agon reproduce`: every experiment row of docs/experiments.md from the shipped
//! designs (compiled in, [`crate::DESIGN_PRESETS`]), the paper's claim beside ours.

use std::path::Path;

use agon_verify::reproduce::{y12_row, y13_row, y1_rows, y2_row, y4_row};
use agon_verify::{check_run, run_closed_loop, ClosedLoopRun, LoopCheck, ReproRow};

use crate::design::Design;
use crate::error::DesignError;
use crate::presets::design_preset;

/// Why a row could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum ReproduceError {
    /// A row names a design that is not compiled in (a bug: the presets are tested).
    #[error("shipped design {0} is not compiled in")]
    Missing(String),
    /// A shipped design does not load (a bug: the presets are tested).
    #[error("shipped design {name}: {source}")]
    Design {
        /// Its preset name.
        name: String,
        /// The error.
        #[source]
        source: Box<DesignError>,
    },
    /// A run failed.
    #[error("shipped design {name}: {source}")]
    Run {
        /// Its preset name.
        name: String,
        /// The error.
        #[source]
        source: Box<agon_verify::VerifyError>,
    },
}

/// A shipped design by preset name.
///
/// # Errors
/// [`ReproduceError::Design`] if it is missing or does not load.
pub fn shipped(name: &str) -> Result<Design, ReproduceError> {
    let text = design_preset(name).ok_or_else(|| ReproduceError::Missing(name.into()))?;
    Design::from_toml_str(text, &format!("designs/{name}.toml"), Path::new(".")).map_err(|e| {
        ReproduceError::Design {
            name: name.into(),
            source: Box::new(e),
        }
    })
}

/// Runs a shipped stiff-rig design and checks its run (the Y1 settling band).
fn run(name: &str) -> Result<(ClosedLoopRun, LoopCheck, Design), ReproduceError> {
    let d = shipped(name)?;
    let r = run_closed_loop(&d.setup).map_err(|e| ReproduceError::Run {
        name: name.into(),
        source: Box::new(e),
    })?;
    let c = check_run(&r, agon_verify::experiments::Y1_SETTLE_BAND);
    Ok((r, c, d))
}

/// Every row, in the order of docs/experiments.md; `progress` is called with each
/// experiment id as it starts.
///
/// # Errors
/// A shipped design that does not load or run.
pub fn reproduce(progress: &dyn Fn(&str)) -> Result<Vec<ReproRow>, ReproduceError> {
    let mut rows = Vec::new();
    progress("Y1");
    let (rb, cb, _) = run("y1-thesis-bias")?;
    let (rq, cq, y1) = run("y1-computed-torque")?;
    rows.extend(y1_rows((&rb, &cb), (&rq, &cq)));
    progress("Y2");
    let (_, c2, _) = run("y2-mass-error")?;
    rows.push(y2_row(&c2));
    progress("Y4");
    let (_, c4, _) = run("y4-pd-plus")?;
    rows.push(y4_row(&c4, &cq));
    progress("Y12");
    let g = &y1.setup.controller.gains;
    rows.push(y12_row(g.kp, g.kv));
    progress("Y13");
    let (_, c13, _) = run("y13-step")?;
    rows.push(y13_row(&c13));
    Ok(rows)
}
