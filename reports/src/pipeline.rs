//! The main job: run a design, check it, and write its report.

use std::path::PathBuf;

use agon_synth::{run_stiff_design, Design, Reference};
use agon_verify::{check_run, experiments::Y1_SETTLE_BAND, y1_comparison, PaperComparison};

use crate::design_report::{workspace_section, write_design_report, DesignReport, Scenario};
use crate::error::ReportError;
use crate::index::Index;
use crate::output::{Destination, ReportDir};

/// What [`report_design`] found and where it wrote it.
#[derive(Debug)]
pub struct ReportOutcome {
    /// The report folder.
    pub dir: PathBuf,
    /// The design's own run and checks.
    pub main: Scenario,
    /// Further scenarios.
    pub extra: Vec<Scenario>,
    /// Paper-vs-ours rows.
    pub comparisons: Vec<PaperComparison>,
}

impl ReportOutcome {
    /// Whether every property of the design's own run holds.
    pub fn all_hold(&self) -> bool {
        self.main.check.all_hold()
    }
}

/// Runs `design` (its law, allocation and integrator on its plant), checks
/// torques, tensions, voltages and completion, and writes the report to `out`.
///
/// When the reference is a circle and the design starts elsewhere than its
/// centre, the same design is also run from rest at the centre: the 4 cm step
/// that the thesis's "converges in about 60 ms" implies (EXPERIMENTS.md Y1 notes).
///
/// # Errors
/// [`ReportError::Synth`] when the design cannot be simulated (the simulator's or
/// model's error, kept as its source), and drawing or I/O failures.
pub fn report_design(design: &Design, out: &Destination) -> Result<ReportOutcome, ReportError> {
    let run = |d: &Design| {
        run_stiff_design(d).map_err(|source| ReportError::Synth {
            context: format!("invalid design {}", d.source),
            source,
        })
    };
    let main_run = run(design)?;
    let main = Scenario {
        slug: String::new(),
        title: "Design run".into(),
        note: format!(
            "The design as written: start at q0 = ({}, {}) m, qd0 = ({}, {}) m/s.",
            design.q0[0], design.q0[1], design.qd0[0], design.qd0[1]
        ),
        check: check_run(&main_run, Y1_SETTLE_BAND),
        run: main_run,
    };
    let mut extra = Vec::new();
    if let Reference::Circle { center, .. } = design.trajectory {
        let at_centre = (design.q0[0] - center[0]).hypot(design.q0[1] - center[1]) < 1e-12;
        if !at_centre {
            let mut step = design.clone();
            step.q0 = center.to_vec();
            step.qd0 = vec![0.0; 2];
            let r = run(&step)?;
            extra.push(Scenario {
                slug: "step-start".into(),
                title: "Start at rest at the circle's centre (a radial step)".into(),
                note: "The thesis does not say where the workpiece starts; from the centre the first instant is a step of one radius, which is what its 60 ms convergence suggests. Shown to compare the transient and what the allocation does to the torques.".into(),
                check: check_run(&r, Y1_SETTLE_BAND),
                run: r,
            });
        }
    }
    let comparisons = y1_comparison(&main.check, extra.first().map(|s| &s.check));
    let workspace = workspace_map(design)?;
    let report = DesignReport {
        design,
        main,
        extra,
        comparisons,
        workspace,
    };
    let dir = write_design_report(out, &report)?;
    Ok(ReportOutcome {
        dir,
        main: report.main,
        extra: report.extra,
        comparisons: report.comparisons,
    })
}

/// The design's wrench-feasible workspace map, when its plant is a tendon rig and
/// its torque bounds are finite.
///
/// # Errors
/// [`ReportError::InvalidInput`] for a request the map rejects.
pub fn workspace_map(
    design: &Design,
) -> Result<Option<(agon_synth::WrenchFeasibleMap, String)>, ReportError> {
    let agon_synth::PlantModel::TendonStiff(p) = &design.plant else {
        return Ok(None);
    };
    let [t_min, t_max] = design.controller.torque_bounds;
    if !t_max.is_finite() {
        return Ok(None);
    }
    let n = p.n_tendons();
    let g = design.workspace.grid;
    let map = agon_synth::TorqueBounds::uniform(n, t_min, t_max)
        .map_err(agon_synth::SynthError::from)
        .and_then(|bounds| {
            agon_synth::wrench_feasible_map(
                &p.geometry,
                p.params.pulley_radius,
                &bounds,
                &design.workspace.wrench,
                g,
                g,
            )
        })
        .map_err(|source| ReportError::Synth {
            context: "[workspace]".into(),
            source,
        })?;
    let what = format!(
        "Required net forces: {}; motor torques in [{t_min}, {t_max}] N m (tensions T / r).",
        describe(&design.workspace.wrench)
    );
    Ok(Some((map, what)))
}

fn describe(set: &agon_synth::WrenchSet) -> String {
    match set {
        agon_synth::WrenchSet::Box { fx, fy } => {
            format!(
                "the box Fx in [{}, {}] N, Fy in [{}, {}] N",
                fx[0], fx[1], fy[0], fy[1]
            )
        }
        agon_synth::WrenchSet::Disk { center, radius } => {
            format!(
                "the disk of radius {radius} N about ({}, {}) N",
                center[0], center[1]
            )
        }
        agon_synth::WrenchSet::List(l) => format!(
            "{} forces along the reference trajectory (m qdd_d)",
            l.len()
        ),
    }
}

/// Writes the design's wrench-feasible workspace to the folder `out`:
/// `workspace.csv` (x, y, margin, feasible), `workspace.png` and `index.md`/`index.html`.
///
/// # Errors
/// [`ReportError::InvalidInput`] when the plant is not a stiff tendon rig or the
/// torque bounds are not finite; drawing and I/O failures.
pub fn write_workspace_map(design: &Design, out: &Destination) -> Result<PathBuf, ReportError> {
    let Some((map, what)) = workspace_map(design)? else {
        return Err(ReportError::InvalidInput {
            what: format!("{}: controller.torque_max", design.source),
            reason: "the wrench-feasible workspace needs a stiff tendon rig and a finite torque_max (N m)".into(),
        });
    };
    let dir = ReportDir::create(out)?;
    let section = workspace_section(&dir, &map, &what)?;
    Index::new(format!("agon wrench-feasible workspace: {}", design.name))
        .section(section)
        .write_to(&dir)?;
    dir.commit()
}
