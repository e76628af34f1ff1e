//! The design report of one closed-loop run: figures, tables and the index page.

use std::path::PathBuf;

use agon_design::Design;
use agon_plant::PlantModel;
use agon_synth::Reference;
use agon_verify::{ClosedLoopRun, LoopCheck, PaperComparison, Scenario};

use crate::error::ReportError;
use crate::index::{Index, Section};
use crate::output::{Destination, ReportDir};
use crate::plot::{LinePlot, LineStyle, PanelPlot, Series};
use crate::table::{Cell, Table};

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

fn col(run: &ClosedLoopRun, f: impl Fn(&agon_verify::LoopSample) -> f64) -> Vec<f64> {
    run.samples.iter().map(f).collect()
}

fn summary_table(sc: &Scenario) -> Result<Table, ReportError> {
    let s = &sc.check.summary;
    let opt = |v: Option<f64>| match v {
        Some(x) => Cell::Number(x),
        None => Cell::Text("not settled".into()),
    };
    let rows = vec![
        vec![
            Cell::from("samples"),
            Cell::Integer(s.samples as i64),
            Cell::from(""),
        ],
        vec![
            Cell::from("duration"),
            Cell::Number(s.duration),
            Cell::from("s"),
        ],
        vec![
            Cell::from("settling band"),
            Cell::Number(s.settle_band),
            Cell::from("m"),
        ],
        vec![
            Cell::from("radial error settles (inside band) at"),
            opt(s.radial_settle_time),
            Cell::from("s"),
        ],
        vec![
            Cell::from("tracking error settles (inside band) at"),
            opt(s.tracking_settle_time),
            Cell::from("s"),
        ],
        vec![
            Cell::from("max |radial error|"),
            Cell::Number(s.max_radial_error),
            Cell::from("m"),
        ],
        vec![
            Cell::from("max |radial error|, second half"),
            Cell::Number(s.steady_radial_error),
            Cell::from("m"),
        ],
        vec![
            Cell::from("mean radius, second half"),
            Cell::Number(s.steady_radius),
            Cell::from("m"),
        ],
        vec![
            Cell::from("max tracking error, second half"),
            Cell::Number(s.steady_tracking_error),
            Cell::from("m"),
        ],
        vec![
            Cell::from("min motor torque"),
            Cell::Number(s.torque_range[0]),
            Cell::from("N m"),
        ],
        vec![
            Cell::from("max motor torque"),
            Cell::Number(s.torque_range[1]),
            Cell::from("N m"),
        ],
        vec![
            Cell::from("min tendon tension"),
            Cell::Number(s.min_tension),
            Cell::from("N"),
        ],
        vec![
            Cell::from("max |motor voltage|"),
            Cell::Number(s.max_abs_voltage),
            Cell::from("V"),
        ],
        vec![
            Cell::from("allocation calls with a torque out of bounds"),
            Cell::Text(format!(
                "{} of {}",
                sc.run.allocation_violations, sc.run.allocation_calls
            )),
            Cell::from(""),
        ],
        vec![
            Cell::from("right-hand-side evaluations"),
            Cell::Integer(sc.run.rhs_evals as i64),
            Cell::from(""),
        ],
    ];
    Table::from_rows(
        format!("Summary: {}", sc.title),
        ["quantity", "value", "unit"],
        rows,
    )
}

fn property_table(check: &LoopCheck) -> Result<Table, ReportError> {
    let rows = check
        .properties
        .iter()
        .map(|p| {
            // A property with no sample to evaluate has no worst sample: say so
            // rather than print NaN.
            let none = || Cell::from("none");
            let sampled = p.at_t.is_finite();
            vec![
                Cell::from(p.name.as_str()),
                Cell::from(p.statement.as_str()),
                Cell::from(if p.holds { "holds" } else { "FAILS" }),
                if p.worst.is_finite() {
                    Cell::Number(p.worst)
                } else {
                    none()
                },
                if sampled {
                    Cell::Number(p.at_t)
                } else {
                    none()
                },
                if sampled {
                    Cell::Integer(p.index as i64 + 1)
                } else {
                    none()
                },
                if sampled {
                    Cell::Text(format!("({:.5}, {:.5})", p.at_q[0], p.at_q[1]))
                } else {
                    none()
                },
            ]
        })
        .collect();
    Table::from_rows(
        "Checked properties (worst sample is the counterexample when a property fails)",
        [
            "property",
            "statement",
            "result",
            "worst value",
            "at t [s]",
            "motor/tendon",
            "at q [m]",
        ],
        rows,
    )
}

