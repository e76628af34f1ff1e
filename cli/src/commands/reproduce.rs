//! `agon reproduce`: every experiment row of docs/experiments.md, paper vs ours.

use std::path::PathBuf;

use clap::Args;

use crate::Outcome;

/// Arguments of `agon reproduce`.
#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Print JSON: `{"rows": [{"id", "claim", "paper", "ours", "holds", "expected",
    /// "design", "note"}, ..]}`.
    #[arg(long)]
    json: bool,
    /// Also write reproduce.md and reproduce.json into this folder (replaced whole;
    /// only a folder agon wrote, an empty one, or a missing path).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Also replace a non-empty folder that agon did not write.
    #[arg(long)]
    force: bool,
}

/// Runs the command: exit 0 when every row comes out as expected (a claim that holds,
/// or a difference the row explains), 1 otherwise.
pub fn run(args: &ReproduceArgs) -> anyhow::Result<Outcome> {
    let dest = match &args.out {
        Some(p) => Some(
            agon_reports::Destination::new(p, args.force)
                .map_err(|e| anyhow::anyhow!("--out {e}"))?,
        ),
        None => None,
    };
    let rows = reproduce_with_progress()?;
    let json = serde_json::to_string_pretty(&serde_json::json!({ "rows": rows }))?;
    let md = format!(
        "# Paper vs ours\n\nEvery row of docs/experiments.md, from the shipped designs under designs/.\n\n{}",
        agon_verify::rows_markdown(&rows)
    );
    if let Some(dest) = &dest {
        let dir = agon_reports::ReportDir::create(dest)?;
        dir.write("reproduce.md", md.as_bytes())?;
        dir.write("reproduce.json", json.as_bytes())?;
        dir.commit()?;
    }
    if args.json {
        super::out(&format!("{json}\n"))?;
    } else {
        super::out(&md)?;
    }
    Ok(if rows.iter().all(|r| r.as_expected()) {
        Outcome::Ok
    } else {
        Outcome::PropertyFails
    })
}

/// Every row of `agon reproduce`, naming each experiment on stderr while it runs when
/// stderr is a terminal (shared by `agon reproduce` and `agon report --all`).
pub(crate) fn reproduce_with_progress() -> anyhow::Result<Vec<agon_verify::ReproRow>> {
    let rows = agon_design::reproduce::reproduce(&|id| {
        if std::io::IsTerminal::is_terminal(&std::io::stderr()) {
            eprint!("\rreproducing {id}...   ");
        }
    })?;
    if std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        eprint!("\r                      \r");
    }
    Ok(rows)
}
