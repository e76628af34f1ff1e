//! `agon report`: run a design through the report's stages and write its folder.
//!
//! The report is a list of stages, each producing sections of the index or an error:
//! `plant` (the design's parameters), `synthesis` (gain tables, the observer and its
//! certificate, pole maps: `agon_design::synthesis`), `simulation` (the closed-loop
//! runs, their figures and checked properties), `verification` (every property's verdict as
//! `agon verify DESIGN` gives it, margin maps, counterexamples: report_verify.rs),
//! `workspace` (the wrench-feasible map, tendon rigs with a `[workspace]` request) and
//! `reproduction` (the papers' rows for the design). A stage that does not apply to a
//! plan is not run. A stage that fails becomes a section "<stage>: failed" with its
//! error; the other stages stay, the folder is still written (replaced whole) and the
//! command exits 3. Otherwise it exits 1 when a checked property of the design's own
//! run fails, else 0: the verification verdicts are stated, not gated on (the default
//! design's static bounds fail over the whole workspace by design of that check, and
//! `agon verify DESIGN`, which gives the same verdicts, is the CI gate). The title block (first section) and
//! `run-info.json` say which design (path and SHA-256 of its text), toolkit version,
//! date, seed and each stage's wall time; nothing else in the folder depends on the
//! clock, so two runs of one design give byte-identical tables and figures.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context;
use clap::Args;

use agon_reports::{ReportDir, Section};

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
    /// Report every shipped design (designs/, one sub-folder each) and the whole
    /// paper-vs-ours table of `agon reproduce` in the top index.
    #[arg(long, conflicts_with = "design")]
    all: bool,
}

/// A stage of the report, in the order the index shows them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Stage {
    /// The design's parameters.
    Plant,
    /// Its gains and pole maps.
    Synthesis,
    /// The closed-loop runs: figures, data files, checked properties.
    Simulation,
    /// `agon verify`'s verdicts, margin maps and counterexamples.
    Verification,
    /// The wrench-feasible workspace map.
    Workspace,
    /// The papers' claims against our runs.
    Reproduction,
}

impl Stage {
    fn name(self) -> &'static str {
        match self {
            Stage::Plant => "plant",
            Stage::Synthesis => "synthesis",
            Stage::Simulation => "simulation",
            Stage::Verification => "verification",
            Stage::Workspace => "workspace",
            Stage::Reproduction => "reproduction",
        }
    }

    /// The stages that apply to `design`'s plan, in order (`rows`: the papers' rows
    /// are known, so every plan gets a reproduction stage).
    fn for_design(design: &agon_design::Design, rows: bool) -> Vec<Stage> {
        if rows && !matches!(design.plan, agon_design::Plan::Stiff) {
            vec![
                Stage::Plant,
                Stage::Synthesis,
                Stage::Simulation,
                Stage::Verification,
                Stage::Reproduction,
            ]
        } else if matches!(design.plan, agon_design::Plan::Stiff) {
            vec![
                Stage::Plant,
                Stage::Synthesis,
                Stage::Simulation,
                Stage::Verification,
                Stage::Workspace,
                Stage::Reproduction,
            ]
        } else {
            vec![
                Stage::Plant,
                Stage::Synthesis,
                Stage::Simulation,
                Stage::Verification,
            ]
        }
    }
}

/// What the stages share: the design, the folder being staged, and the stiff rig's
/// review (its runs feed the simulation and reproduction stages).
struct Shared<'a> {
    design: &'a agon_design::Design,
    dir: &'a ReportDir,
    comparisons: Option<Vec<agon_verify::PaperComparison>>,
    /// The rows of `agon reproduce` (with `--all`), of every design.
    rows: Option<&'a [agon_verify::ReproRow]>,
    /// Whether the design's own run satisfies every checked property.
    properties_hold: bool,
    /// Lines for standard output.
    text: String,
}

/// What one design's report came to.
struct Written {
    /// Names of the stages that failed.
    failed: Vec<&'static str>,
    /// Whether every checked property of the design's own run holds.
    properties_hold: bool,
    /// Lines for standard output.
    text: String,
}

