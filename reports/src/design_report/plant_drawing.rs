//! The drawing of the plant: a tendon rig's passage points, its tendons at the start
//! and the outline of its wrench-feasible region; a chain's links at the start and at
//! the target pose.

use agon_plant::{OutputMap, SerialChain};

use crate::error::ReportError;
use crate::heatmap::contour_segments;
use crate::output::ReportDir;
use crate::plot::{LinePlot, LineStyle, Series, PALETTE};

/// The drawing's file name.
pub(crate) const PLANT_PNG: &str = "plant.png";

/// Segments as one series: their end points, a NaN between two segments (a NaN
/// breaks the line, see `finite_runs`).
fn polyline(segments: &[[(f64, f64); 2]]) -> (Vec<f64>, Vec<f64>) {
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for s in segments {
        x.extend([s[0].0, s[1].0, f64::NAN]);
        y.extend([s[0].1, s[1].1, f64::NAN]);
    }
    (x, y)
}

/// Draws `plant.png` of a tendon rig: the passage points `b_i`, the tendons from the
/// workpiece at `q0` to each `b_i` (straight segments, docs/models.md 2.1) and, when
/// a workspace map is given, its zero-margin contour (the wrench-feasible region's
/// outline, the same contour `workspace.png` draws).
///
/// # Errors
/// Drawing and I/O failures; a malformed map grid.
pub(crate) fn tendon_rig_drawing(
    dir: &ReportDir,
    points: &[[f64; 2]],
    q0: [f64; 2],
    map: Option<&agon_synth::WrenchFeasibleMap>,
) -> Result<(), ReportError> {
    let tendons: Vec<[(f64, f64); 2]> = points
        .iter()
        .map(|b| [(q0[0], q0[1]), (b[0], b[1])])
        .collect();
    let (tx, ty) = polyline(&tendons);
    let mut plot = LinePlot::new("Rig: passage points and tendons at the start")
        .x_label("x [m]")
        .y_label("y [m]")
        .equal_aspect(true)
        .size(800, 800)
        .series(Series::new("tendons at q0", tx, ty).with_color(PALETTE[0]));
    if let Some(map) = map {
        let z: Vec<f64> = map.margin.iter().copied().collect();
        let segs = contour_segments(&map.x, &map.y, &z, 0.0)?;
        if !segs.is_empty() {
            let (cx, cy) = polyline(&segs);
            plot = plot.series(
                Series::new("wrench-feasible boundary (margin 0)", cx, cy).with_color(PALETTE[2]),
            );
        }
    }
    plot = plot
        .series(
            Series::new(
                "passage points b_i",
                points.iter().map(|b| b[0]).collect(),
                points.iter().map(|b| b[1]).collect(),
            )
            .with_style(LineStyle::Points)
            .with_color(PALETTE[1]),
        )
        .series(
            Series::new("workpiece at q0", vec![q0[0]], vec![q0[1]])
                .with_style(LineStyle::Points)
                .with_color(PALETTE[3]),
        );
    dir.write_png_with(PLANT_PNG, |p| plot.write_png(p))?;
    Ok(())
}

/// World positions of the joint origins of `chain` at `q`, base first, then the tip:
/// joint `k`'s origin is the origin of the last frame of the chain cut after joint `k`,
/// and the tip is the output map's point, both by the plant's own forward kinematics
/// ([`agon_plant::chain::FramePointMap`], the [TA81] task map; docs/models.md 3).
fn chain_points(
    chain: &SerialChain,
    output: &agon_plant::ChainOutput,
    q: &[f64],
) -> Result<Vec<[f64; 3]>, ReportError> {
    let n = chain.joints().len();
    let plant = |e: agon_plant::PlantError| ReportError::invalid("chain drawing", e.to_string());
    let mut out = Vec::with_capacity(n + 1);
    let mut y = nalgebra::DVector::zeros(3);
    for k in 1..=n {
        let sub = SerialChain::new(chain.joints()[..k].to_vec(), chain.links()[..k].to_vec())
            .map_err(plant)?;
        let origin = agon_plant::chain::FramePointMap::new(&sub, nalgebra::Vector3::zeros())
            .map_err(plant)?;
        origin.output(&q[..k], &mut y).map_err(plant)?;
        out.push([y[0], y[1], y[2]]);
    }
    let tip = match output {
        agon_plant::ChainOutput::Point(m) => {
            agon_plant::chain::FramePointMap::new(chain, m.point())
                .map_err(plant)?
                .output(q, &mut y)
                .map_err(plant)?;
            [y[0], y[1], y[2]]
        }
        agon_plant::ChainOutput::Ta81(m) => {
            // (x, y, z, phi_4): the first three are the tip's position.
            let mut t = nalgebra::DVector::zeros(m.ny());
            m.output(q, &mut t).map_err(plant)?;
            [t[0], t[1], t[2]]
        }
    };
    out.push(tip);
    Ok(out)
}

