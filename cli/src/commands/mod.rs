//! One module per subcommand.

pub mod allocate;
pub mod gains;
pub mod init;
pub mod input;
pub mod linear;
pub mod lmi;
pub mod observer;
pub mod plant_eval;
pub mod report;
pub mod report_verify;
pub mod reproduce;
pub mod simulate;
pub mod verify;
pub mod verify_certify;
pub mod verify_maps;
pub mod workspace;

/// `--tip LINK` and `--lock JOINT=VALUE` for a `.urdf` model (`--model`).
#[derive(Debug, Default, clap::Args)]
pub struct UrdfArgs {
    /// For a .urdf model: the link whose frame origin is the output point (default: the
    /// leaf at the end of the path with the most moving joints).
    #[arg(long, value_name = "LINK")]
    pub tip: Option<String>,
    /// For a .urdf model: lock a moving joint off the path to the tip at VALUE (rad or
    /// m); repeatable. Unlisted side joints are locked at 0 within their limits.
    #[arg(long, value_name = "JOINT=VALUE", allow_hyphen_values = true)]
    pub lock: Vec<String>,
}

impl UrdfArgs {
    /// The model options these flags give.
    ///
    /// # Errors
    /// A `--lock` that is not `JOINT=VALUE` with a finite number.
    pub fn options(&self) -> anyhow::Result<agon_design::ModelOptions> {
        let mut locked = Vec::with_capacity(self.lock.len());
        for l in &self.lock {
            let Some((joint, value)) = l.split_once('=') else {
                anyhow::bail!("--lock {l}: expected JOINT=VALUE, e.g. --lock finger_joint1=0.02");
            };
            let v = match value.trim().parse::<f64>() {
                Ok(v) if v.is_finite() => v,
                _ => {
                    anyhow::bail!("--lock {l}: expected a finite number after '=', got \"{value}\"")
                }
            };
            locked.push((joint.trim().to_string(), v));
        }
        Ok(agon_design::ModelOptions {
            tip_link: self.tip.clone(),
            locked,
        })
    }

    /// Whether any flag was given.
    pub fn given(&self) -> bool {
        self.tip.is_some() || !self.lock.is_empty()
    }
}

/// Prints the URDF loader's warnings on stderr, one `agon: warning: FILE:LINE: ...` each.
pub fn print_warnings(warnings: &[agon_plant::chain::UrdfWarning]) {
    for w in warnings {
        eprintln!("agon: warning: {w}");
    }
}

/// Writes `text` to stdout; a closed pipe (`agon ... | head`) ends output quietly.
pub fn out(text: &str) -> anyhow::Result<()> {
    use std::io::Write;
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(stdout_failed(&e)),
        Ok(()) => Ok(()),
    }
}

pub use agon_reports::io_cause;

/// A failed write to standard output (not a closed pipe), named as such: the one
/// message every command gives, e.g. on a full disk.
pub fn stdout_failed(e: &std::io::Error) -> anyhow::Error {
    anyhow::anyhow!(
        "standard output: cannot write ({}); the command's result was not printed",
        io_cause(e)
    )
}

/// Formats a number for a human-readable table: 10 significant digits.
pub fn num(v: f64) -> String {
    agon_reports::format_significant(v, 10)
}

/// Parses `1.0,2,-3e-2` into numbers; `what` names the flag in the error.
pub fn parse_list(what: &str, s: &str) -> anyhow::Result<Vec<f64>> {
    if s.trim().is_empty() {
        return Ok(Vec::new());
    }
    s.split(',')
        .map(|t| {
            let t = t.trim();
            let v: f64 = t
                .parse()
                .map_err(|_| anyhow::anyhow!("{what}: \"{t}\" is not a number (expected comma-separated numbers, e.g. 0.01,0.02)"))?;
            if !v.is_finite() {
                anyhow::bail!("{what}: {t} is not finite (expected finite numbers)");
            }
            Ok(v)
        })
        .collect()
}

/// How a table is printed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum TableFormat {
    /// A Markdown table.
    Markdown,
    /// CSV (RFC 4180).
    Csv,
    /// JSON (the command's own keys).
    Json,
}

/// Prints a table of text cells in `format`; JSON prints `json` instead.
pub fn emit(
    title: &str,
    columns: &[&str],
    rows: &[Vec<String>],
    json: &serde_json::Value,
    format: TableFormat,
) -> anyhow::Result<()> {
    match format {
        TableFormat::Json => out(&format!("{}\n", serde_json::to_string_pretty(json)?))?,
        TableFormat::Markdown | TableFormat::Csv => {
            let cells = rows
                .iter()
                .map(|r| {
                    r.iter()
                        .map(|c| agon_reports::Cell::Text(c.clone()))
                        .collect()
                })
                .collect();
            let t = agon_reports::Table::from_rows(title, columns.iter().copied(), cells)?;
            if format == TableFormat::Csv {
                out(&t.to_csv())?;
            } else {
                out(&format!("{}\n", t.to_markdown()))?;
            }
        }
    }
    Ok(())
}

/// The design `--design` names, or the built-in thesis rig without one.
///
/// # Errors
/// The file's [`agon_design::DesignError`] (file, key, line).
pub(crate) fn read_design(path: Option<&std::path::Path>) -> anyhow::Result<agon_design::Design> {
    Ok(match path {
        Some(p) => {
            let d = agon_design::Design::from_file(p)?;
            print_warnings(&d.warnings);
            d
        }
        None => agon_design::Design::thesis_rig()?,
    })
}

/// The design's wrench-feasible workspace map (`None` when its plant or bounds have
/// none); its errors are placed under `[workspace]`.
///
/// # Errors
/// The map's synthesis error.
pub(crate) fn workspace_map(
    design: &agon_design::Design,
) -> anyhow::Result<Option<agon_synth::WrenchFeasibleMap>> {
    use anyhow::Context;
    design.workspace_map().context("[workspace]")
}