impl Written {
    fn outcome(&self) -> Outcome {
        if !self.failed.is_empty() {
            Outcome::StageFailed
        } else if self.properties_hold {
            Outcome::Ok
        } else {
            Outcome::PropertyFails
        }
    }
}

/// Runs the command: every stage, then the title block, tables and index. Exit 1 when
/// a checked property fails, 3 when a stage failed (its section says why).
pub fn run(args: &ReportArgs) -> anyhow::Result<Outcome> {
    let dest = agon_reports::Destination::new(&args.out, args.force)
        .map_err(|e| anyhow::anyhow!("--out {e}"))?;
    if args.all {
        return run_all(&dest);
    }
    let design = super::read_design(args.design.as_deref())?;
    let text = design_text(args.design.as_deref())?;
    let dir = ReportDir::create(&dest)?;
    let written = write_report(&dir, &design, &text, None)?;
    let path = dir.commit()?;
    let mut out = written.text.clone();
    if !written.failed.is_empty() {
        out.push_str(&format!("failed stages: {}\n", written.failed.join(", ")));
    }
    out.push_str(&format!("report written to {}\n", path.display()));
    super::out(&out)?;
    Ok(written.outcome())
}

/// `--all`: the rows of `agon reproduce`, then one report per shipped design in its
/// own sub-folder (each with the rows that come from it), and a top index with the
/// whole table; the whole folder is replaced at once.
fn run_all(dest: &agon_reports::Destination) -> anyhow::Result<Outcome> {
    let rows = super::reproduce::reproduce_with_progress()?;
    let dir = ReportDir::create(dest)?;
    let mut designs = Vec::new();
    let mut worst = Outcome::Ok;
    let mut out = String::new();
    for (name, text) in agon_design::DESIGN_PRESETS {
        let design = agon_design::reproduce::shipped(name)?;
        // A sub-folder staged and committed inside the top folder's staging folder.
        let sub = agon_reports::Destination::new(dir.path().join(name), false)
            .map_err(|e| anyhow::anyhow!("{name}: {e}"))?;
        let subdir = ReportDir::create(&sub)?;
        let written = write_report(&subdir, &design, text, Some(&rows))?;
        subdir.commit()?;
        let status = if !written.failed.is_empty() {
            format!("failed stages: {}", written.failed.join(", "))
        } else if written.properties_hold {
            "ok".to_string()
        } else {
            "a checked property fails".to_string()
        };
        out.push_str(&format!("{name}: {status}\n"));
        worst = match (worst, written.outcome()) {
            (Outcome::StageFailed, _) | (_, Outcome::StageFailed) => Outcome::StageFailed,
            (Outcome::PropertyFails, _) | (_, Outcome::PropertyFails) => Outcome::PropertyFails,
            _ => Outcome::Ok,
        };
        designs.push(vec![
            agon_reports::Cell::from(*name),
            agon_reports::Cell::Text(format!("{name}/index.html")),
            agon_reports::Cell::Text(status),
        ]);
    }
    let mut sections = vec![
        Section::new("Designs")
            .paragraph("One report per shipped design (designs/ in the agon repository), each in its own folder.")
            .table(agon_reports::Table::from_rows(
                "Shipped designs",
                ["design", "report", "status"],
                designs,
            )?),
        Section::new("Reproduction")
            .paragraph("Every row of docs/experiments.md from the shipped designs, as agon reproduce gives it: the paper's claim beside ours; expected = false where our model cannot give the paper's result and the note says why.")
            .table(repro_table(
                "Paper vs ours: every experiment",
                &rows.iter().collect::<Vec<_>>(),
            )?),
    ];
    agon_reports::write_section_tables(&dir, &mut sections)?;
    let mut index = agon_reports::Index::new("agon design reports: every shipped design");
    for s in sections {
        index = index.section(s);
    }
    index.write_to(&dir)?;
    let path = dir.commit()?;
    out.push_str(&format!("reports written to {}\n", path.display()));
    super::out(&out)?;
    Ok(worst)
}