fn comparison_table(rows: &[PaperComparison]) -> Result<Table, ReportError> {
    Table::from_rows(
        "Paper vs ours",
        ["id", "quantity", "paper", "ours", "agrees"],
        rows.iter()
            .map(|c| {
                vec![
                    Cell::from(c.id.as_str()),
                    Cell::from(c.quantity.as_str()),
                    Cell::from(c.paper.as_str()),
                    Cell::from(c.ours.as_str()),
                    Cell::from(if c.agrees { "yes" } else { "no" }),
                ]
            })
            .collect(),
    )
}

fn design_table(design: &Design) -> Result<Table, ReportError> {
    let mut rows: Vec<Vec<Cell>> = Vec::new();
    let mut push = |k: &str, v: String| rows.push(vec![Cell::from(k), Cell::Text(v)]);
    match &design.setup.plant {
        PlantModel::TendonStiff(p) => {
            push("plant", format!("stiff tendons, {} tendons", p.n_tendons()));
            let pts: Vec<String> = p
                .geometry
                .passage_points()
                .iter()
                .map(|v| format!("({}, {})", v.x, v.y))
                .collect();
            push("passage points [m]", pts.join(", "));
            push("workpiece mass m [kg]", p.params.mass.to_string());
            push("pulley radius r [m]", p.params.pulley_radius.to_string());
            push(
                "rotor inertia J [kg m^2]",
                p.params.rotor_inertia.to_string(),
            );
            push(
                "pulley Coulomb friction alpha [N]",
                p.params.coulomb_friction.to_string(),
            );
        }
        PlantModel::TendonElastic(p) => {
            push(
                "plant",
                format!(
                    "elastic tendons, {} tendons, k = {} N/m",
                    p.n_tendons(),
                    p.stiffness
                ),
            );
        }
        other => push("plant", format!("{other:?}")),
    }
    let c = &design.setup.controller;
    // The law describes itself: its name and equation, then its gains.
    let law = c
        .law
        .build(
            design.setup.plant.system(),
            &c.gains,
            &design.setup.reference,
        )
        .map_err(|e| {
            ReportError::invalid(
                format!("design {}: controller.law", design.source),
                e.to_string(),
            )
        })?;
    push("law", law.label());
    for (item, value) in law.gain_rows() {
        push(&item, value);
    }
    push(
        "allocation",
        match c.allocation {
            agon_synth::AllocationKind::Bias { bias_torque } => format!(
                "bias: T = B^+ w + (I - B^+ B) N, N = {bias_torque} N m [Y97 (3.6)]; bounds are reported, never clipped"
            ),
            other => format!("{other:?}"),
        },
    );
    push(
        "torque bounds [N m]",
        format!("[{}, {}]", c.torque_bounds[0], c.torque_bounds[1]),
    );
    push(
        "motor",
        format!(
            "R = {} ohm, k_t = {} N m/A, k_e = {} V s/rad, limit {} V",
            design.setup.motor.resistance,
            design.setup.motor.torque_constant,
            design.setup.motor.back_emf_constant,
            design.setup.motor.voltage_limit
        ),
    );
    if let Reference::Circle {
        center,
        radius,
        omega,
        phase,
    } = &design.setup.reference
    {
        push(
            "reference",
            format!(
                "circle centre ({}, {}) m, radius {radius} m, {omega} rad/s, phase {phase} rad",
                center[0], center[1]
            ),
        );
    }
    push(
        "initial state",
        format!(
            "q0 = {:?} m, qd0 = {:?} m/s",
            design.setup.q0, design.setup.qd0
        ),
    );
    push(
        "integrator",
        format!(
            "{:?}, output every {} s, {} s",
            design.setup.simulation.integrator,
            design.setup.simulation.output_step,
            design.setup.simulation.duration
        ),
    );
    Table::from_rows("Design", ["item", "value"], rows)
}

