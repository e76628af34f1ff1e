//! `agon report`: run a design and write its report folder.

use std::path::PathBuf;

use clap::Args;

use crate::Outcome;

/// Arguments of `agon report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// Design file (default: the built-in thesis rig, designs/thesis-rig.toml).
    #[arg(long)]
    design: Option<PathBuf>,
    /// Output folder.
    #[arg(long, default_value = "agon-report")]
    out: PathBuf,
}

/// Runs the command.
pub fn run(args: &ReportArgs) -> anyhow::Result<Outcome> {
    let design = match &args.design {
        Some(p) => agon_synth::Design::from_file(p)?,
        None => agon_synth::Design::thesis_rig()?,
    };
    anyhow::bail!(
        "report for {} to {}: the simulation pipeline is not wired in yet",
        design.name,
        args.out.display()
    )
}
