//! `[motor]`, `[controller]`, `[trajectory]`, `[simulation]` and `[workspace]`.

use agon_plant::error::Num;
use agon_plant::DcMotor;

use agon_plant::PlantModel;
use agon_synth::{
    pd_gains, AllocationKind, Bound, BoundsError, ControllerDesign, LawKind, PdGains, Reference,
    TorqueBounds,
};
use agon_verify::{IntegratorKind, SimulationDesign};

use crate::check::{checked_arr, checked_vec, finite, opt_arr, positive, Ctx};
use crate::error::DesignError;
use crate::schema::{ControllerSpec, MotorSpec, SimulationSpec, TrajectorySpec, WorkspaceSpec};

/// A checked wrench-feasible-workspace request.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkspaceDesign {
    /// The net forces every grid point must be able to produce.
    pub wrench: agon_synth::WrenchSet,
    /// Grid points per axis.
    pub grid: usize,
}

/// Most RK4 steps a design's simulation may take, for a 4-motor rig (a plant with
/// more actuators is allowed proportionally fewer): a step of the thesis rig with
/// the Clarabel allocation costs about 0.1 ms in a release build, so this is a
/// couple of minutes per run.
pub const MAX_SIM_STEPS: f64 = 1e6;

/// Most output samples a design's simulation may record (each is kept in memory).
pub const MAX_SIM_SAMPLES: f64 = 1e6;

pub(crate) fn build_motor(m: &MotorSpec, ctx: &Ctx<'_>) -> Result<DcMotor, DesignError> {
    let base = DcMotor::clifton_jdth_2250();
    let r = positive(
        ctx,
        "motor",
        "resistance",
        m.resistance.unwrap_or(base.resistance),
    )?;
    let kt = positive(
        ctx,
        "motor",
        "torque_constant",
        m.torque_constant.unwrap_or(base.torque_constant),
    )?;
    let ke = positive(
        ctx,
        "motor",
        "back_emf_constant",
        m.back_emf_constant.unwrap_or(base.back_emf_constant),
    )?;
    let u = positive(
        ctx,
        "motor",
        "voltage_limit",
        m.voltage_limit.unwrap_or(base.voltage_limit),
    )?;
    DcMotor::new(r, kt, ke, u).map_err(|e| ctx.plant_at("motor", "resistance", e))
}

pub(crate) fn build_controller(
    c: &ControllerSpec,
    ctx: &Ctx<'_>,
) -> Result<ControllerDesign, DesignError> {
    let key = c.law.as_deref().unwrap_or("computed-torque");
    let Some(law) = LawKind::from_key(key) else {
        return Err(ctx.err(
            "controller",
            "law",
            format!("unknown law \"{key}\": expected {}", LawKind::expected()),
        ));
    };
    let gains = match (c.wn, c.zeta, c.kp, c.kv) {
        (Some(wn), Some(zeta), None, None) => {
            positive(ctx, "controller", "wn", wn)?;
            positive(ctx, "controller", "zeta", zeta)?;
            pd_gains(wn, zeta).map_err(|e| ctx.synth_at("controller", "wn", e))?
        }
        (None, None, Some(kp), Some(kv)) => {
            positive(ctx, "controller", "kp", kp)?;
            positive(ctx, "controller", "kv", kv)?;
            PdGains::from_kp_kv(kp, kv)
        }
        (None, None, None, None) => {
            pd_gains(125.6, 0.707).map_err(|e| ctx.synth_at("controller", "wn", e))?
        }
        _ => {
            return Err(ctx.err(
                "controller",
                if c.kp.is_some() || c.kv.is_some() {
                    "kp"
                } else {
                    "wn"
                },
                "expected either both wn and zeta, or both kp and kv",
            ))
        }
    };
    let bias_torque = c.bias_torque.unwrap_or(0.055);
    if !bias_torque.is_finite() || bias_torque < 0.0 {
        return Err(ctx.err(
            "controller",
            "bias_torque",
            format!(
                "expected a finite number >= 0 (N m), got {}",
                Num(bias_torque)
            ),
        ));
    }
    if let Some(t) = c.torque_ref {
        if !t.is_finite() {
            return Err(ctx.err(
                "controller",
                "torque_ref",
                format!("expected a finite number (N m), got {}", Num(t)),
            ));
        }
    }
    let allocation = match c.allocation.as_deref().unwrap_or("bias") {
        "bias" => {
            if c.torque_ref.is_some() {
                return Err(ctx.err(
                    "controller",
                    "torque_ref",
                    "only for allocation = \"clarabel\" or \"fast\"",
                ));
            }
            AllocationKind::Bias { bias_torque }
        }
        kind @ ("clarabel" | "fast") => AllocationKind::Qp {
            fast: kind == "fast",
            torque_ref: c.torque_ref,
        },
        other => {
            return Err(ctx.err(
                "controller",
                "allocation",
                format!(
                    "unknown allocation \"{other}\": expected \"clarabel\", \"fast\" or \"bias\""
                ),
            ))
        }
    };
    let t_min = c.torque_min.unwrap_or(0.0);
    // Absent: unbounded; written: a finite number (TOML's `inf` is refused).
    let t_max = match c.torque_max {
        Some(t) => finite(ctx, "controller", "torque_max", t)?,
        None => f64::INFINITY,
    };
    // The allocator's rule (TorqueBounds), plus a design's own: a band, T_max > T_min.
    let wrong = match TorqueBounds::uniform(1, t_min, t_max) {
        Err(BoundsError::Crossed { .. }) => Some(Bound::Max),
        Err(e) => Some(e.bound()),
        Ok(_) if t_max <= t_min => Some(Bound::Max),
        Ok(_) => None,
    };
    match wrong {
        Some(Bound::Min) => {
            return Err(ctx.err(
                "controller",
                "torque_min",
                format!(
                    "expected a finite number >= 0 (N m; tendons only pull), got {}",
                    Num(t_min)
                ),
            ))
        }
        Some(Bound::Max) => {
            return Err(ctx.err(
                "controller",
                "torque_max",
                format!(
                    "expected a number > torque_min = {}, got {}",
                    Num(t_min),
                    Num(t_max)
                ),
            ))
        }
        None => {}
    }
    Ok(ControllerDesign {
        law,
        gains,
        allocation,
        torque_bounds: [t_min, t_max],
        bias_torque,
    })
}

