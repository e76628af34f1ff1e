//! One scenario of a design report: its figures (path, errors, torques, tensions,
//! voltages), its samples file and its section of the index.

use super::tables::{property_table, samples_table, summary_table};
use agon_synth::Reference;
use agon_verify::{ClosedLoopRun, LoopSample};

use super::{Design, Scenario};
use crate::error::ReportError;
use crate::index::Section;
use crate::output::ReportDir;
use crate::plot::{LinePlot, LineStyle, PanelPlot, Series};

pub(super) fn col(run: &ClosedLoopRun, f: impl Fn(&LoopSample) -> f64) -> Vec<f64> {
    run.samples.iter().map(f).collect()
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

pub(super) fn file(slug: &str, name: &str) -> String {
    if slug.is_empty() {
        name.to_string()
    } else {
        format!("{slug}-{name}")
    }
}

/// Draws one scenario's figures into `dir` and returns its index section.
pub(super) fn scenario_section(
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
    let per = |f: &dyn Fn(&LoopSample) -> &Vec<f64>| -> Vec<Vec<f64>> {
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

    // Log or linear by the one rule of the simulation figures (agon_verify::spans_decades).
    let (radial, tracking) = (
        col(run, |s| 1e3 * s.radial_error),
        col(run, |s| 1e3 * s.tracking_error),
    );
    let log = agon_verify::spans_decades(radial.iter().chain(&tracking).copied());
    let scale = |v: Vec<f64>| if log { log10_abs(&v) } else { v };
    let mut err = LinePlot::new(format!(
        "Radial and tracking error: {}{}",
        sc.title,
        if log { " (log scale)" } else { "" }
    ))
    .x_label("t [s]")
    .y_label(if log {
        "log10 |error| [mm]"
    } else {
        "error [mm]"
    })
    .series(Series::new(
        "radial error |q - c| - R",
        t.clone(),
        scale(radial),
    ))
    .series(
        Series::new("tracking error |q - q_d|", t.clone(), scale(tracking))
            .with_style(LineStyle::Dashed),
    );
    if !log {
        err = err.hline(0.0, "zero");
    }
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
                .hline(run.torque_bounds[1], "T_max")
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
        Some((u, &format!("+{u} V limit"))),
    )
    .hline(-u, format!("-{u} V limit"));
    dir.write_png_with(&file(slug, "voltages.png"), |p| volts.write_png(p))?;
    let lyap = &sc.lyapunov;
    let log_v = agon_verify::spans_decades(lyap.values.iter().copied());
    let unit = agon_verify::lyapunov_unit(&lyap.function, "m");
    let v_fig = LinePlot::new(format!(
        "Lyapunov function along the run: {}{}",
        sc.title,
        if log_v { " (log scale)" } else { "" }
    ))
    .x_label("t [s]")
    .y_label(if log_v {
        format!("log10 V [{unit}]")
    } else {
        format!("V [{unit}]")
    })
    .series(Series::new(
        format!("V ({})", lyap.law),
        t.clone(),
        if log_v {
            log10_abs(&lyap.values)
        } else {
            lyap.values.clone()
        },
    ));
    dir.write_png_with(&file(slug, "lyapunov.png"), |p| v_fig.write_png(p))?;
    dir.write(
        &file(slug, "samples.csv"),
        samples_table(run, &lyap.values)?.to_csv().as_bytes(),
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
            if log {
                "Radial error |q - c| - R and tracking error |q - q_d|, log10 of their magnitude in mm (they span more than two decades)."
            } else {
                "Radial error |q - c| - R and tracking error |q - q_d| (mm)."
            },
        )
        .figure(
            file(slug, "torques.png"),
            "Motor torques with the bounds T_min (tendons only pull) and T_max.",
        )
        .figure(
            file(slug, "tensions.png"),
            "Tendon tensions; a tension at or below zero is a slack tendon.",
        )
        .figure(
            file(slug, "voltages.png"),
            format!("Motor voltages u = (R / k_t) T + k_e thetad against the supply limit +-{u} V."),
        )
        .figure(
            file(slug, "lyapunov.png"),
            format!(
                "The law's Lyapunov function along the run, {}: {} ({}); samples.csv column lyapunov.",
                if log_v {
                    "log10 V (V spans more than two decades)"
                } else {
                    "V on a linear scale"
                },
                lyap.function,
                lyap.law
            ),
        ))
}

/// `log10 |v|` of every value, exact zeros left out (NaN: no finite logarithm).
fn log10_abs(v: &[f64]) -> Vec<f64> {
    v.iter()
        .map(|x| if *x == 0.0 { f64::NAN } else { x.abs().log10() })
        .collect()
}
