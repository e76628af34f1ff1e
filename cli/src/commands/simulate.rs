//! `agon simulate`: run a design's closed loop and write its samples, summary and figures.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;

use crate::Outcome;

/// Arguments of `agon simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Design file (default: the built-in thesis rig, designs/thesis-rig.toml).
    design: Option<PathBuf>,
    /// Output folder (timeseries.csv, summary.json, figures, index.html), replaced as a
    /// whole when the run is written; only a folder agon wrote, an empty one, or a
    /// missing path.
    #[arg(long, default_value = "agon-simulation")]
    out: PathBuf,
    /// Also replace a non-empty folder that agon did not write (never a file or device).
    #[arg(long)]
    force: bool,
}

/// Runs the command. Exit 0 when the run is written (a run that diverges or leaves
/// the workspace is a result, said in the summary), 2 for bad input.
pub fn run(args: &SimulateArgs) -> anyhow::Result<Outcome> {
    let dest = agon_reports::Destination::new(&args.out, args.force)
        .map_err(|e| anyhow::anyhow!("--out {e}"))?;
    let design = super::read_design(args.design.as_deref())?;
    let sim = agon_design::simulate(&design)
        .with_context(|| format!("invalid design {}", design.source))?;
    let dir = agon_reports::write_simulation(&dest, &design.name, &design.source, &sim)?;
    let s = &sim.summary;
    let mut text = format!("design {} ({})\n", design.name, design.source);
    for k in [
        "run_end",
        "settling_time_s",
        "radial_error_after_settling_m",
        "min_tension_n",
        "torque_range_nm",
        "max_abs_voltage_v",
    ] {
        if let Some(v) = s.get(k) {
            text.push_str(&format!("  {k}: {v}\n"));
        }
    }
    text.push_str(&format!("wrote {}\n", dir.display()));
    super::out(&text)?;
    Ok(Outcome::Ok)
}
