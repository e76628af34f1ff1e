//! Which closed loop a design describes, beyond the stiff rig's law and allocation:
//! decentralized control on a stiff rig (`law = "decentralized"`, docs/models.md 4.5)
//! or the composite law on an elastic rig (`law = "composite"`, docs/models.md 4.4).

use agon_plant::PlantModel;
use agon_synth::{
    CompositeDesign, ControllerDesign, DecentralizedDesign, EtaRate, FastGains, ObserverDesign,
    SlidingMode, VelocityFilter, VelocitySource,
};
use agon_verify::{DecentralizedSetup, ElasticSetup, ObserverGain, Pretension, Setup};

use crate::check::{opt_arr, positive, Ctx};
use crate::error::DesignError;
use crate::schema::ControllerSpec;
use agon_plant::error::Num;

/// The closed loop of a design.
#[derive(Debug, Clone, PartialEq)]
pub enum Plan {
    /// A stiff rig under a registered law and an allocation: [`Setup`] as it is.
    Stiff,
    /// Decentralized control of a stiff rig, each motor with its disturbance observer.
    Decentralized(Box<DecentralizedSetup>),
    /// The composite (slow + fast) law on an elastic rig.
    Elastic(Box<ElasticSetup>),
    /// A law of [TA81] or [K87] on a serial chain, tracking a task-space reference.
    Arm(Box<ArmPlan>),
}

impl Plan {
    /// Its name in messages and summaries.
    pub fn name(&self) -> &'static str {
        match self {
            Plan::Stiff => "stiff tendon rig",
            Plan::Decentralized(_) => "decentralized control",
            Plan::Elastic(_) => "composite control of the elastic rig",
            Plan::Arm(_) => "serial chain",
        }
    }
}

/// The keys that belong to one plan only, with the plan they belong to.
const PLAN_KEYS: &[(&str, &str)] = &[
    ("slow_law", "composite"),
    ("fast_gains", "composite"),
    ("sliding", "composite"),
    ("eta_rate", "composite"),
    ("observer", "composite"),
    ("observer_decay", "composite"),
    ("observer_region", "composite"),
    ("observer_gains", "decentralized"),
    ("velocity", "decentralized"),
    ("filter", "decentralized"),
];

/// A chain's closed loop: what [`ArmPlan::setup`] builds an [`agon_verify::ArmSetup`] from.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmPlan {
    /// The chain.
    pub chain: agon_plant::SerialChain,
    /// Its output map (the task coordinates).
    pub output: agon_plant::ChainOutput,
    /// The law.
    pub law: agon_synth::LawKind,
    /// Its scalar gains.
    pub gains: agon_synth::PdGains,
    /// Its diagonal matrix gains, when given.
    pub diagonal: Option<agon_synth::DiagonalGains>,
    /// The task-space reference.
    pub reference: agon_verify::ArmReference,
    /// Start (joint angles, rad or m) and rates.
    pub q0: Vec<f64>,
    /// Start rates.
    pub qd0: Vec<f64>,
    /// Simulated time (s).
    pub duration: f64,
    /// Output step (s).
    pub output_step: f64,
    /// Digital (zero-order hold) or continuous.
    pub control: agon_plant::sim::ControlMode,
    /// Integrator.
    pub integrator: agon_verify::IntegratorKind,
    /// Settling band of the task error.
    pub settle_band: f64,
    /// The crank task ([TA81] 4): feedback, period (s) and Baumgarte gain (1/s); the
    /// law is then task PD on the crank's coordinates, `law` unused.
    pub crank: Option<(agon_synth::CrankFeedback, f64, f64)>,
}

impl ArmPlan {
    /// The run settings of the design on a runner's setup: duration, output step,
    /// integrator, settling band, and digital or continuous control.
    fn apply_run(&self, s: &mut agon_verify::ArmSetup) {
        s.duration = self.duration;
        s.output_step = self.output_step;
        s.integrator = self.integrator;
        s.settle_band = self.settle_band;
        s.control = match self.control {
            agon_plant::sim::ControlMode::Sampled { period } => {
                agon_verify::ArmControl::Sampled { period }
            }
            agon_plant::sim::ControlMode::Continuous => agon_verify::ArmControl::Continuous,
        };
    }

