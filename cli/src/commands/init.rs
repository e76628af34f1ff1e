//! `agon init`: write a commented design file to start from.

use std::path::PathBuf;

use clap::Args;

use crate::Outcome;

/// Arguments of `agon init`.
#[derive(Debug, Args)]
pub struct InitArgs {
    /// The shipped design to start from (one of designs/*.toml, without `.toml`).
    #[arg(long, default_value = "thesis-rig")]
    preset: String,
    /// Where to write it (default: standard output). An existing file is kept unless
    /// `--force` is given.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Replace an existing file at `--out`.
    #[arg(long)]
    force: bool,
}

/// Runs the command.
pub fn run(args: &InitArgs) -> anyhow::Result<Outcome> {
    let Some(text) = agon_design::design_preset(&args.preset) else {
        anyhow::bail!(
            "--preset: unknown design \"{}\": expected one of {}",
            args.preset,
            agon_design::design_preset_names()
        );
    };
    match &args.out {
        None => super::out(text)?,
        Some(path) => {
            if path.exists() && !args.force {
                anyhow::bail!(
                    "--out {}: exists; agon init does not replace a file (give --force to replace it)",
                    path.display()
                );
            }
            if path.is_dir() {
                anyhow::bail!(
                    "--out {}: is a folder; expected a file name",
                    path.display()
                );
            }
            agon_reports::write_atomic(path, text.as_bytes())
                .map_err(|e| anyhow::anyhow!("--out {e}"))?;
            super::out(&format!(
                "wrote {} (preset {}); check it with `agon verify {}`\n",
                path.display(),
                args.preset,
                path.display()
            ))?;
        }
    }
    Ok(Outcome::Ok)
}