pub(crate) fn build_trajectory(
    t: &TrajectorySpec,
    ctx: &Ctx<'_>,
) -> Result<Reference, DesignError> {
    match t.kind.as_deref().unwrap_or("circle") {
        "circle" => {
            ctx.refuse(
                "trajectory",
                &[("target", t.target.is_some())],
                "target is for kind = \"set-point\", not \"circle\"",
            )?;
            let center = opt_arr::<2>(ctx, "trajectory", "center", t.center.as_ref(), [0.0; 2])?;
            let radius = positive(ctx, "trajectory", "radius", t.radius.unwrap_or(0.04))?;
            let omega = finite(ctx, "trajectory", "omega", t.omega.unwrap_or(5.0))?;
            let phase = finite(ctx, "trajectory", "phase", t.phase.unwrap_or(0.0))?;
            Reference::circle(center, radius, omega, phase)
                .map_err(|e| ctx.synth_at("trajectory", "radius", e))
        }
        "set-point" => {
            ctx.refuse(
                "trajectory",
                &[
                    ("center", t.center.is_some()),
                    ("radius", t.radius.is_some()),
                    ("omega", t.omega.is_some()),
                    ("phase", t.phase.is_some()),
                ],
                "center, radius, omega and phase are for kind = \"circle\", not \"set-point\"",
            )?;
            let target = t
                .target
                .as_ref()
                .ok_or_else(|| ctx.err("trajectory", "target", "missing: expected [x, y] (m)"))?;
            let q = checked_vec(ctx, "trajectory", "target", target, 2)?;
            Ok(Reference::SetPoint { q })
        }
        other => Err(ctx.err(
            "trajectory",
            "kind",
            format!("unknown kind \"{other}\": expected \"circle\" or \"set-point\""),
        )),
    }
}

