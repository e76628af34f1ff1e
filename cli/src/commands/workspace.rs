//! `agon workspace`: the wrench-feasible workspace grid as CSV and PNG.

use std::path::PathBuf;

use clap::Args;

use super::out;
use crate::Outcome;

/// Arguments of `agon workspace`.
#[derive(Debug, Args)]
pub struct WorkspaceArgs {
    /// Design file (default: the built-in thesis rig); its [workspace] table gives the wrench set.
    #[arg(long)]
    design: Option<PathBuf>,
    /// Output folder for workspace.csv and workspace.png (replaced whole; only a folder
    /// agon wrote, an empty one, or a missing path).
    #[arg(long, default_value = "agon-workspace")]
    out: PathBuf,
    /// Also replace a non-empty folder that agon did not write (never a file or device).
    #[arg(long)]
    force: bool,
}

/// Runs the command.
pub fn run(args: &WorkspaceArgs) -> anyhow::Result<Outcome> {
    let dest = agon_reports::Destination::new(&args.out, args.force)
        .map_err(|e| anyhow::anyhow!("--out {e}"))?;
    let design = super::read_design(args.design.as_deref())?;
    let map = super::workspace_map(&design)?.ok_or_else(|| agon_reports::ReportError::InvalidInput {
            what: format!("{}: controller.torque_max", design.source),
            reason: "the wrench-feasible workspace needs a stiff tendon rig and a finite torque_max (N m)".into(),
        })?;
    let dir = agon_reports::write_workspace_map(&design, &map, &dest)?;
    out(&format!(
        "wrench-feasible workspace of {} written to {}\n",
        design.name,
        dir.display()
    ))?;
    Ok(Outcome::Ok)
}