    /// The runner's setup, with the law built for the chain's output map.
    ///
    /// # Errors
    /// The law's refusal (e.g. a gain diagonal of the wrong length).
    pub fn setup(&self) -> Result<agon_verify::ArmSetup, agon_verify::VerifyError> {
        if let Some((feedback, period, baumgarte)) = self.crank {
            let four = |v: &[f64]| -> [f64; 4] {
                std::array::from_fn(|k| v.get(k).copied().unwrap_or(0.0))
            };
            let (w, d) = match &self.diagonal {
                Some(g) => (four(&g.kp), four(&g.kd)),
                None => ([self.gains.kp; 4], [self.gains.kv; 4]),
            };
            let q0 = four(&self.q0);
            let mut s = agon_verify::reproduce::crank_setup(q0, w, d, feedback, period, baumgarte)?;
            self.apply_run(&mut s);
            return Ok(s);
        }
        let target = match &self.reference {
            agon_verify::ArmReference::SetPoint { y } => y.clone(),
            agon_verify::ArmReference::Path { target, .. } => target.clone(),
            agon_verify::ArmReference::Crank { .. } => Vec::new(),
        };
        let r = agon_synth::Reference::SetPoint { q: target };
        let law = match &self.diagonal {
            Some(d) => {
                self.law
                    .build_for_output_diagonal(&self.chain, &self.output, &self.gains, d, &r)?
            }
            None => self
                .law
                .build_for_output(&self.chain, &self.output, &self.gains, &r)?,
        };
        let mut s = agon_verify::ArmSetup::new(
            self.chain.clone(),
            agon_verify::ArmOutput::Chain(self.output.clone()),
            std::sync::Arc::from(law),
            self.reference.clone(),
            self.q0.clone(),
        );
        s.qd0 = self.qd0.clone();
        self.apply_run(&mut s);
        Ok(s)
    }
}