/// `v` with at most 4 significant digits per value, comma-separated.
fn short(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:.4}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Draws `plant.png` of a chain: its links at the start `q0` (joint origins joined,
/// ending at the output map's tip) and, given the target pose `target`
/// ([`agon_verify::arm_target_pose`], computed by the caller), the links at that pose;
/// projected on the plane of the two world axes over which the drawing spreads most,
/// with the reach circle about the first joint (radius the sum of the distances
/// between consecutive points at `q0`: for revolute joints an upper bound of the
/// distance the tip can go from the first joint). Returns the figure's caption, which
/// says which pose is which, and when the target's iteration did not converge, says
/// so and draws no target pose (the target point itself is marked when the output is
/// a position).
///
/// # Errors
/// Drawing and I/O failures; a `q0` or pose of the wrong length.
pub(crate) fn chain_drawing(
    dir: &ReportDir,
    chain: &SerialChain,
    output: &agon_plant::ChainOutput,
    q0: &[f64],
    target: Option<&agon_verify::ArmTargetPose>,
) -> Result<String, ReportError> {
    let nq = chain.joints().len();
    if q0.len() != nq {
        return Err(ReportError::invalid(
            "chain drawing",
            format!("q0 has {} values for {nq} joints", q0.len()),
        ));
    }
    let pts = chain_points(chain, output, q0)?;
    let pose = match target.map(|t| &t.outcome) {
        Some(agon_verify::IkOutcome::Converged(p)) => {
            if p.q.len() != nq {
                return Err(ReportError::invalid(
                    "chain drawing",
                    format!("the target pose has {} values for {nq} joints", p.q.len()),
                ));
            }
            Some(chain_points(chain, output, &p.q)?)
        }
        _ => None,
    };
    let reach: f64 = pts
        .windows(2)
        .map(|w| {
            ((w[1][0] - w[0][0]).powi(2)
                + (w[1][1] - w[0][1]).powi(2)
                + (w[1][2] - w[0][2]).powi(2))
            .sqrt()
        })
        .sum();
    // The two axes with the largest spread over both poses; ties keep (x, z), then (x, y).
    let all: Vec<[f64; 3]> = pts.iter().chain(pose.iter().flatten()).copied().collect();
    let spread = |a: usize| {
        let v = all.iter().map(|p| p[a]);
        v.clone().fold(f64::NEG_INFINITY, f64::max) - v.fold(f64::INFINITY, f64::min)
    };
    let (a, b) = if spread(1) > spread(2) {
        (0, 1)
    } else {
        (0, 2)
    };
    let name = ["x [m]", "y [m]", "z [m]"];
    let c = pts[0];
    let circle: Vec<(f64, f64)> = (0..=128)
        .map(|i| {
            let t = std::f64::consts::TAU * f64::from(i) / 128.0;
            (c[a] + reach * t.cos(), c[b] + reach * t.sin())
        })
        .collect();
    let xs = |p: &[[f64; 3]]| p.iter().map(|p| p[a]).collect::<Vec<_>>();
    let ys = |p: &[[f64; 3]]| p.iter().map(|p| p[b]).collect::<Vec<_>>();
    let title = if target.is_some() {
        "Chain: links at the start q0 and at the target pose, and the reach"
    } else {
        "Chain: links at the start q0 and the reach"
    };
    let mut plot = LinePlot::new(title)
        .x_label(name[a])
        .y_label(name[b])
        .equal_aspect(true)
        .size(800, 800)
        .series(Series::new("links at q0", xs(&pts), ys(&pts)).with_color(PALETTE[0]))
        .series(
            Series::new("joint origins and tip at q0", xs(&pts), ys(&pts))
                .with_style(LineStyle::Points)
                .with_color(PALETTE[1]),
        );
    if let Some(p) = &pose {
        plot = plot
            .series(
                Series::new("links at the target pose", xs(p), ys(p))
                    .with_style(LineStyle::Dashed)
                    .with_color(PALETTE[3]),
            )
            .series(
                Series::new("joint origins and tip at the target pose", xs(p), ys(p))
                    .with_style(LineStyle::Points)
                    .with_color(PALETTE[4]),
            );
    }
    // A position output's target point, marked also when it is not reached.
    let position_target = target.and_then(|t| t.position);
    if let Some(p) = position_target {
        plot = plot.series(
            Series::new("target y_d (position)", vec![p[a]], vec![p[b]])
                .with_style(LineStyle::Points)
                .with_color(PALETTE[5]),
        );
    }
    plot = plot.series(
        Series::new(
            format!("reach {reach:.3} m about the first joint"),
            circle.iter().map(|p| p.0).collect(),
            circle.iter().map(|p| p.1).collect(),
        )
        .with_style(LineStyle::Dashed)
        .with_color(PALETTE[2]),
    );
    dir.write_png_with(PLANT_PNG, |p| plot.write_png(p))?;
    let base = "The chain's links at the start q0 (solid, joint origins and the tip of the output map), projected on the plane it spreads most in, with the reach circle about the first joint.";
    let caption = match target {
        None => base.to_string(),
        Some(t) => match &t.outcome {
            agon_verify::IkOutcome::Converged(p) if t.joint_space => format!(
                "{base} Dashed: the links at the target pose, the joint-space reference's final q_d = ({})",
                short(&p.q)
            ) + ".",
            agon_verify::IkOutcome::Converged(p) => format!(
                "{base} Dashed: the links at the target pose q = ({}), which reaches the reference's final point y_d = ({}) to {:.1e} by damped least squares (Wampler 1986; Nakamura and Hanafusa 1986) from the run's final q in {} iterations.",
                short(&p.q),
                short(&t.target),
                p.residual,
                p.iterations
            ),
            agon_verify::IkOutcome::NotConverged { residual, iterations } => format!(
                "{base} No target pose is drawn: the reference's final point y_d = ({}) is outside the chain's reach (or at a singularity): damped least squares from the run's final q came no closer than {:.3e} to it in {} iterations{}.",
                short(&t.target),
                residual,
                iterations,
                if position_target.is_some() { "; the target point is marked" } else { "" }
            ),
        },
    };
    Ok(caption)
}
