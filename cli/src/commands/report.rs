//! `agon report`: run a design and write its report folder.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;

use crate::Outcome;

/// Arguments of `agon report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// Design file (default: the built-in thesis rig, designs/thesis-rig.toml).
    #[arg(long)]
    design: Option<PathBuf>,
    /// Output folder, replaced as a whole when the report is complete; only a folder
    /// agon wrote (it holds run-info.json), an empty one, or a missing path.
    #[arg(long, default_value = "agon-report")]
    out: PathBuf,
    /// Also replace a non-empty folder that agon did not write (never a file or device).
    #[arg(long)]
    force: bool,
}

/// Runs the command: simulate, check, write. Exit 1 when a checked property fails.
pub fn run(args: &ReportArgs) -> anyhow::Result<Outcome> {
    let dest = agon_reports::Destination::new(&args.out, args.force)
        .map_err(|e| anyhow::anyhow!("--out {e}"))?;
    let design = super::read_design(args.design.as_deref())?;
    if !matches!(design.plan, agon_design::Plan::Stiff) {
        // Decentralized control, the elastic rig's composite law and the chains'
        // laws: their run's samples, summary and figures (the design review of a
        // stiff rig, with its workspace map and paper rows, is the stiff plan's).
        let sim = agon_design::simulate(&design)
            .with_context(|| format!("invalid design {}", design.source))?;
        let dir = agon_reports::write_simulation(&dest, &design.name, &design.source, &sim)?;
        super::out(&format!(
            "design {} ({}): {}
report written to {}
",
            design.name,
            design.source,
            design.plan.name(),
            dir.display()
        ))?;
        return Ok(Outcome::Ok);
    }
    let review = agon_verify::review(&design.setup)
        .with_context(|| format!("invalid design {}", design.source))?;
    let workspace = super::workspace_map(&design)?.map(|map| {
        let caption = agon_reports::workspace_caption(&design);
        (map, caption)
    });
    let report = agon_reports::DesignReport {
        design: &design,
        main: review.main,
        extra: review.extra,
        comparisons: review.comparisons,
        workspace,
    };
    let dir = agon_reports::write_design_report(&dest, &report)?;
    let mut text = String::new();
    macro_rules! line {
        ($($t:tt)*) => {{
            text.push_str(&format!($($t)*));
            text.push('\n');
        }};
    }
    line!("design {} ({})", design.name, design.source);
    for sc in std::iter::once(&report.main).chain(&report.extra) {
        let s = &sc.check.summary;
        line!("{}: {}", sc.title, sc.run.end.reason);
        line!(
            "  radial error inside {:.2} mm from {}; mean radius {}; max |V| {:.2} V; torques [{:.4}, {:.4}] N m; min tension {:.3} N",
            1e3 * s.settle_band,
            s.radial_settle_time
                .map(|t| format!("{:.1} ms", 1e3 * t))
                .unwrap_or_else(|| "never".into()),
            if s.steady_radius.is_finite() {
                format!("{:.4} cm", 1e2 * s.steady_radius)
            } else {
                "none (not a circle)".into()
            },
            s.max_abs_voltage,
            s.torque_range[0],
            s.torque_range[1],
            s.min_tension
        );
        for p in &sc.check.properties {
            let mark = if p.holds { "holds" } else { "FAILS" };
            if p.worst.is_finite() && p.at_t.is_finite() {
                line!(
                    "  {mark}: {} (worst {:.6e} at t = {:.4} s, #{}, q = ({:.5}, {:.5}))",
                    p.statement,
                    p.worst,
                    p.at_t,
                    p.index + 1,
                    p.at_q[0],
                    p.at_q[1]
                );
            } else {
                // Nothing was sampled for this property (e.g. no allocation calls).
                line!("  {mark}: {} (no sample to evaluate)", p.statement);
            }
        }
    }
    line!("paper vs ours:");
    for c in &report.comparisons {
        let mark = if c.agrees { "agrees" } else { "differs" };
        line!(
            "  {} {}: paper \"{}\", ours {} ({mark})",
            c.id,
            c.quantity,
            c.paper,
            c.ours
        );
    }
    line!("report written to {}", dir.display());
    super::out(&text)?;
    Ok(if report.main.check.all_hold() {
        Outcome::Ok
    } else {
        Outcome::PropertyFails
    })
}