/// The arm plan of a chain design with a `[task]` table (or a joint-space law).
pub(crate) fn build_arm_plan(
    raw: &crate::schema::DesignFile,
    setup: &Setup,
    ctx: &Ctx<'_>,
) -> Result<Option<ArmPlan>, DesignError> {
    let PlantModel::Chain { chain, output } = &setup.plant else {
        if raw.task.is_some() {
            return Err(ctx.err(
                "task",
                "kind",
                "does not apply here: [task] is for chain plants",
            ));
        }
        return Ok(None);
    };
    let c = &raw.controller;
    let Some(task) = &raw.task else {
        return Ok(None);
    };
    let law = setup.controller.law;
    let crank_law = c.law.as_deref() == Some("crank-pd");
    if crank_law != (task.kind.as_deref() == Some("crank")) {
        return Err(ctx.err(
            "controller",
            "law",
            "law = \"crank-pd\" goes with [task] kind = \"crank\", and only with it",
        ));
    }
    let ny = agon_plant::OutputMap::ny(output);
    let diag = |key: &str, v: &Option<Vec<f64>>| -> Result<Option<Vec<f64>>, DesignError> {
        match v {
            None => Ok(None),
            Some(v) => {
                if v.is_empty() || v.iter().any(|x| !x.is_finite() || *x <= 0.0) {
                    return Err(ctx.err(
                        "controller",
                        key,
                        "expected positive finite numbers, one per fed-back coordinate",
                    ));
                }
                Ok(Some(v.clone()))
            }
        }
    };
    let diagonal = match (diag("kp_diag", &c.kp_diag)?, diag("kd_diag", &c.kd_diag)?) {
        (Some(kp), Some(kd)) => Some(agon_synth::DiagonalGains { kp, kd }),
        (None, None) => None,
        _ => {
            return Err(ctx.err(
                "controller",
                if c.kp_diag.is_some() {
                    "kd_diag"
                } else {
                    "kp_diag"
                },
                "expected both kp_diag and kd_diag",
            ))
        }
    };
    let mut y0v = nalgebra::DVector::zeros(ny);
    agon_plant::OutputMap::output(output, &setup.q0, &mut y0v)
        .map_err(|e| ctx.plant_at("initial", "q", e))?;
    let y0: Vec<f64> = y0v.iter().copied().collect();
    if crank_law {
        if !matches!(output, agon_plant::ChainOutput::Ta81(_)) || setup.q0.len() != 4 {
            return Err(ctx.err(
                "task",
                "kind",
                "kind = \"crank\" is the [TA81] arm's crank: expected plant preset = \"ta81-arm\"",
            ));
        }
        ctx.refuse(
            "task",
            &[("target", task.target.is_some()), ("offset", task.offset.is_some()), ("duration", task.duration.is_some()), ("profile", task.profile.is_some())],
            "the crank's reference is its turn: radius and height from the start, one turn per period",
        )?;
        let feedback = match task.feedback.as_deref().unwrap_or("all") {
            "all" => agon_synth::CrankFeedback::All,
            "free" => agon_synth::CrankFeedback::Free,
            "crank-angle" => agon_synth::CrankFeedback::CrankAngleOnly,
            other => {
                return Err(ctx.err(
                    "task",
                    "feedback",
                    format!(
                    "unknown feedback \"{other}\": expected \"all\", \"free\" or \"crank-angle\""
                ),
                ))
            }
        };
        let period = positive(ctx, "task", "period", task.period.unwrap_or(10.0))?;
        let baumgarte = positive(ctx, "task", "baumgarte", task.baumgarte.unwrap_or(20.0))?;
        let s = &setup.simulation;
        let plan = ArmPlan {
            chain: chain.clone(),
            output: output.clone(),
            law,
            gains: setup.controller.gains,
            diagonal,
            reference: agon_verify::ArmReference::SetPoint { y: Vec::new() },
            q0: setup.q0.clone(),
            qd0: setup.qd0.clone(),
            duration: s.duration,
            output_step: s.output_step,
            control: s.control,
            integrator: s.integrator,
            settle_band: positive(ctx, "task", "settle_band", task.settle_band.unwrap_or(1e-3))?,
            crank: Some((feedback, period, baumgarte)),
        };
        plan.setup()
            .map_err(|e| ctx.err("controller", "kp_diag", e.to_string()))?;
        return Ok(Some(plan));
    }
    ctx.refuse(
        "task",
        &[
            ("period", task.period.is_some()),
            ("feedback", task.feedback.is_some()),
            ("baumgarte", task.baumgarte.is_some()),
        ],
        "period, feedback and baumgarte are for kind = \"crank\"",
    )?;
    let target = match (&task.target, &task.offset) {
        (Some(t), None) => crate::check::checked_vec(ctx, "task", "target", t, ny)?,
        (None, Some(o)) => {
            let o = crate::check::checked_vec(ctx, "task", "offset", o, ny)?;
            y0.iter().zip(&o).map(|(a, b)| a + b).collect()
        }
        (Some(_), Some(_)) => return Err(ctx.err("task", "offset", "expected target or offset, not both")),
        (None, None) => return Err(ctx.err("task", "target", format!("missing: expected target = [{ny} numbers] or offset = [{ny} numbers] from the start's y"))),
    };
    let reference = match task.kind.as_deref().unwrap_or("set-point") {
        "set-point" => {
            ctx.refuse(
                "task",
                &[
                    ("duration", task.duration.is_some()),
                    ("profile", task.profile.is_some()),
                ],
                "duration and profile are for kind = \"path\"",
            )?;
            agon_verify::ArmReference::SetPoint { y: target }
        }
        "path" => {
            let duration = positive(ctx, "task", "duration", task.duration.unwrap_or(2.0))?;
            let profile = match task.profile.as_deref().unwrap_or("ramp") {
                "ramp" => agon_verify::PathProfile::Ramp,
                "quintic" => agon_verify::PathProfile::Quintic,
                other => {
                    return Err(ctx.err(
                        "task",
                        "profile",
                        format!("unknown profile \"{other}\": expected \"ramp\" or \"quintic\""),
                    ))
                }
            };
            agon_verify::ArmReference::Path {
                start: y0,
                target,
                duration,
                profile,
            }
        }
        other => {
            return Err(ctx.err(
                "task",
                "kind",
                format!("unknown kind \"{other}\": expected \"set-point\" or \"path\""),
            ))
        }
    };
    let s = &setup.simulation;
    let plan = ArmPlan {
        chain: chain.clone(),
        output: output.clone(),
        law,
        gains: setup.controller.gains,
        diagonal,
        reference,
        q0: setup.q0.clone(),
        qd0: setup.qd0.clone(),
        duration: s.duration,
        output_step: s.output_step,
        control: s.control,
        integrator: s.integrator,
        settle_band: positive(ctx, "task", "settle_band", task.settle_band.unwrap_or(1e-3))?,
        crank: None,
    };
    // Build the law once here, so that a refusal names the key now, not at run time.
    plan.setup().map_err(|e| match e {
        agon_verify::VerifyError::Synth(e) => ctx.synth_at("controller", "law", e),
        other => ctx.err("controller", "law", other.to_string()),
    })?;
    Ok(Some(plan))
}