/// The simulation setup, with the work estimated up front: an RK4 run takes
/// `duration / step` steps, each costing about `n_actuators / 4` times a step of
/// the 4-motor thesis rig; more than [`MAX_SIM_STEPS`] such steps, or more than
/// [`MAX_SIM_SAMPLES`] output samples, is refused.
pub(crate) fn build_simulation(
    s: &SimulationSpec,
    n_actuators: usize,
    ctx: &Ctx<'_>,
) -> Result<SimulationDesign, DesignError> {
    let duration = positive(ctx, "simulation", "duration", s.duration.unwrap_or(1.26))?;
    let output_step = positive(
        ctx,
        "simulation",
        "output_step",
        s.output_step.unwrap_or(1e-3),
    )?;
    if output_step > duration {
        return Err(ctx.err(
            "simulation",
            "output_step",
            format!(
                "expected at most duration = {} s, got {}",
                Num(duration),
                Num(output_step)
            ),
        ));
    }
    let samples = duration / output_step;
    if samples > MAX_SIM_SAMPLES {
        return Err(ctx.err(
            "simulation",
            "output_step",
            format!(
                "{output_step:e} s over duration = {duration} s is {samples:.1e} output samples; at most {MAX_SIM_SAMPLES:.1e} allowed"
            ),
        ));
    }
    let integrator = match s.method.as_deref().unwrap_or("rk4") {
        "rk4" => {
            ctx.refuse(
                "simulation",
                &[("rtol", s.rtol.is_some()), ("atol", s.atol.is_some())],
                "rtol and atol are for method = \"dopri5\"; rk4 takes a fixed step",
            )?;
            let step = positive(ctx, "simulation", "step", s.step.unwrap_or(1e-4))?;
            let ratio = output_step / step;
            if step > output_step || (ratio - ratio.round()).abs() > 1e-9 * ratio {
                return Err(ctx.err(
                    "simulation",
                    "step",
                    format!(
                        "expected a step that divides output_step = {} s, got {}",
                        Num(output_step),
                        Num(step)
                    ),
                ));
            }
            let scale = (n_actuators as f64 / 4.0).max(1.0);
            let steps = duration / step;
            let limit = MAX_SIM_STEPS / scale;
            if steps > limit {
                return Err(ctx.err(
                    "simulation",
                    "step",
                    format!(
                        "{step:e} s over duration = {duration} s is {steps:.1e} steps; at most {limit:.1e} allowed for this plant"
                    ),
                ));
            }
            IntegratorKind::Rk4 { step }
        }
        "dopri5" => {
            ctx.refuse(
                "simulation",
                &[("step", s.step.is_some())],
                "dopri5 chooses its own steps from rtol and atol",
            )?;
            IntegratorKind::Dopri5 {
                rtol: positive(ctx, "simulation", "rtol", s.rtol.unwrap_or(1e-8))?,
                atol: positive(ctx, "simulation", "atol", s.atol.unwrap_or(1e-10))?,
            }
        }
        other => {
            return Err(ctx.err(
                "simulation",
                "method",
                format!("unknown method \"{other}\": expected \"rk4\" or \"dopri5\""),
            ))
        }
    };
    let control = match s.control.as_deref().unwrap_or("sampled") {
        "sampled" => {
            let period = positive(
                ctx,
                "simulation",
                "control_period",
                s.control_period
                    .unwrap_or(agon_verify::DEFAULT_CONTROL_PERIOD),
            )?;
            let ratio = output_step / period;
            if period > output_step || (ratio - ratio.round()).abs() > 1e-9 * ratio {
                return Err(ctx.err(
                    "simulation",
                    "control_period",
                    format!(
                        "expected a period that divides output_step = {} s (so every recorded sample is a control instant), got {}",
                        Num(output_step),
                        Num(period)
                    ),
                ));
            }
            agon_plant::sim::ControlMode::Sampled { period }
        }
        "continuous" => {
            ctx.refuse(
                "simulation",
                &[("control_period", s.control_period.is_some())],
                "control_period is for control = \"sampled\"; a continuous law has none",
            )?;
            agon_plant::sim::ControlMode::Continuous
        }
        other => {
            return Err(ctx.err(
                "simulation",
                "control",
                format!("unknown control \"{other}\": expected \"sampled\" or \"continuous\""),
            ))
        }
    };
    Ok(SimulationDesign {
        duration,
        output_step,
        integrator,
        control,
    })
}

