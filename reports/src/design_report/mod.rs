//! The design report of one closed-loop run: figures, tables and the index page.
//!
//! - `tables.rs`: the summary, property, comparison and samples tables;
//! - `design_table.rs`: the table of the design itself;
//! - `scenario.rs`: one scenario's figures and its section of the index;
//! - `workspace.rs`: the wrench-feasible workspace map.

mod design_table;
mod plant_drawing;
mod scenario;
mod tables;
mod workspace;

pub(crate) use workspace::workspace_section;

use std::path::PathBuf;

use agon_design::Design;
use agon_verify::{PaperComparison, Scenario};

use crate::error::ReportError;
use crate::index::{Index, Section};
use crate::output::{Destination, ReportDir};
use design_table::design_table;
use scenario::scenario_section;
use tables::{comparison_table, property_table, summary_table};

/// Everything a design report shows.
#[derive(Debug)]
pub struct DesignReport<'a> {
    /// The design that was run.
    pub design: &'a Design,
    /// The design's own run; its checks decide the exit status.
    pub main: Scenario,
    /// Further runs shown for comparison (e.g. the paper's start).
    pub extra: Vec<Scenario>,
    /// Paper-vs-ours rows.
    pub comparisons: Vec<PaperComparison>,
    /// The wrench-feasible workspace map and a sentence saying what it shows.
    pub workspace: Option<(agon_synth::WrenchFeasibleMap, String)>,
}

fn scenario_json(sc: &Scenario) -> serde_json::Value {
    serde_json::json!({
        "slug": sc.slug,
        "title": sc.title,
        "end": sc.run.end,
        "all_properties_hold": sc.check.all_hold(),
        "summary": sc.check.summary,
        "properties": sc.check.properties,
        "allocation_calls": sc.run.allocation_calls,
        "allocation_violations": sc.run.allocation_violations,
    })
}

/// The plant section of a design: its description, the design file, the design table
/// (plant, law and gains, allocation, bounds, motor, reference, start, integrator; for a
/// chain also the link table) and the drawing `plant.png`: a tendon rig's passage
/// points, tendons at the start and, given its workspace `map`, the outline of the
/// wrench-feasible region; a chain's links at the start with its reach and, given its
/// `target` pose ([`agon_design::arm_target_pose`]), the links at that pose.
///
/// # Errors
/// [`ReportError::Synth`] when the design's law cannot be built for its plant; drawing
/// and I/O failures.
pub fn plant_section(
    dir: &ReportDir,
    design: &Design,
    map: Option<&agon_synth::WrenchFeasibleMap>,
    target: Option<&agon_verify::ArmTargetPose>,
) -> Result<Section, ReportError> {
    let section = Section::new("Plant")
        .paragraph(design.description.clone())
        .paragraph(format!("Design file: {}.", design.source));
    if let agon_design::Plan::Arm(arm) = &design.plan {
        let caption = plant_drawing::chain_drawing(dir, &arm.chain, &arm.output, &arm.q0, target)?;
        return Ok(section
            .table(design_table::arm_table(arm)?)
            .table(design_table::link_table(&arm.chain)?)
            .figure(plant_drawing::PLANT_PNG, caption));
    }
    let section = section.table(design_table(design)?);
    let geometry = match &design.setup.plant {
        agon_plant::PlantModel::TendonStiff(p) => Some(&p.geometry),
        agon_plant::PlantModel::TendonElastic(p) => Some(&p.geometry),
        agon_plant::PlantModel::Chain { .. } => None,
    };
    let (Some(g), [x0, y0, ..]) = (geometry, design.setup.q0.as_slice()) else {
        return Ok(section);
    };
    let points: Vec<[f64; 2]> = g.passage_points().iter().map(|b| [b.x, b.y]).collect();
    plant_drawing::tendon_rig_drawing(dir, &points, [*x0, *y0], map)?;
    Ok(section.figure(
        plant_drawing::PLANT_PNG,
        if map.is_some() {
            "The rig: passage points b_i, the tendons from the workpiece at the start q0, and the boundary of the wrench-feasible region (margin 0, as in workspace.png)."
        } else {
            "The rig: passage points b_i and the tendons from the workpiece at the start q0."
        },
    ))
}

