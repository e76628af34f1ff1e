//! Which closed loop a design describes, beyond the stiff rig's law and allocation:
//! decentralized control on a stiff rig (`law = "decentralized"`, docs/models.md 4.5)
//! or the composite law on an elastic rig (`law = "composite"`, docs/models.md 4.4).

use agon_plant::PlantModel;
use agon_synth::{
    CompositeDesign, ControllerDesign, DecentralizedDesign, EtaRate, FastGains, ObserverDesign,
    SlidingMode, VelocityFilter, VelocitySource,
};
use agon_verify::{DecentralizedSetup, ElasticSetup, Pretension, Setup};

use crate::check::{positive, Ctx};
use crate::error::DesignError;
use crate::schema::ControllerSpec;

/// The closed loop of a design.
#[derive(Debug, Clone, PartialEq)]
pub enum Plan {
    /// A stiff rig under a registered law and an allocation: [`Setup`] as it is.
    Stiff,
    /// Decentralized control of a stiff rig, each motor with its disturbance observer.
    Decentralized(Box<DecentralizedSetup>),
    /// The composite (slow + fast) law on an elastic rig.
    Elastic(Box<ElasticSetup>),
}

impl Plan {
    /// Its name in messages and summaries.
    pub fn name(&self) -> &'static str {
        match self {
            Plan::Stiff => "stiff tendon rig",
            Plan::Decentralized(_) => "decentralized control",
            Plan::Elastic(_) => "composite control of the elastic rig",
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
    ("observer_gains", "decentralized"),
    ("velocity", "decentralized"),
    ("filter", "decentralized"),
];

fn present(c: &ControllerSpec, key: &str) -> bool {
    match key {
        "slow_law" => c.slow_law.is_some(),
        "fast_gains" => c.fast_gains.is_some(),
        "sliding" => c.sliding.is_some(),
        "eta_rate" => c.eta_rate.is_some(),
        "observer" => c.observer.is_some(),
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
        "decentralized" => s.law = Some("computed-torque".into()),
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

fn arr<const N: usize>(
    ctx: &Ctx<'_>,
    key: &str,
    v: &Option<Vec<f64>>,
    default: [f64; N],
) -> Result<[f64; N], DesignError> {
    match v {
        None => Ok(default),
        Some(v) => crate::check::checked_arr::<N>(ctx, "controller", key, v),
    }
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
            let observer = arr(ctx, "observer_gains", &spec.observer_gains, [100.0, 3100.0, -3.0])?;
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
                    let [a, b] = arr(ctx, "filter", &spec.filter, [1000.0, 1000.0])?;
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
            let [k1, k2] = arr(ctx, "fast_gains", &spec.fast_gains, [FastGains::THESIS.k1, FastGains::THESIS.k2])?;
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
            let observer = match spec.observer.as_deref() {
                None => None,
                Some("lqe-nominal") => Some(ObserverDesign::thesis(p.n_tendons())),
                Some(other) => {
                    return Err(ctx.err(
                        "controller",
                        "observer",
                        format!("unknown observer \"{other}\": expected \"lqe-nominal\""),
                    ))
                }
            };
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
            if observer.is_some() && matches!(s.control, agon_plant::sim::ControlMode::Continuous) {
                return Err(ctx.err(
                    "controller",
                    "observer",
                    "the observer runs as a digital observer: expected [simulation] control = \"sampled\"",
                ));
            }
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