/// The wrench set: `box` needs `fx` and `fy`, `disk` needs `center` and `radius`
/// (no defaults), `trajectory` takes neither. A `[workspace]` without `wrench`
/// is a box, by default `fx = fy = [-1, 1]` N.
pub(crate) fn build_workspace(
    w: &WorkspaceSpec,
    plant: &PlantModel,
    trajectory: &Reference,
    ctx: &Ctx<'_>,
) -> Result<WorkspaceDesign, DesignError> {
    use agon_synth::WrenchSet;
    let grid = w.grid.unwrap_or(81);
    if !(2..=2001).contains(&grid) {
        return Err(ctx.err(
            "workspace",
            "grid",
            format!("expected 2..=2001 points per axis, got {grid}"),
        ));
    }
    let written = w.wrench.is_some();
    let range = |key: &str, r: Option<&Vec<f64>>| -> Result<[f64; 2], DesignError> {
        let r = match r {
            Some(r) => checked_arr::<2>(ctx, "workspace", key, r)?,
            None if written => {
                return Err(ctx.err(
                    "workspace",
                    key,
                    format!("missing: wrench = \"box\" needs {key} = [min, max] (N)"),
                ))
            }
            None => [-1.0, 1.0],
        };
        if r[0] > r[1] {
            return Err(ctx.err(
                "workspace",
                key,
                format!("expected [min, max] with min <= max, got {r:?}"),
            ));
        }
        Ok(r)
    };
    let wrench = match w.wrench.as_deref().unwrap_or("box") {
        "box" => {
            ctx.refuse(
                "workspace",
                &[
                    ("center", w.center.is_some()),
                    ("radius", w.radius.is_some()),
                ],
                "center and radius are for wrench = \"disk\", not \"box\"",
            )?;
            WrenchSet::Box {
                fx: range("fx", w.fx.as_ref())?,
                fy: range("fy", w.fy.as_ref())?,
            }
        }
        "disk" => {
            ctx.refuse(
                "workspace",
                &[("fx", w.fx.is_some()), ("fy", w.fy.is_some())],
                "fx and fy are for wrench = \"box\", not \"disk\"",
            )?;
            let center = match &w.center {
                Some(c) => checked_arr::<2>(ctx, "workspace", "center", c)?,
                None => {
                    return Err(ctx.err(
                        "workspace",
                        "center",
                        "missing: wrench = \"disk\" needs center = [fx, fy] (N)",
                    ))
                }
            };
            let radius = w.radius.ok_or_else(|| {
                ctx.err(
                    "workspace",
                    "radius",
                    "missing: wrench = \"disk\" needs radius (N)",
                )
            })?;
            if !radius.is_finite() || radius < 0.0 {
                return Err(ctx.err(
                    "workspace",
                    "radius",
                    format!("expected a finite number >= 0 (N), got {}", Num(radius)),
                ));
            }
            WrenchSet::Disk { center, radius }
        }
        "trajectory" => {
            ctx.refuse(
                "workspace",
                &[
                    ("fx", w.fx.is_some()),
                    ("fy", w.fy.is_some()),
                    ("center", w.center.is_some()),
                    ("radius", w.radius.is_some()),
                ],
                "wrench = \"trajectory\" takes its forces from the reference",
            )?;
            let mass = match plant {
                PlantModel::TendonStiff(p) => p.params.mass,
                PlantModel::TendonElastic(p) => p.params.mass,
                PlantModel::Chain { .. } => {
                    return Err(ctx.err("workspace", "wrench", "\"trajectory\" needs a tendon rig"))
                }
            };
            // The net force the workpiece needs along the reference: m qdd_d(t),
            // sampled over one period (a circle) or at the set point.
            let period = match trajectory {
                Reference::Circle { omega, .. } if *omega != 0.0 => {
                    2.0 * std::f64::consts::PI / omega.abs()
                }
                _ => 0.0,
            };
            let list = (0..64)
                .map(|k| {
                    let a = trajectory.at(period * k as f64 / 64.0).qdd;
                    [mass * a[0], mass * a[1]]
                })
                .collect();
            WrenchSet::List(list)
        }
        other => {
            return Err(ctx.err(
                "workspace",
                "wrench",
                format!(
                    "unknown wrench set \"{other}\": expected \"box\", \"disk\" or \"trajectory\""
                ),
            ))
        }
    };
    Ok(WorkspaceDesign { wrench, grid })
}

/// A checked `[verify]` table (every field optional: the command line and the
/// defaults fill the rest).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct VerifyDesign {
    /// Properties to check; empty: every one that applies.
    pub properties: Vec<String>,
    /// Points per property.
    pub samples: Option<u64>,
    /// Sampler seed.
    pub seed: Option<u64>,
    /// Sampler.
    pub sampler: Option<agon_verify::Sampler>,
    /// Largest sampled speed.
    pub qd_max: Option<f64>,
    /// The configuration region.
    pub region: Option<Vec<f64>>,
}

impl VerifyDesign {
    /// The options `agon verify DESIGN` runs with no flag given: this table's samples
    /// (else 10 000), seed (else 1), sampler (else scrambled Sobol), region (else the
    /// plant's whole configuration box) and `qd_max` (else 0.5), its properties (else
    /// every one that applies), no margin maps. `agon report`'s verification stage
    /// starts from the same options, so its verdicts are `agon verify`'s.
    pub fn suite_options(&self) -> agon_verify::SuiteOptions {
        let d = agon_verify::SampleOptions::default();
        agon_verify::SuiteOptions {
            sample: agon_verify::SampleOptions {
                samples: self.samples.unwrap_or(d.samples),
                seed: self.seed.unwrap_or(d.seed),
                sampler: self.sampler.unwrap_or(d.sampler),
                ..d
            },
            only: self.properties.clone(),
            region: self.region.clone(),
            qd_max: self.qd_max.unwrap_or(DEFAULT_VERIFY_QD_MAX),
            ..agon_verify::SuiteOptions::default()
        }
    }
}

