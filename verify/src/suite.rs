//! Which properties a setup or a model gets, over which regions, and their reports: the
//! engine behind `agon verify`.

use agon_plant::{NaturalSystem, PlantModel, StiffTendonPositioner};
use agon_synth::allocation::{Method, Objective};
use agon_synth::{AllocationKind, TorqueBounds, WrenchSet};
use serde_json::Value;

use crate::closed_loop::check_run;
use crate::error::{Result, VerifyError};
use crate::experiments::Y1_SETTLE_BAND;
use crate::property::{
    check, check_with_progress, lyapunov_along_runs, Feasibility, Identities, Lyapunov, MassMatrix,
    PropertyReport, SampleOptions, Skew, StaticAllocation, StaticBound, Status,
};
use crate::run::{run_closed_loop, ClosedLoopRun};
use crate::sampling::{Block, Domain};
use crate::setup::Setup;

/// Every property's name, as `--property` and the JSON give it.
pub const PROPERTIES: &[&str] = &[
    "mass-matrix",
    "skew",
    "identities",
    "lyapunov",
    "torque-bounds",
    "tension-positivity",
    "voltage",
    "feasibility",
    "observer-certificate",
];

/// Draws of the other coordinates per grid point of a margin map, by default: the
/// minimum over them is the map's value at the point.
pub const MAP_INNER_DRAWS: u64 = 64;

/// A progress callback: called with the number of points drawn since its last call.
pub type Progress = std::sync::Arc<dyn Fn(u64) + Send + Sync>;

/// What to check and how.
#[derive(Clone)]
pub struct SuiteOptions {
    /// How each sampled property is sampled.
    pub sample: SampleOptions,
    /// Only these properties (empty: every one that applies).
    pub only: Vec<String>,
    /// The configuration region: for a tendon rig `[xmin, xmax, ymin, ymax]` (m),
    /// intersected with its workspace; for a chain `2 n` numbers, the joint box
    /// `[lo_1, hi_1, ..., lo_n, hi_n]`. `None`: the rig's workspace, the chain's joint
    /// limits (or `[-pi, pi]` where it has none).
    pub region: Option<Vec<f64>>,
    /// Velocities are sampled in `[-qd_max, qd_max]` per coordinate (m/s or rad/s).
    pub qd_max: f64,
    /// Told how far each sampled property has got (a terminal's progress bar).
    pub progress: Option<Progress>,
    /// Simulated runs of the `lyapunov` check along trajectories (from sampled initial
    /// states, 0.25 s each or the design's duration if shorter; default 4).
    pub lyapunov_runs: u64,
    /// Also compute each sampled property's margin map on this `nx x ny` grid (the
    /// minimum over [`SuiteOptions::map_inner`] draws of the other coordinates per grid
    /// point).
    pub map: Option<(usize, usize)>,
    /// Draws of the other coordinates per grid point of a margin map (default
    /// [`MAP_INNER_DRAWS`], what `agon verify --heatmaps` uses).
    pub map_inner: u64,
    /// `observer-certificate` with the LMI gain: designed at this decay rate (1/s, one
    /// LMI solve) instead of the largest rate the LMIs certify (a bisection, about 20
    /// solves). `None`: the largest.
    pub observer_decay: Option<f64>,
}

impl std::fmt::Debug for SuiteOptions {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SuiteOptions")
            .field("sample", &self.sample)
            .field("only", &self.only)
            .field("region", &self.region)
            .field("qd_max", &self.qd_max)
            .field("progress", &self.progress.is_some())
            .field("map", &self.map)
            .field("map_inner", &self.map_inner)
            .field("lyapunov_runs", &self.lyapunov_runs)
            .field("observer_decay", &self.observer_decay)
            .finish()
    }
}

impl Default for SuiteOptions {
    fn default() -> Self {
        Self {
            sample: SampleOptions::default(),
            only: Vec::new(),
            region: None,
            qd_max: 0.5,
            progress: None,
            map: None,
            map_inner: MAP_INNER_DRAWS,
            lyapunov_runs: 4,
            observer_decay: None,
        }
    }
}

impl SuiteOptions {
    fn check<P: crate::property::Property>(&self, p: &P) -> Result<PropertyReport> {
        let mut r = match &self.progress {
            Some(f) => check_with_progress(p, &self.sample, f.as_ref()),
            None => check(p, &self.sample),
        }?;
        if let Some((nx, ny)) = self.map {
            r.map = crate::property::margin_map(p, nx, ny, self.map_inner, self.sample.seed);
        }
        Ok(r)
    }