/// The "paper vs ours" section: the papers' claims for this design against our runs.
///
/// # Errors
/// [`ReportError::InvalidInput`] for a malformed row.
pub fn comparison_section(comparisons: &[PaperComparison]) -> Result<Section, ReportError> {
    Ok(Section::new("Paper vs ours")
        .paragraph("Claims of the papers (docs/experiments.md in the agon repository) for this design, against our runs.")
        .table(comparison_table(comparisons)?))
}

/// The wrench-feasible workspace section: draws `workspace.png`, writes
/// `workspace.csv` into `dir` and returns the section (`what` says what the map shows).
///
/// # Errors
/// Drawing and I/O failures.
pub fn workspace_map_section(
    dir: &ReportDir,
    map: &agon_synth::WrenchFeasibleMap,
    what: &str,
) -> Result<Section, ReportError> {
    workspace_section(dir, map, what)
}

/// The runs of a stiff design's review: one section per scenario (its figures `path.png`,
/// `radial_error.png`, `torques.png`, `tensions.png`, `voltages.png`, prefixed by the
/// scenario's slug for the extra ones, and its samples file), `summary.md`,
/// `summary.json` and the section that says what the data files hold.
///
/// # Errors
/// [`ReportError`] for I/O or drawing failures, or a scenario without samples.
pub fn stiff_run_sections(
    dir: &ReportDir,
    report: &DesignReport<'_>,
) -> Result<Vec<Section>, ReportError> {
    let design_t = design_table(report.design)?;
    let comparisons = comparison_table(&report.comparisons)?;
    let mut sections = Vec::new();
    let mut md = format!("{}\n\n", design_t.to_markdown());
    for sc in std::iter::once(&report.main).chain(&report.extra) {
        sections.push(scenario_section(dir, report.design, sc)?);
        md.push_str(&format!(
            "{}\n\n{}\n\n",
            summary_table(sc)?.to_markdown(),
            property_table(&sc.check)?.to_markdown()
        ));
    }
    md.push_str(&comparisons.to_markdown());
    dir.write("summary.md", md.as_bytes())?;
    let main = &report.main;
    let json = serde_json::json!({
        "design": report.design.name,
        "source": report.design.source,
        "end": main.run.end,
        "all_properties_hold": main.check.all_hold(),
        "summary": main.check.summary,
        "properties": main.check.properties,
        "allocation_calls": main.run.allocation_calls,
        "allocation_violations": main.run.allocation_violations,
        "scenarios": std::iter::once(main).chain(&report.extra).map(scenario_json).collect::<Vec<_>>(),
        "paper_vs_ours": report.comparisons,
    });
    let text = serde_json::to_string_pretty(&json).map_err(|e| ReportError::InvalidInput {
        what: "summary.json".into(),
        reason: e.to_string(),
    })?;
    dir.write("summary.json", text.as_bytes())?;
    sections.push(Section::new("Data").paragraph(
        "samples.csv (and <scenario>-samples.csv) hold every output sample: time, state, reference, errors, torques, tensions, voltages and the law's Lyapunov function (column lyapunov). summary.json holds the figures of merit and checked properties of every scenario.",
    ));
    Ok(sections)
}

/// Writes the report folder `out`: `index.md`, `index.html`, `summary.json`,
/// `summary.md`, `samples.csv` and the figures `path.png`, `radial_error.png`,
/// `torques.png`, `tensions.png`, `voltages.png` of the main scenario, and the
/// same figures prefixed by each extra scenario's slug. Everything is staged and
/// swapped in at the end, so a failure leaves no partial folder and an old report intact.
///
/// # Errors
/// [`ReportError`] for I/O or drawing failures, or a scenario without samples.
pub fn write_design_report(
    out: &Destination,
    report: &DesignReport<'_>,
) -> Result<PathBuf, ReportError> {
    let dir = ReportDir::create(out)?;
    let mut index = Index::new(format!("agon design report: {}", report.design.name))
        .section(plant_section(
            &dir,
            report.design,
            report.workspace.as_ref().map(|w| &w.0),
            None,
        )?)
        .section(comparison_section(&report.comparisons)?);
    let mut runs = stiff_run_sections(&dir, report)?;
    let data = runs.pop();
    for s in runs {
        index = index.section(s);
    }
    if let Some((map, what)) = &report.workspace {
        index = index.section(workspace_section(&dir, map, what)?);
    }
    if let Some(data) = data {
        index = index.section(data);
    }
    index.write_to(&dir)?;
    dir.commit()
}