fn present(c: &ControllerSpec, key: &str) -> bool {
    match key {
        "slow_law" => c.slow_law.is_some(),
        "fast_gains" => c.fast_gains.is_some(),
        "sliding" => c.sliding.is_some(),
        "eta_rate" => c.eta_rate.is_some(),
        "observer" => c.observer.is_some(),
        "observer_decay" => c.observer_decay.is_some(),
        "observer_region" => c.observer_region.is_some(),
        "observer_gains" => c.observer_gains.is_some(),
        "velocity" => c.velocity.is_some(),
        "filter" => c.filter.is_some(),
        _ => false,
    }
}

/// The `[controller]` table the stiff-case builder reads for `spec`: a plan's law is
/// replaced by the law its pieces use (the slow law of a composite design, computed
/// torque's gains for decentralized control); keys of another plan are refused.
pub(crate) fn stiff_spec(
    spec: &ControllerSpec,
    plant: &PlantModel,
    ctx: &Ctx<'_>,
) -> Result<ControllerSpec, DesignError> {
    let law = law_of(spec, plant);
    for (key, plan) in PLAN_KEYS {
        if present(spec, key) && law != *plan {
            return Err(ctx.err(
                "controller",
                key,
                format!("does not apply here: {key} is for law = \"{plan}\", not \"{law}\""),
            ));
        }
    }
    let mut s = spec.clone();
    match law {
        "composite" => s.law = Some(spec.slow_law.clone().unwrap_or("computed-torque".into())),
        "decentralized" | "crank-pd" => s.law = Some("computed-torque".into()),
        _ => {}
    }
    Ok(s)
}

/// The law a `[controller]` table names, by default `composite` on an elastic rig and
/// `computed-torque` otherwise.
fn law_of<'a>(spec: &'a ControllerSpec, plant: &PlantModel) -> &'a str {
    spec.law.as_deref().unwrap_or(match plant {
        PlantModel::TendonElastic(_) => "composite",
        _ => "computed-torque",
    })
}