    fn wants(&self, name: &str) -> bool {
        self.only.is_empty() || self.only.iter().any(|o| o == name)
    }
}

/// Checks `name` is a property.
///
/// # Errors
/// [`VerifyError::InvalidOption`] naming the expected values.
pub fn check_property_name(name: &str) -> Result<()> {
    if PROPERTIES.contains(&name) {
        Ok(())
    } else {
        Err(VerifyError::InvalidOption {
            what: "--property".into(),
            reason: format!(
                "unknown property \"{name}\": expected one of {}",
                PROPERTIES.join(", ")
            ),
        })
    }
}

/// The properties that apply to `plant`: its model's, and with `design` (a setup with
/// its controller) for a stiff tendon rig the law's and the allocation's (the bounds
/// along the design's run, and statically when a force set is given).
pub fn applicable(plant: &PlantModel, design: bool) -> Vec<&'static str> {
    let mut out = vec!["mass-matrix", "skew", "identities"];
    if matches!(plant, PlantModel::TendonElastic(_)) {
        out.push("observer-certificate");
    }
    if design && matches!(plant, PlantModel::TendonStiff(_)) {
        out.extend([
            "lyapunov",
            "torque-bounds",
            "tension-positivity",
            "voltage",
            "feasibility",
        ]);
    }
    out
}

/// Checks that every property `o` asks for applies (see [`applicable`]), so that no
/// property asked for is silently left out of the answer.
fn check_applicable(plant: &PlantModel, design: bool, o: &SuiteOptions) -> Result<()> {
    let ok = applicable(plant, design);
    for name in &o.only {
        if ok.contains(&name.as_str()) {
            continue;
        }
        let kind = match plant {
            PlantModel::TendonStiff(_) => "a stiff tendon rig",
            PlantModel::TendonElastic(_) => "an elastic tendon rig",
            PlantModel::Chain { .. } => "a serial chain",
        };
        let needs = if design || !matches!(plant, PlantModel::TendonStiff(_)) {
            format!(
                "it is checked on a stiff tendon rig's design only; for {kind} expected one of {}",
                ok.join(", ")
            )
        } else {
            "it needs a design's controller, torque bounds and [workspace] force set: give a design file (e.g. designs/thesis-rig.toml) instead of --model".into()
        };
        return Err(VerifyError::InvalidOption {
            what: format!("property \"{name}\""),
            reason: format!("does not apply to {kind} here: {needs}"),
        });
    }
    Ok(())
}

/// The configuration block of `sys` (a tendon rig's workspace, a chain's joint box).
///
/// # Errors
/// [`VerifyError::InvalidOption`] for a region of the wrong length or an empty box.
pub fn configuration_block(plant: &PlantModel, region: Option<&[f64]>) -> Result<Block> {
    let sys = plant.system();
    let n = sys.nq();
    let bad = |reason: String| VerifyError::InvalidOption {
        what: "--region".into(),
        reason,
    };
    let check_box = |b: &Block| -> Result<()> {
        if b.lo.iter().chain(&b.hi).any(|v| !v.is_finite())
            || b.lo.iter().zip(&b.hi).any(|(l, h)| l > h)
        {
            return Err(bad(format!(
                "expected finite pairs lo <= hi, got lo {:?}, hi {:?}",
                b.lo, b.hi
            )));
        }
        Ok(())
    };
    if let Some(g) = plant.tendon_geometry() {
        let mut b = Block::tendon_workspace("q", g, 1e-6);
        // An elastic rig's configuration is (x, y, theta_1..theta_nt): its motor angles
        // over one turn each (docs/models.md 2.2; M is constant and C = 0 there, so the
        // model properties do not depend on them), after the position the polygon cuts.
        let pi = std::f64::consts::PI;
        b.lo.resize(n, -pi);
        b.hi.resize(n, pi);
        if let Some(r) = region {
            if r.len() != 4 {
                return Err(bad(format!(
                    "a tendon rig's region is xmin,xmax,ymin,ymax (4 numbers), got {}",
                    r.len()
                )));
            }
            b.lo[0] = r[0].max(b.lo[0]);
            b.lo[1] = r[2].max(b.lo[1]);
            b.hi[0] = r[1].min(b.hi[0]);
            b.hi[1] = r[3].min(b.hi[1]);
        }
        check_box(&b)?;
        return Ok(b);
    }
    let b = match region {
        Some(r) if r.len() == 2 * n => Block::new(
            "q",
            r.iter().step_by(2).copied().collect(),
            r.iter().skip(1).step_by(2).copied().collect(),
        ),
        Some(r) => {
            return Err(bad(format!(
                "a chain's region is lo,hi per joint ({} numbers), got {}",
                2 * n,
                r.len()
            )))
        }
        None => {
            let pi = std::f64::consts::PI;
            let (mut lo, mut hi) = (vec![-pi; n], vec![pi; n]);
            if let PlantModel::Chain { chain, .. } = plant {
                for (k, j) in chain.joints().iter().enumerate() {
                    if let Some(l) = &j.limits {
                        lo[k] = l.lower;
                        hi[k] = l.upper;
                    }
                }
            }
            Block::new("q", lo, hi)
        }
    };
    check_box(&b)?;
    Ok(b)
}