/// The rows of `agon reproduce` as a table.
fn repro_table(
    title: &str,
    rows: &[&agon_verify::ReproRow],
) -> anyhow::Result<agon_reports::Table> {
    use agon_reports::Cell;
    let cells = rows
        .iter()
        .map(|r| {
            vec![
                Cell::from(r.id.as_str()),
                Cell::from(r.claim.as_str()),
                Cell::from(r.paper.as_str()),
                Cell::from(r.ours.as_str()),
                Cell::from(if r.holds { "yes" } else { "no" }),
                Cell::from(if r.expected { "yes" } else { "no" }),
                Cell::from(r.design.as_str()),
                Cell::from(r.note.as_str()),
            ]
        })
        .collect();
    Ok(agon_reports::Table::from_rows(
        title,
        [
            "id", "claim", "paper", "ours", "holds", "expected", "design", "note",
        ],
        cells,
    )?)
}

/// Whether row `r` is computed from design `name` (its `design` field lists the
/// shipped designs, comma-separated).
fn row_of(r: &agon_verify::ReproRow, name: &str) -> bool {
    r.design.split(',').any(|d| d.trim() == name)
}

/// Runs every stage of `design` into `dir` (not committed) and writes its title block,
/// tables, index and `run-info.json`.
fn write_report(
    dir: &ReportDir,
    design: &agon_design::Design,
    text: &str,
    rows: Option<&[agon_verify::ReproRow]>,
) -> anyhow::Result<Written> {
    let stages = Stage::for_design(design, rows.is_some());
    let bar = progress_bar(stages.len());
    let mut cx = Shared {
        design,
        dir,
        comparisons: None,
        rows,
        properties_hold: true,
        text: format!("design {} ({})\n", design.name, design.source),
    };
    let mut sections = Vec::new();
    let mut times: Vec<(&'static str, f64, bool)> = Vec::new();
    for stage in stages {
        if let Some(b) = &bar {
            b.set_message(stage.name());
        }
        let t0 = Instant::now();
        let result = run_stage(stage, &mut cx);
        let ok = result.is_ok();
        match result {
            Ok(s) => sections.extend(s),
            Err(e) => {
                let msg = format!("{e:#}");
                eprintln!("agon: stage {} failed: {msg}", stage.name());
                sections.push(
                    Section::new(format!("{}: failed", stage.name()))
                        .paragraph(format!("The {} stage failed: {msg}", stage.name())),
                );
            }
        }
        times.push((stage.name(), t0.elapsed().as_secs_f64(), ok));
        if let Some(b) = &bar {
            b.inc(1);
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    agon_reports::write_section_tables(dir, &mut sections)?;
    let seed = design
        .verify
        .seed
        .unwrap_or(agon_verify::SampleOptions::default().seed);
    let info = RunInfo {
        design_file: design.source.clone(),
        sha256: sha256_hex(text.as_bytes()),
        version: env!("CARGO_PKG_VERSION"),
        written_utc: agon_reports::utc_now(),
        seed,
        stages: times,
    };
    let mut index = agon_reports::Index::new(format!("agon design report: {}", design.name))
        .section(info.title_section());
    for s in sections {
        index = index.section(s);
    }
    index.write_to(dir)?;
    dir.write(agon_reports::RUN_INFO, info.json().as_bytes())?;
    let failed: Vec<&'static str> = info.stages.iter().filter(|s| !s.2).map(|s| s.0).collect();
    Ok(Written {
        failed,
        properties_hold: cx.properties_hold,
        text: cx.text,
    })
}

/// The design file's text (the built-in thesis rig's for no file), for its digest.
fn design_text(path: Option<&std::path::Path>) -> anyhow::Result<String> {
    match path {
        Some(p) => std::fs::read_to_string(p).with_context(|| format!("{}", p.display())),
        None => Ok(agon_design::THESIS_RIG_TOML.to_string()),
    }
}

/// SHA-256 (FIPS 180-4) of `bytes`, as 64 lower-case hex digits.
fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::Digest;
    sha2::Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// What the title block and `run-info.json` say about the run.
struct RunInfo {
    design_file: String,
    sha256: String,
    version: &'static str,
    written_utc: String,
    seed: u64,
    /// (stage, wall time in s, whether it succeeded).
    stages: Vec<(&'static str, f64, bool)>,
}

/// The title block's line with the date; the only other line that changes between
/// two runs of one design is [`TIMES_PREFIX`]'s.
pub const DATE_PREFIX: &str = "Date (UTC): ";
/// The title block's line with the stages' wall times.
pub const TIMES_PREFIX: &str = "Stage wall times: ";

impl RunInfo {
    fn title_section(&self) -> Section {
        let times: Vec<String> = self
            .stages
            .iter()
            .map(|(name, t, ok)| format!("{name} {t:.3} s{}", if *ok { "" } else { " (failed)" }))
            .collect();
        Section::new("Title")
            .paragraph(format!("Design file: {}", self.design_file))
            .paragraph(format!("SHA-256 of the design text: {}", self.sha256))
            .paragraph(format!("Toolkit: agon {}", self.version))
            .paragraph(format!("Seed of the samplers: {}", self.seed))
            .paragraph(format!("{DATE_PREFIX}{}", self.written_utc))
            .paragraph(format!("{TIMES_PREFIX}{}", times.join(", ")))
    }

    fn json(&self) -> String {
        let stages: Vec<serde_json::Value> = self
            .stages
            .iter()
            .map(|(name, t, ok)| serde_json::json!({ "stage": name, "wall_time_s": t, "ok": ok }))
            .collect();
        let info = serde_json::json!({
            "tool": "agon",
            "version": self.version,
            "written_utc": self.written_utc,
            "design_file": self.design_file,
            "design_sha256": self.sha256,
            "seed": self.seed,
            "stages": stages,
        });
        format!("{info:#}\n")
    }
}

/// A bar on stderr, one tick per stage, only when stderr is a terminal.
fn progress_bar(len: usize) -> Option<indicatif::ProgressBar> {
    use std::io::IsTerminal;
    if !std::io::stderr().is_terminal() {
        return None;
    }
    let b = indicatif::ProgressBar::new(len as u64);
    if let Ok(style) = indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} {msg}") {
        b.set_style(style);
    }
    Some(b)
}

fn run_stage(stage: Stage, cx: &mut Shared<'_>) -> anyhow::Result<Vec<Section>> {
    let design = cx.design;
    match stage {
        Stage::Plant => {
            // The map only outlines the region here; the workspace stage draws it whole
            // and reports its error, so a map that fails leaves the drawing without it.
            let map = if matches!(design.plan, agon_design::Plan::Arm(_)) {
                None
            } else {
                super::workspace_map(design).ok().flatten()
            };
            // An arm's target pose: the reference's final point, by damped least squares
            // from the final q of a run of the design.
            let target = agon_design::arm_target_pose(design)
                .context("the arm's target pose (from the final q of a run of the design)")?;
            Ok(vec![agon_reports::plant_section(
                cx.dir,
                design,
                map.as_ref(),
                target.as_ref(),
            )?])
        }
        Stage::Synthesis => {
            let s = agon_design::synthesis(design)
                .with_context(|| format!("invalid design {}", design.source))?;
            Ok(vec![agon_reports::synthesis_section(cx.dir, &s)?])
        }
        Stage::Simulation if matches!(design.plan, agon_design::Plan::Stiff) => {
            let review = agon_verify::review(&design.setup)
                .with_context(|| format!("invalid design {}", design.source))?;
            let report = agon_reports::DesignReport {
                design,
                main: review.main,
                extra: review.extra,
                comparisons: review.comparisons,
                workspace: None,
            };
            let sections = agon_reports::stiff_run_sections(cx.dir, &report)?;
            cx.properties_hold = report.main.check.all_hold();
            cx.text.push_str(&scenario_lines(&report));
            cx.comparisons = Some(report.comparisons);
            Ok(sections)
        }
        Stage::Simulation => {
            // Decentralized control, the elastic rig's composite law and the chains'
            // laws: their run's samples, summary and figures.
            let sim = agon_design::simulate(design)
                .with_context(|| format!("invalid design {}", design.source))?;
            cx.text.push_str(&format!("plan: {}\n", design.plan.name()));
            Ok(vec![agon_reports::simulation_section(
                cx.dir,
                &design.name,
                &design.source,
                &sim,
            )?])
        }
        Stage::Verification => super::report_verify::stage(cx.dir, design, &mut cx.text),
        Stage::Workspace => match super::workspace_map(design)? {
            Some(map) => Ok(vec![agon_reports::workspace_map_section(
                cx.dir,
                &map,
                &agon_reports::workspace_caption(design),
            )?]),
            None => Ok(Vec::new()),
        },
        Stage::Reproduction if cx.rows.is_some() => {
            let rows: Vec<&agon_verify::ReproRow> = cx
                .rows
                .unwrap_or_default()
                .iter()
                .filter(|r| row_of(r, &design.name))
                .collect();
            let mut sections = Vec::new();
            if !rows.is_empty() {
                sections.push(Section::new("Reproduction")
                    .paragraph("The rows of agon reproduce (docs/experiments.md) computed from this design: the paper's claim beside ours.")
                    .table(repro_table("Paper vs ours: agon reproduce", &rows)?));
            }
            // A stiff rig's own Y1 comparisons of its runs, as without --all.
            if let Some(c) = cx.comparisons.as_ref().filter(|c| !c.is_empty()) {
                sections.push(agon_reports::comparison_section(c)?);
            }
            Ok(sections)
        }
        Stage::Reproduction => {
            let comparisons = cx
                .comparisons
                .as_ref()
                .context("the paper's rows need the simulation stage's runs, which failed")?;
            if comparisons.is_empty() {
                // No row of the papers is computed from this design's runs.
                return Ok(Vec::new());
            }
            let mut lines = String::from("paper vs ours:\n");
            for c in comparisons {
                let mark = if c.agrees { "agrees" } else { "differs" };
                lines.push_str(&format!(
                    "  {} {}: paper \"{}\", ours {} ({mark})\n",
                    c.id, c.quantity, c.paper, c.ours
                ));
            }
            cx.text.push_str(&lines);
            Ok(vec![agon_reports::comparison_section(comparisons)?])
        }
    }
}

/// The stdout lines of a stiff design's runs: end, figures of merit, properties.
fn scenario_lines(report: &agon_reports::DesignReport<'_>) -> String {
    let mut text = String::new();
    macro_rules! line {
        ($($t:tt)*) => {{
            text.push_str(&format!($($t)*));
            text.push('\n');
        }};
    }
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
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    /// FIPS 180-2, appendix B.1: SHA-256("abc").
    #[test]
    fn the_digest_is_sha256() {
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }

    /// A row lists its designs comma-separated; a design's report takes the rows that
    /// name it exactly (y1-thesis-bias is not y1-thesis-bias-2, nor a prefix match).
    #[test]
    fn a_design_takes_the_rows_that_name_it() {
        let row = |design: &str| agon_verify::ReproRow {
            id: "Y1".into(),
            claim: String::new(),
            paper: String::new(),
            ours: String::new(),
            holds: true,
            expected: true,
            design: design.into(),
            note: String::new(),
        };
        assert!(row_of(
            &row("y1-thesis-bias, y1-computed-torque"),
            "y1-computed-torque"
        ));
        assert!(row_of(&row("y13-step"), "y13-step"));
        assert!(!row_of(&row("y13-step"), "y1"));
        assert!(!row_of(
            &row("(built in: the ta81-arm preset)"),
            "t1-task-pd"
        ));
    }
}