/// The design's plan, from its `[controller]` table and the stiff-case [`Setup`]
/// already built (plant, motor, reference, start, simulation).
pub(crate) fn build_plan(
    spec: &ControllerSpec,
    setup: &Setup,
    pretension_given: bool,
    ctx: &Ctx<'_>,
) -> Result<Plan, DesignError> {
    let law = law_of(spec, &setup.plant);
    let kind_err = |need: &str| {
        ctx.err(
            "controller",
            "law",
            format!("law = \"{law}\" needs plant kind = \"{need}\""),
        )
    };
    let s = &setup.simulation;
    // A tendon rig's start is planar (checked when the setup was built); a chain's is
    // not read here.
    let planar = |v: &[f64]| {
        [
            v.first().copied().unwrap_or(0.0),
            v.get(1).copied().unwrap_or(0.0),
        ]
    };
    let (q0, qd0) = (planar(&setup.q0), planar(&setup.qd0));
    match (law, &setup.plant) {
        ("decentralized", PlantModel::TendonStiff(p)) => {
            let c = &setup.controller;
            let observer = opt_arr(ctx, "controller", "observer_gains", spec.observer_gains.as_ref(), [100.0, 3100.0, -3.0])?;
            let velocity = match spec.velocity.as_deref().unwrap_or("measured") {
                "measured" => {
                    ctx.refuse(
                        "controller",
                        &[("filter", spec.filter.is_some())],
                        "filter is for velocity = \"filter\"",
                    )?;
                    VelocitySource::Measured
                }
                "observer" => VelocitySource::Observer,
                "filter" => {
                    let [a, b] = opt_arr(ctx, "controller", "filter", spec.filter.as_ref(), [1000.0, 1000.0])?;
                    let f = VelocityFilter::new(
                        positive(ctx, "controller", "filter", a)?,
                        positive(ctx, "controller", "filter", b)?,
                    )
                    .map_err(|e| ctx.synth_at("controller", "filter", e))?;
                    VelocitySource::Filter(f)
                }
                other => {
                    return Err(ctx.err(
                        "controller",
                        "velocity",
                        format!("unknown velocity \"{other}\": expected \"measured\", \"filter\" or \"observer\""),
                    ))
                }
            };
            let design = DecentralizedDesign {
                kp: c.gains.kp,
                kv: c.gains.kv,
                bias_torque: c.bias_torque,
                observer,
                velocity,
            };
            design
                .check()
                .map_err(|e| ctx.synth_at("controller", "observer_gains", e))?;
            let mut d = DecentralizedSetup {
                plant: p.clone(),
                motor: setup.motor,
                design,
                reference: setup.reference.clone(),
                q0,
                qd0,
                duration: s.duration,
                output_step: s.output_step,
                integrator: s.integrator,
                control: s.control,
                settle_time: 1.0,
                divergence_threshold: 0.01,
            };
            // "After settling": a third of the run, at most the thesis's 1 s.
            d.settle_time = (s.duration / 3.0).min(1.0);
            Ok(Plan::Decentralized(Box::new(d)))
        }
        ("decentralized", _) => Err(kind_err("tendon-stiff")),
        ("composite", PlantModel::TendonElastic(p)) => {
            let [k1, k2] = opt_arr(ctx, "controller", "fast_gains", spec.fast_gains.as_ref(), [FastGains::THESIS.k1, FastGains::THESIS.k2])?;
            let sliding = match &spec.sliding {
                None => None,
                Some(v) => {
                    let [lambda, alpha, delta] = crate::check::checked_arr::<3>(ctx, "controller", "sliding", v)?;
                    Some(SlidingMode { lambda, alpha, delta })
                }
            };
            let eta_rate = match spec.eta_rate.as_deref().unwrap_or("total") {
                "total" => EtaRate::Total,
                "frozen" => EtaRate::Frozen,
                other => {
                    return Err(ctx.err(
                        "controller",
                        "eta_rate",
                        format!("unknown eta_rate \"{other}\": expected \"total\" or \"frozen\""),
                    ))
                }
            };
            let period = match s.control {
                agon_plant::sim::ControlMode::Sampled { period } => period,
                agon_plant::sim::ControlMode::Continuous => f64::NAN,
            };
            if spec.observer.is_some() && period.is_nan() {
                return Err(ctx.err(
                    "controller",
                    "observer",
                    "the observer runs as a digital observer: expected [simulation] control = \"sampled\"",
                ));
            }
            let observer = match spec.observer.as_deref() {
                None => None,
                Some("lqe-nominal") => {
                    Some(ObserverGain::Lqe(ObserverDesign::thesis(p.n_tendons())))
                }
                Some("lmi") => Some(lmi_observer(spec, p, period, ctx)?),
                Some(other) => {
                    return Err(ctx.err(
                        "controller",
                        "observer",
                        format!("unknown observer \"{other}\": expected \"lqe-nominal\" or \"lmi\""),
                    ))
                }
            };
            if spec.observer.as_deref() != Some("lmi") {
                ctx.refuse(
                    "controller",
                    &[
                        ("observer_decay", spec.observer_decay.is_some()),
                        ("observer_region", spec.observer_region.is_some()),
                    ],
                    "it is for observer = \"lmi\"",
                )?;
            }
            let slow: ControllerDesign = setup.controller.clone();
            let design = CompositeDesign {
                slow,
                fast: FastGains { k1, k2 },
                sliding,
                eta_rate,
            };
            design
                .check()
                .map_err(|e| ctx.synth_at("controller", "fast_gains", e))?;
            Ok(Plan::Elastic(Box::new(ElasticSetup {
                plant: p.clone(),
                pretension: if pretension_given {
                    Pretension::AsGiven
                } else {
                    Pretension::FromAllocation
                },
                motor: setup.motor,
                design,
                observer,
                observer_initial_error: Vec::new(),
                reference: setup.reference.clone(),
                q0,
                qd0,
                duration: s.duration,
                output_step: s.output_step,
                control: s.control,
                integrator: s.integrator,
            })))
        }
        ("composite", _) => Err(kind_err("tendon-elastic")),
        (_, PlantModel::TendonElastic(_)) => Err(ctx.err(
            "controller",
            "law",
            format!("law = \"{law}\" is a stiff-rig law; an elastic rig (kind = \"tendon-elastic\") runs law = \"composite\" (docs/models.md 4.4)"),
        )),
        _ => Ok(Plan::Stiff),
    }
}

/// The decay rate (1/s) an `observer = "lmi"` design certifies when `observer_decay` is
/// not given. On the thesis rig the LMIs on the 5 x 5 grid of `|x| + |y| <= 0.06` are
/// feasible up to 64.56 1/s (docs/models.md 4.6); 20 1/s is well inside that, and an
/// estimation error then falls by `exp(-20 t)` (to 1 % in 0.23 s, a fifth of the thesis
/// circle's 1.26 s revolution).
pub const DEFAULT_OBSERVER_DECAY: f64 = 20.0;