fn samples_table(run: &ClosedLoopRun) -> Result<Table, ReportError> {
    let n = run.samples.first().map(|s| s.torques.len()).unwrap_or(0);
    let mut cols: Vec<String> = [
        "t",
        "x",
        "y",
        "xd",
        "yd",
        "x_ref",
        "y_ref",
        "radial_error",
        "tracking_error",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for prefix in ["torque", "tension", "voltage"] {
        for i in 1..=n {
            cols.push(format!("{prefix}_{i}"));
        }
    }
    let rows = run
        .samples
        .iter()
        .map(|s| {
            let mut r: Vec<Cell> = [
                s.t,
                s.q[0],
                s.q[1],
                s.qd[0],
                s.qd[1],
                s.q_ref[0],
                s.q_ref[1],
                s.radial_error,
                s.tracking_error,
            ]
            .into_iter()
            .map(Cell::Number)
            .collect();
            r.extend(
                s.torques
                    .iter()
                    .chain(&s.tensions)
                    .chain(&s.voltages)
                    .map(|&v| Cell::Number(v)),
            );
            r
        })
        .collect();
    Table::from_rows("Samples", cols, rows)
}

fn per_motor(
    title: &str,
    y_label: &str,
    t: &[f64],
    values: &[Vec<f64>],
    line: Option<(f64, &str)>,
) -> LinePlot {
    let mut plot = LinePlot::new(title).x_label("t [s]").y_label(y_label);
    for (i, v) in values.iter().enumerate() {
        plot = plot.series(Series::new(
            format!("motor {}", i + 1),
            t.to_vec(),
            v.clone(),
        ));
    }
    if let Some((y, label)) = line {
        plot = plot.hline(y, label);
    }
    plot
}

fn allocation_label(design: &Design) -> String {
    match design.setup.controller.allocation {
        agon_synth::AllocationKind::Bias { .. } => "bias [Y97 (3.6)]".into(),
        agon_synth::AllocationKind::Qp { fast: false, .. } => "Clarabel QP".into(),
        agon_synth::AllocationKind::Qp { fast: true, .. } => "exact QP, 4 tendons".into(),
    }
}

fn file(slug: &str, name: &str) -> String {
    if slug.is_empty() {
        name.to_string()
    } else {
        format!("{slug}-{name}")
    }
}

/// Draws one scenario's figures into `dir` and returns its index section.
fn scenario_section(
    dir: &ReportDir,
    design: &Design,
    sc: &Scenario,
) -> Result<Section, ReportError> {
    let run = &sc.run;
    if run.samples.is_empty() {
        return Err(ReportError::NoFiniteData {
            what: format!("closed-loop run \"{}\" (no samples)", sc.title),
        });
    }
    let t = col(run, |s| s.t);
    let n = run.samples[0].torques.len();
    let per = |f: &dyn Fn(&agon_verify::LoopSample) -> &Vec<f64>| -> Vec<Vec<f64>> {
        (0..n)
            .map(|i| run.samples.iter().map(|s| f(s)[i]).collect())
            .collect()
    };
    let slug = sc.slug.as_str();

    // Path against the reference, with the workspace boundary.
    let mut path = LinePlot::new(format!("Workpiece path: {}", sc.title))
        .x_label("x [m]")
        .y_label("y [m]")
        .equal_aspect(true)
        .size(900, 800);
    if let Reference::Circle { center, radius, .. } = &design.setup.reference {
        let k = 400;
        let (cx, cy): (Vec<f64>, Vec<f64>) = (0..=k)
            .map(|i| {
                let a = 2.0 * std::f64::consts::PI * i as f64 / k as f64;
                (center[0] + radius * a.cos(), center[1] + radius * a.sin())
            })
            .unzip();
        path = path.series(Series::new("reference circle", cx, cy).with_style(LineStyle::Dashed));
    }
    if let Some(geometry) = design.setup.plant.tendon_geometry() {
        let poly = geometry.workspace_polygon();
        let (wx, wy): (Vec<f64>, Vec<f64>) =
            poly.iter().chain(poly.first()).map(|p| (p.x, p.y)).unzip();
        path = path.series(Series::new("workspace boundary", wx, wy));
    }
    path = path.series(Series::new(
        "workpiece",
        col(run, |s| s.q[0]),
        col(run, |s| s.q[1]),
    ));
    dir.write_png_with(&file(slug, "path.png"), |p| path.write_png(p))?;

    let err = LinePlot::new(format!("Radial and tracking error: {}", sc.title))
        .x_label("t [s]")
        .y_label("error [mm]")
        .series(Series::new(
            "radial error |q - c| - R",
            t.clone(),
            col(run, |s| 1e3 * s.radial_error),
        ))
        .series(
            Series::new(
                "tracking error |q - q_d|",
                t.clone(),
                col(run, |s| 1e3 * s.tracking_error),
            )
            .with_style(LineStyle::Dashed),
        )
        .hline(0.0, "zero");
    dir.write_png_with(&file(slug, "radial_error.png"), |p| err.write_png(p))?;

    let torques = per(&|s| &s.torques);
    let bias = per(&|s| &s.bias_torques);
    let applied = allocation_label(design);
    let panels: Vec<LinePlot> = torques
        .iter()
        .zip(&bias)
        .enumerate()
        .map(|(i, (v, b))| {
            let mut p = LinePlot::new(format!("motor {}", i + 1))
                .y_label("T [N m]")
                .series(Series::new(
                    format!("T{} ({applied})", i + 1),
                    t.clone(),
                    v.clone(),
                ));
            if !matches!(
                design.setup.controller.allocation,
                agon_synth::AllocationKind::Bias { .. }
            ) {
                p = p.series(
                    Series::new(
                        format!("T{} bias [Y97 (3.6)], same wrench", i + 1),
                        t.clone(),
                        b.clone(),
                    )
                    .with_style(LineStyle::Dashed),
                );
            }
            p.hline(run.torque_bounds[0], "T_min")
        })
        .collect();
    let torque_fig = PanelPlot::stacked(format!("Motor torques: {}", sc.title), panels)
        .x_label("t [s]")
        .size(1000, 250 * n as u32);
    dir.write_png_with(&file(slug, "torques.png"), |p| torque_fig.write_png(p))?;

    let tensions = per_motor(
        &format!("Tendon tensions f = (T - J thetadd) / r: {}", sc.title),
        "f [N]",
        &t,
        &per(&|s| &s.tensions),
        Some((0.0, "slack")),
    );
    dir.write_png_with(&file(slug, "tensions.png"), |p| tensions.write_png(p))?;
    let u = run.voltage_limit;
    let volts = per_motor(
        &format!("Motor voltages: {}", sc.title),
        "u [V]",
        &t,
        &per(&|s| &s.voltages),
        Some((u, "limit")),
    )
    .hline(-u, "-limit");
    dir.write_png_with(&file(slug, "voltages.png"), |p| volts.write_png(p))?;
    dir.write(
        &file(slug, "samples.csv"),
        samples_table(run)?.to_csv().as_bytes(),
    )?;

    let verdict = if sc.check.all_hold() {
        "Every checked property holds.".to_string()
    } else {
        let failing: Vec<&str> = sc
            .check
            .properties
            .iter()
            .filter(|p| !p.holds)
            .map(|p| p.name.as_str())
            .collect();
        format!("Properties that FAIL: {}.", failing.join(", "))
    };
    Ok(Section::new(sc.title.clone())
        .paragraph(sc.note.clone())
        .paragraph(format!("Run: {}. {verdict}", run.end.reason))
        .table(summary_table(sc)?)
        .table(property_table(&sc.check)?)
        .figure(
            file(slug, "path.png"),
            "Workpiece path against the reference circle, inside the workspace boundary.",
        )
        .figure(
            file(slug, "radial_error.png"),
            "Radial error |q - c| - R and tracking error |q - q_d| (mm).",
        )
        .figure(
            file(slug, "torques.png"),
            "Motor torques with the lower bound T_min (tendons only pull).",
        )
        .figure(
            file(slug, "tensions.png"),
            "Tendon tensions; a tension at or below zero is a slack tendon.",
        )
        .figure(
            file(slug, "voltages.png"),
            "Motor voltages u = (R / k_t) T + k_e thetad against the supply limit.",
        ))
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
    let design_t = design_table(report.design)?;
    let comparisons = comparison_table(&report.comparisons)?;
    let mut index = Index::new(format!("agon design report: {}", report.design.name)).section(
        Section::new("Design")
            .paragraph(report.design.description.clone())
            .paragraph(format!("Design file: {}.", report.design.source))
            .table(design_t.clone()),
    );
    index = index.section(
        Section::new("Paper vs ours")
            .paragraph("Claims of EXPERIMENTS.md for this design, against our runs below.")
            .table(comparisons.clone()),
    );
    let mut md = format!("{}\n\n", design_t.to_markdown());
    for sc in std::iter::once(&report.main).chain(&report.extra) {
        index = index.section(scenario_section(&dir, report.design, sc)?);
        md.push_str(&format!(
            "{}\n\n{}\n\n",
            summary_table(sc)?.to_markdown(),
            property_table(&sc.check)?.to_markdown()
        ));
    }
    md.push_str(&comparisons.to_markdown());
    dir.write("summary.md", md.as_bytes())?;
    if let Some((map, what)) = &report.workspace {
        index = index.section(workspace_section(&dir, map, what)?);
    }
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
    index = index.section(Section::new("Data").paragraph(
        "samples.csv (and <scenario>-samples.csv) hold every output sample: time, state, reference, errors, torques, tensions, voltages. summary.json holds the figures of merit and checked properties of every scenario.",
    ));
    index.write_to(&dir)?;
    dir.commit()
}

/// Draws `workspace.png` and writes `workspace.csv` into `dir`; returns the index section.
///
/// # Errors
/// Drawing and I/O failures.
pub(crate) fn workspace_section(
    dir: &ReportDir,
    map: &agon_synth::WrenchFeasibleMap,
    what: &str,
) -> Result<Section, ReportError> {
    let (ny, nx) = map.margin.dim();
    let z: Vec<f64> = map.margin.iter().copied().collect();
    let heat = crate::heatmap::HeatMap::new(
        "Wrench-feasible workspace: margin [N]",
        map.x.clone(),
        map.y.clone(),
        z,
    )
    .x_label("x [m]")
    .y_label("y [m]")
    .colorbar_label("margin [N] (> 0: every force of the set is producible)")
    .colormap(crate::heatmap::ColorMap::Diverging)
    .contour_zero("boundary (margin 0)")
    .equal_aspect(true)
    .size(900, 800);
    dir.write_png_with("workspace.png", |p| heat.write_png(p))?;
    dir.write("workspace.csv", map.to_csv().as_bytes())?;
    let feasible = map.feasible.iter().filter(|&&f| f).count();
    let inside = map.margin.iter().filter(|m| m.is_finite()).count();
    Ok(Section::new("Wrench-feasible workspace")
        .paragraph(what.to_string())
        .paragraph(format!(
            "{feasible} of the {inside} grid points inside the workspace ({nx} x {ny} grid) can produce every force of the set; workspace.csv holds the grid (x, y, margin, feasible)."
        ))
        .figure("workspace.png", "Margin of the wrench-feasible workspace: how much the required force set could grow (N) and still be produced, with the boundary where it is zero. Grey: outside the workspace."))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The design table asks the law for its rows; for both registered laws they
    /// are the rows the table printed before the law trait (byte for byte).
    #[test]
    fn the_design_table_prints_each_laws_label_and_gains() {
        let base = Design::thesis_rig().unwrap();
        let gains =
            "kp = 15775.360000 1/s^2, kv = 177.598400 1/s (wn = 125.6000 rad/s, zeta = 0.7070)";
        for (key, label) in [
            ("computed-torque", "computed torque [Y97 (3.3)]"),
            ("pd-plus", "PD+ with K = M(q0) k [Y97 (3.14), (3.17)]"),
        ] {
            let mut d = base.clone();
            d.setup.controller.law = agon_synth::LawKind::from_key(key).unwrap();
            let t = design_table(&d).unwrap();
            let row = |item: &str| {
                t.rows()
                    .iter()
                    .find(|r| matches!(&r[0], Cell::Text(s) if s == item))
                    .map(|r| r[1].clone())
            };
            assert_eq!(row("law"), Some(Cell::Text(label.into())), "{key}");
            assert_eq!(row("gains"), Some(Cell::Text(gains.into())), "{key}");
        }
    }
}