/// The model properties of `plant` (`mass-matrix`, `skew`, `identities`).
///
/// # Errors
/// A bad region or option.
pub fn verify_model(plant: &PlantModel, o: &SuiteOptions) -> Result<Vec<PropertyReport>> {
    check_applicable(plant, false, o)?;
    verify_model_unchecked(plant, o)
}

/// [`verify_model`] for the properties of `o` that apply to a model.
fn verify_model_unchecked(plant: &PlantModel, o: &SuiteOptions) -> Result<Vec<PropertyReport>> {
    let sys: &dyn NaturalSystem = plant.system();
    let q = configuration_block(plant, o.region.as_deref())?;
    let n = sys.nq();
    let qd = Block::new("qd", vec![-o.qd_max; n], vec![o.qd_max; n]);
    let mut out = Vec::new();
    if o.wants("mass-matrix") {
        out.push(o.check(&MassMatrix::new(sys, q.clone()))?);
    }
    if o.wants("skew") {
        out.push(o.check(&Skew::new(sys, q.clone(), qd.clone()))?);
    }
    if o.wants("identities") {
        out.push(o.check(&Identities::new(sys, q, qd))?);
    }
    if let PlantModel::TendonElastic(rig) = plant {
        // Only when asked for: it synthesizes a gain (LMI solves, seconds), not a check of
        // the model alone.
        if o.only.iter().any(|n| n == "observer-certificate") {
            let region = observer_region(o.region.as_deref())?;
            out.push(
                crate::property::observer_certificate::verify_observer_certificate_at(
                    rig,
                    &region,
                    None,
                    o.observer_decay,
                    &o.sample,
                )?,
            );
        }
    }
    Ok(out)
}

/// The region of the `observer-certificate` property: `--region xmin,xmax,ymin,ymax`, or
/// the thesis's `|x| + |y| <= 0.06` (docs/models.md 4.6).
///
/// # Errors
/// A region that is not four increasing bounds.
pub fn observer_region(region: Option<&[f64]>) -> Result<agon_synth::elastic::WorkspaceRegion> {
    use agon_synth::elastic::WorkspaceRegion;
    let r = match region {
        None => WorkspaceRegion::diamond(OBSERVER_REGION_RADIUS),
        Some(&[x0, x1, y0, y1]) => WorkspaceRegion::rectangle([x0, x1], [y0, y1]),
        Some(other) => {
            return Err(VerifyError::InvalidOption {
                what: "--region".into(),
                reason: format!(
                    "expected 4 numbers xmin,xmax,ymin,ymax for a tendon rig, got {}",
                    other.len()
                ),
            })
        }
    };
    r.map_err(|e| VerifyError::InvalidOption {
        what: "--region".into(),
        reason: e.to_string(),
    })
}

/// The thesis's region for the robust observer, `|x| + |y| <= 0.06` m (docs/models.md 4.6).
pub const OBSERVER_REGION_RADIUS: f64 = 0.06;