/// `observer = "lmi"`: one constant gain `L` with a quadratic certificate `P` at decay
/// rate `observer_decay` over `|x| + |y| <= observer_region`, by
/// [`agon_synth::elastic::design_lmi_observer`] (LMIs on its default 5 x 5 grid, then
/// checked at the polytope's vertices and on a dense grid; docs/models.md 4.6 route (b)).
/// The decay rate may not exceed `1 / period`: the digital observer's measurement is
/// refreshed once per control period, so no faster decay is realized.
fn lmi_observer(
    spec: &ControllerSpec,
    plant: &agon_plant::ElasticTendonPositioner,
    period: f64,
    ctx: &Ctx<'_>,
) -> Result<ObserverGain, DesignError> {
    use agon_synth::elastic::{design_lmi_observer, RobustObserverOptions, WorkspaceRegion};
    let decay = positive(
        ctx,
        "controller",
        "observer_decay",
        spec.observer_decay.unwrap_or(DEFAULT_OBSERVER_DECAY),
    )?;
    if decay * period > 1.0 {
        return Err(ctx.err(
            "controller",
            "observer_decay",
            format!(
                "expected at most 1 / control_period = {} 1/s (the digital observer's measurement is refreshed once per period), got {}",
                Num(1.0 / period),
                Num(decay)
            ),
        ));
    }
    let radius = positive(
        ctx,
        "controller",
        "observer_region",
        spec.observer_region
            .unwrap_or(agon_verify::suite::OBSERVER_REGION_RADIUS),
    )?;
    let region = WorkspaceRegion::diamond(radius)
        .map_err(|e| ctx.synth_at("controller", "observer_region", e))?;
    let lpv = agon_synth::ElasticLpv::new(plant);
    // The one input the design can refuse is a region that leaves the (convex)
    // workspace: one of its corners does then.
    region
        .vertices()
        .iter()
        .try_for_each(|q| lpv.geometry().check_configuration(q))
        .map_err(|e| {
            ctx.err(
                "controller",
                "observer_region",
                format!(
                    "the region |x| + |y| <= {} m leaves the workspace ({e}): expected a smaller observer_region",
                    Num(radius)
                ),
            )
        })?;
    let mut o = RobustObserverOptions::new(region);
    o.decay = Some(decay);
    // The grid's LMIs only (one solve, about 0.5 s): a design file is read often. The
    // gain's certificate over the whole region is `agon verify --property
    // observer-certificate` (a P of its own at the polytope's vertices) or `agon observer
    // --method lmi` (the vertex LMIs).
    o.points = agon_synth::elastic::LmiPoints::Grid(5);
    let r = design_lmi_observer(&lpv, &o)
        .map_err(|e| ctx.synth_at("controller", "observer_region", e))?;
    if r.lmi_decay_rate.is_none() {
        return Err(ctx.err(
            "controller",
            "observer_decay",
            format!(
                "the LMIs give no constant observer gain certifying decay rate {} 1/s over |x| + |y| <= {} m (Clarabel status {:?}): expected a smaller observer_decay (agon observer --method lmi --region-radius {} gives the largest one)",
                Num(decay),
                Num(radius),
                r.status,
                Num(radius)
            ),
        ));
    }
    let vertices = if r.certified {
        format!(
            "holds at all {} vertices of the parameter polytope (so on the whole region)",
            r.vertex_margins.len()
        )
    } else {
        let worst = r
            .vertex_margins
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        format!(
            "fails at some of the {} vertices of the parameter polytope (smallest margin {:.3e}); its largest eigenvalue on the {}-point check grid is {}",
            r.vertex_margins.len(),
            worst,
            r.grid.points,
            r.grid
                .max_certificate_eigenvalue
                .map_or("not evaluated".to_string(), |e| format!("{e:.3e}"))
        )
    };
    let certificate = r.p.clone().map(|p| agon_verify::ObserverCertificate {
        p,
        decay,
        region_radius: radius,
        points: "the 5 x 5 grid of the region".into(),
    });
    Ok(ObserverGain::Given {
        certificate,
        l: r.l,
        about: format!(
            "lmi: one constant gain with P > 0 certifying decay rate {} 1/s over |x| + |y| <= {} m at the LMIs' grid points; the certificate {vertices}; frozen F(q) - L H has real parts <= {:.4} 1/s on the check grid",
            Num(decay),
            Num(radius),
            r.grid.max_real_part
        ),
    })
}