/// The properties `agon verify` checks for a design of `plan` on `plant` (what
/// [`crate::verify`] accepts): a stiff rig's design all of
/// [`agon_verify::suite::applicable`]'s, the other plans the model's and `lyapunov`
/// along their own run.
pub fn verify_properties_for(plan: &crate::plan::Plan, plant: &PlantModel) -> Vec<&'static str> {
    if matches!(plan, crate::plan::Plan::Stiff) {
        agon_verify::suite::applicable(plant, true)
    } else {
        let mut out = agon_verify::suite::applicable(plant, false);
        out.push("lyapunov");
        out
    }
}

/// Every property `[verify] properties` lists applies to the design's plan: one that
/// does not is bad input, found at load (exit 2 naming `verify.properties[i]` and its
/// line), not when the check runs.
pub(crate) fn check_verify_applies(
    v: &VerifyDesign,
    plan: &crate::plan::Plan,
    plant: &PlantModel,
    ctx: &Ctx<'_>,
) -> Result<(), DesignError> {
    let ok = verify_properties_for(plan, plant);
    for (i, p) in v.properties.iter().enumerate() {
        if !ok.contains(&p.as_str()) {
            return Err(ctx.err(
                "verify",
                &format!("properties[{i}]"),
                format!(
                    "\"{p}\" does not apply to {} designs: expected one of {}",
                    plan.name(),
                    ok.join(", ")
                ),
            ));
        }
    }
    Ok(())
}

/// Largest sampled speed per coordinate when neither `[verify] qd_max` nor `--qd-max`
/// says (m/s or rad/s).
pub const DEFAULT_VERIFY_QD_MAX: f64 = 0.5;

/// Most points per property a design may ask for (about an hour for the slowest
/// property, the static Clarabel allocation, on one core).
pub const MAX_VERIFY_SAMPLES: u64 = 100_000_000;

pub(crate) fn build_verify(
    v: &crate::schema::VerifySpec,
    plant: &PlantModel,
    ctx: &Ctx<'_>,
) -> Result<VerifyDesign, DesignError> {
    let mut properties = Vec::new();
    for (i, p) in v.properties.iter().flatten().enumerate() {
        if !agon_verify::PROPERTIES.contains(&p.as_str()) {
            return Err(ctx.err(
                "verify",
                &format!("properties[{i}]"),
                format!(
                    "unknown property \"{p}\": expected one of {}",
                    agon_verify::PROPERTIES.join(", ")
                ),
            ));
        }
        properties.push(p.clone());
    }
    if let Some(n) = v.samples {
        if n == 0 || n > MAX_VERIFY_SAMPLES {
            return Err(ctx.err(
                "verify",
                "samples",
                format!("expected 1 to {MAX_VERIFY_SAMPLES} points per property, got {n}"),
            ));
        }
    }
    let sampler = match &v.sampler {
        None => None,
        Some(k) => Some(agon_verify::Sampler::from_key(k).ok_or_else(|| {
            ctx.err(
                "verify",
                "sampler",
                format!("unknown sampler \"{k}\": expected sobol, uniform or grid"),
            )
        })?),
    };
    if let Some(q) = v.qd_max {
        if !(q.is_finite() && q >= 0.0) {
            return Err(ctx.err(
                "verify",
                "qd_max",
                format!("expected a finite speed >= 0, got {}", Num(q)),
            ));
        }
    }
    if let Some(r) = &v.region {
        let want = match plant.tendon_geometry() {
            Some(_) => 4,
            None => 2 * plant.system().nq(),
        };
        let what = if want == 4 && plant.tendon_geometry().is_some() {
            "[xmin, xmax, ymin, ymax] (m)".to_string()
        } else {
            format!("lo, hi per joint ({want} numbers)")
        };
        if r.len() != want {
            return Err(ctx.err(
                "verify",
                "region",
                format!("expected {what}, got {} numbers", r.len()),
            ));
        }
        if r.iter().any(|x| !x.is_finite()) || r.chunks(2).any(|p| p[0] > p[1]) {
            return Err(ctx.err(
                "verify",
                "region",
                format!("expected finite pairs lo <= hi: {what}"),
            ));
        }
    }
    Ok(VerifyDesign {
        properties,
        samples: v.samples,
        seed: v.seed,
        sampler,
        qd_max: v.qd_max,
        region: v.region.clone(),
    })
}