/// Every property that applies to `setup`: its model's, and for a stiff tendon rig the
/// law's Lyapunov decrease, the static allocation bounds for the force set `forces`
/// (the design's allocation, and the thesis's bias method as a baseline), the
/// reference's feasibility, and the bounds along the setup's own run.
///
/// # Errors
/// A bad region or option; the run's errors.
pub fn verify_setup(
    setup: &Setup,
    forces: Option<&WrenchSet>,
    o: &SuiteOptions,
) -> Result<Vec<PropertyReport>> {
    check_applicable(&setup.plant, true, o)?;
    let mut out = verify_model_unchecked(&setup.plant, o)?;
    let PlantModel::TendonStiff(plant) = &setup.plant else {
        return Ok(out);
    };
    let c = &setup.controller;
    let [t_min, t_max] = c.torque_bounds;
    let bounds = TorqueBounds::uniform(plant.n_tendons(), t_min, t_max)
        .map_err(agon_synth::SynthError::from)?;
    let q = configuration_block(&setup.plant, o.region.as_deref())?;
    if o.wants("lyapunov") {
        let qd = Block::new("qd", vec![-o.qd_max; 2], vec![o.qd_max; 2]);
        let p = Lyapunov::new(
            plant,
            c,
            &setup.reference,
            setup.simulation.duration,
            q.clone(),
            qd,
        );
        let p = match &setup.truth {
            Some(PlantModel::TendonStiff(t)) => p.with_truth(t),
            _ => p,
        };
        out.push(o.check(&p)?);
        let runs = Domain::new(vec![
            q.clone(),
            Block::new("qd", vec![-o.qd_max; 2], vec![o.qd_max; 2]),
        ]);
        if let Some(r) = lyapunov_along_runs(setup, &runs, o.lyapunov_runs, 0.25, o.sample.seed)? {
            out.push(r);
        }
    }
    if let Some(set) = forces {
        for (name, bound) in [
            ("torque-bounds", StaticBound::Torque),
            ("tension-positivity", StaticBound::Tension),
            ("voltage", StaticBound::Voltage(setup.motor)),
        ] {
            if !o.wants(name) {
                continue;
            }
            for (method, objective, baseline) in methods(plant, c) {
                let p = StaticAllocation::new(
                    plant,
                    bounds.clone(),
                    method,
                    objective,
                    set.clone(),
                    bound,
                    q.clone(),
                );
                let mut r = o.check(&p)?;
                r.details.insert("mode".into(), "static".into());
                r.details.insert("allocation".into(), p.method_key().into());
                r.details.insert("baseline".into(), baseline.into());
                out.push(r);
            }
        }
    }
    if o.wants("feasibility") {
        let p = Feasibility::new(
            plant,
            bounds.clone(),
            &setup.reference,
            setup.simulation.duration,
        );
        out.push(o.check(&p)?);
    }
    if ["torque-bounds", "tension-positivity", "voltage"]
        .iter()
        .any(|n| o.wants(n))
    {
        let run = run_closed_loop(setup)?;
        for r in along_run(&run, c.allocation) {
            if o.wants(&r.property) {
                out.push(r);
            }
        }
    }
    Ok(out)
}

/// The design's own allocation, and the bias baseline when the design's is a QP.
fn methods(
    plant: &StiffTendonPositioner,
    c: &agon_synth::ControllerDesign,
) -> Vec<(Method, Objective, bool)> {
    let n = plant.n_tendons();
    let bias = (Method::Bias { n: c.bias_torque }, Objective::MinNorm, true);
    match c.allocation {
        AllocationKind::Bias { bias_torque } => {
            vec![(Method::Bias { n: bias_torque }, Objective::MinNorm, false)]
        }
        AllocationKind::Qp { fast, torque_ref } => {
            let objective = match torque_ref {
                Some(t) => Objective::Reference(vec![t; n]),
                None => Objective::MinNorm,
            };
            let m = if fast { Method::Fast } else { Method::Clarabel };
            vec![(m, objective, false), bias]
        }
    }
}

/// The bounds along a simulated run (torques, tensions, voltages), from its output
/// samples (the checks of [`check_run`]).
fn along_run(run: &ClosedLoopRun, allocation: AllocationKind) -> Vec<PropertyReport> {
    let check = check_run(run, Y1_SETTLE_BAND);
    let find = |n: &str| check.properties.iter().find(|p| p.name == n);
    let method = match allocation {
        AllocationKind::Bias { .. } => "bias",
        AllocationKind::Qp { fast: true, .. } => "fast",
        AllocationKind::Qp { fast: false, .. } => "clarabel",
    };
    let mut out = Vec::new();
    let groups: [(&str, &[&str]); 3] = [
        (
            "torque-bounds",
            &["torques_at_least_min", "torques_at_most_max"],
        ),
        ("tension-positivity", &["tensions_positive"]),
        ("voltage", &["voltages_within_limit"]),
    ];
    for (name, parts) in groups {
        let checks: Vec<_> = parts.iter().filter_map(|p| find(p)).collect();
        if checks.is_empty() {
            continue;
        }
        let worst = checks
            .iter()
            .find(|p| !p.holds)
            .copied()
            .unwrap_or(checks[0]);
        let statement = checks
            .iter()
            .map(|p| p.statement.clone())
            .collect::<Vec<_>>()
            .join("; ");
        let mut point = serde_json::Map::new();
        point.insert("t".into(), worst.at_t.into());
        point.insert("q".into(), worst.at_q.to_vec().into());
        // The state's velocity, from the run's sample at that time.
        if let Some(smp) = run.samples.iter().find(|x| x.t == worst.at_t) {
            point.insert("qd".into(), smp.qd.to_vec().into());
        }
        let mut details = serde_json::Map::new();
        details.insert("mode".into(), "along the design's run".into());
        details.insert("allocation".into(), method.into());
        details.insert("baseline".into(), false.into());
        details.insert("run_end".into(), Value::String(run.end.reason.clone()));
        let holds = checks.iter().all(|p| p.holds);
        out.push(PropertyReport {
            property: name.into(),
            statement: format!("along the design's run: {statement}"),
            status: if holds { Status::Holds } else { Status::Fails },
            samples: run.samples.len() as u64,
            skipped: 0,
            worst_value: worst.worst,
            margin: f64::NAN,
            counterexample: Some(crate::property::Counterexample {
                point,
                margin: f64::NAN,
                value: worst.worst,
                index: Some(worst.index),
                component: Some(format!(
                    "{} {}",
                    if name == "tension-positivity" {
                        "tendon"
                    } else {
                        "motor"
                    },
                    worst.index + 1
                )),
                rechecked: false,
            }),
            bounds: serde_json::Map::new(),
            seed: 0,
            sampler: crate::sampling::Sampler::Grid,
            throughput_states_per_s: f64::NAN,
            worst_index: None,
            sample_margin: None,
            drawn: run.samples.len() as u64,
            shard: (0, 1),
            reason: None,
            details,
            map: None,
        });
    }
    out
}

/// The `lyapunov` property along a design's own run for a closed loop whose law is not
/// a registered [`agon_synth::ControlLaw`] on the stiff rig (decentralized control, the
/// elastic rig's composite law, a chain's task-space laws): the runner's Lyapunov
/// function `v(t)` at the output samples `t`, and the verdict `holds` when it never
/// rises by more than `tol` times its initial value between samples (an arm, an
/// elastic rig) or a counterexample at the worst rise. `statement` says which function.
pub fn lyapunov_along_design_run(
    statement: &str,
    t: &[f64],
    v: &[f64],
    tol: f64,
) -> PropertyReport {
    // Relative to the run's largest |V|: a tracking run may start at V = 0.
    let scale = v
        .iter()
        .fold(0.0f64, |a, x| a.max(x.abs()))
        .max(f64::MIN_POSITIVE);
    let mut worst: Option<(f64, f64, usize)> = None;
    for k in 1..v.len().min(t.len()) {
        let rise = (v[k] - v[k - 1]) / scale;
        let better = match worst {
            None => true,
            Some((w, _, _)) => rise > w,
        };
        if better {
            worst = Some((rise, t[k], k));
        }
    }
    let mut details = serde_json::Map::new();
    details.insert("mode".into(), "along the design's run".into());
    let mut report = PropertyReport {
        property: "lyapunov".into(),
        statement: format!(
            "along the design's run, {statement} never rises by more than {tol:e} of its largest value between output samples"
        ),
        status: Status::Undecided,
        samples: v.len() as u64,
        skipped: 0,
        worst_value: f64::NAN,
        margin: f64::NAN,
        counterexample: None,
        bounds: serde_json::Map::new(),
        seed: 0,
        sampler: crate::sampling::Sampler::Grid,
        throughput_states_per_s: f64::NAN,
        worst_index: None,
        sample_margin: None,
        drawn: v.len() as u64,
        shard: (0, 1),
        reason: None,
        details,
        map: None,
    };
    match worst {
        None => report.reason = Some("the run has fewer than two samples".into()),
        Some((rise, at, k)) => {
            report.status = if rise <= tol {
                Status::Holds
            } else {
                Status::Fails
            };
            report.worst_value = rise;
            report.margin = tol - rise;
            let mut point = serde_json::Map::new();
            point.insert("t".into(), at.into());
            report.counterexample = Some(crate::property::Counterexample {
                point,
                margin: tol - rise,
                value: rise,
                index: Some(k),
                component: Some("relative rise of V between samples".into()),
                rechecked: false,
            });
        }
    }
    report
}
