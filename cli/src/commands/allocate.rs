//! `agon allocate`: static torque allocation, one case or a timed batch.

use std::path::PathBuf;
use std::time::Instant;

use clap::{Args, ValueEnum};
use serde::Deserialize;
use serde_json::{json, Value};

use super::{out, parse_list};
use crate::Outcome;
use agon_synth::allocation::{Allocation, AllocationStatus, Allocator, Method};

/// Allocation methods.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum AllocMethod {
    /// The bounded minimum-norm QP solved by Clarabel (any tendon count).
    Clarabel,
    /// The same QP solved exactly for 4 tendons.
    Fast,
    /// The thesis's T = B^+ w + (I - B^+ B) N [Y97 (3.6)] (N = the design's bias torque).
    Bias,
}

/// Arguments of `agon allocate`.
#[derive(Debug, Args)]
pub struct AllocateArgs {
    /// Design file (default: the built-in thesis rig).
    #[arg(long)]
    design: Option<PathBuf>,
    /// Workpiece position x,y (m).
    #[arg(long, allow_hyphen_values = true)]
    q: Option<String>,
    /// Net tendon force on the workpiece fx,fy (N): W(q) f = F.
    #[arg(long, allow_hyphen_values = true)]
    force: Option<String>,
    /// Smallest motor torque (N m); default the design's torque_min.
    #[arg(long, allow_hyphen_values = true)]
    tmin: Option<f64>,
    /// Largest motor torque (N m); default the design's torque_max.
    #[arg(long, allow_hyphen_values = true)]
    tmax: Option<f64>,
    /// QP objective |T - T_ref|^2 with this T_ref (N m) for every motor (default |T|^2).
    #[arg(long, allow_hyphen_values = true)]
    tref: Option<f64>,
    /// Allocation method.
    #[arg(long, value_enum, default_value_t = AllocMethod::Clarabel)]
    method: AllocMethod,
    /// Many instances from a JSON file: {"tmin": .., "tmax": .., "cases": [{"q": [x, y], "force": [fx, fy]}, ..]}.
    #[arg(long, conflicts_with_all = ["q", "force"])]
    batch: Option<PathBuf>,
    /// With --batch: solve every instance N times and report timing per instance.
    #[arg(long)]
    repeat: Option<usize>,
    /// Print JSON (keys T, tensions, status, nearest_force when infeasible).
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Case {
    q: [f64; 2],
    force: [f64; 2],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Batch {
    tmin: Option<f64>,
    tmax: Option<f64>,
    cases: Vec<Case>,
}

fn method(m: AllocMethod, bias: f64) -> Method {
    match m {
        AllocMethod::Clarabel => Method::Clarabel,
        AllocMethod::Fast => Method::Fast,
        AllocMethod::Bias => Method::Bias { n: bias },
    }
}

fn case_json(a: &Allocation, r: f64) -> Value {
    let mut v = json!({
        "T": a.torques,
        "tensions": a.tensions,
        "status": match a.status {
            AllocationStatus::Ok if a.bound_violations.is_empty() => "ok".to_string(),
            AllocationStatus::Ok => "bounds violated".to_string(),
            AllocationStatus::Infeasible { .. } => "infeasible".to_string(),
            ref other => format!("{other:?}"),
        },
        "active": a.active.iter().map(|b| format!("{b:?}")).collect::<Vec<_>>(),
        "residual": a.residual,
        "solver_iterations": a.solver_iterations,
    });
    if let AllocationStatus::Infeasible {
        nearest_wrench,
        nearest_torques,
        violation_norm,
    } = &a.status
    {
        // w = r W T = r^2 F: the nearest producible net force is w* / r^2.
        v["nearest_force"] = json!([nearest_wrench[0] / (r * r), nearest_wrench[1] / (r * r)]);
        v["nearest_T"] = json!(nearest_torques);
        v["nearest_tensions"] = json!(nearest_torques.iter().map(|t| t / r).collect::<Vec<_>>());
        v["violation_force_norm"] = json!(violation_norm / (r * r));
    }
    if !a.bound_violations.is_empty() {
        v["bound_violations"] = json!(a
            .bound_violations
            .iter()
            .map(|b| json!({"motor": b.motor + 1, "torque": b.torque, "bound": b.bound}))
            .collect::<Vec<_>>());
    }
    v
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    let k = ((sorted.len() as f64 - 1.0) * p).round() as usize;
    sorted[k.min(sorted.len() - 1)]
}

/// Runs the command. Exit 1 when a single case is infeasible.
pub fn run(args: &AllocateArgs) -> anyhow::Result<Outcome> {
    let design = match &args.design {
        Some(p) => agon_synth::Design::from_file(p)?,
        None => agon_synth::Design::thesis_rig()?,
    };
    let Some(geometry) = design.plant.tendon_geometry().cloned() else {
        anyhow::bail!("{}: plant: allocation needs a tendon rig", design.source);
    };
    let r = match &design.plant {
        agon_synth::PlantModel::TendonStiff(p) => p.params.pulley_radius,
        agon_synth::PlantModel::TendonElastic(p) => p.params.pulley_radius,
        _ => anyhow::bail!("{}: plant: allocation needs a tendon rig", design.source),
    };
    let n = geometry.n_tendons();
    let batch: Option<Batch> = match &args.batch {
        Some(p) => {
            let input = super::input::JsonFile::read(p)?;
            Some(input.parse()?)
        }
        None => None,
    };
    let [d_min, d_max] = design.controller.torque_bounds;
    let t_min = args
        .tmin
        .or(batch.as_ref().and_then(|b| b.tmin))
        .unwrap_or(d_min);
    let t_max = args
        .tmax
        .or(batch.as_ref().and_then(|b| b.tmax))
        .unwrap_or(d_max);
    let objective = match args.tref {
        Some(t) => agon_synth::allocation::Objective::Reference(vec![t; n]),
        None => agon_synth::allocation::Objective::MinNorm,
    };
    let mut allocator = Allocator::new(n, r, &vec![t_min; n], &vec![t_max; n], objective)
        .map_err(|e| anyhow::anyhow!("--tmin/--tmax/--tref: {e}"))?;
    let m = method(args.method, design.controller.bias_torque);
    let mut a = Allocation::empty();
    let solve = |al: &mut Allocator, q: &[f64], f: [f64; 2], a: &mut Allocation| {
        al.allocate_at_into(m, &geometry, q, &[r * r * f[0], r * r * f[1]], a)
    };
    if let Some(b) = batch {
        if b.cases.is_empty() {
            anyhow::bail!("--batch: \"cases\" is empty: expected at least one {{\"q\": [x, y], \"force\": [fx, fy]}}");
        }
        let mut results = Vec::with_capacity(b.cases.len());
        let mut infeasible = 0;
        for (i, c) in b.cases.iter().enumerate() {
            solve(&mut allocator, &c.q, c.force, &mut a)
                .map_err(|e| anyhow::anyhow!("--batch: case {i}: {e}"))?;
            if !a.is_feasible() {
                infeasible += 1;
            }
            results.push(case_json(&a, r));
        }
        let mut value = json!({ "method": format!("{:?}", args.method).to_lowercase(), "cases": results.len(), "infeasible": infeasible });
        if let Some(reps) = args.repeat {
            if reps == 0 {
                anyhow::bail!("--repeat: expected a count >= 1, got 0");
            }
            let mut per = Vec::with_capacity(reps * b.cases.len());
            for _ in 0..reps {
                for c in &b.cases {
                    let t0 = Instant::now();
                    solve(&mut allocator, &c.q, c.force, &mut a)?;
                    per.push(t0.elapsed().as_secs_f64());
                }
            }
            per.sort_by(f64::total_cmp);
            value["timing"] = json!({
                "median_s_per_instance": percentile(&per, 0.5),
                "p90_s_per_instance": percentile(&per, 0.9),
                "min_s_per_instance": per[0],
                "instances": per.len(),
            });
        }
        if !args.json {
            value["results"] = Value::Null;
        } else {
            value["results"] = json!(results);
        }
        out(&format!("{}\n", serde_json::to_string_pretty(&value)?))?;
        return Ok(Outcome::Ok);
    }
    let (Some(q), Some(f)) = (&args.q, &args.force) else {
        anyhow::bail!("allocate: expected --q x,y and --force fx,fy, or --batch cases.json");
    };
    let q = parse_list("--q", q)?;
    let f = parse_list("--force", f)?;
    let f: [f64; 2] = f
        .as_slice()
        .try_into()
        .map_err(|_| anyhow::anyhow!("--force: expected 2 numbers fx,fy, got {}", f.len()))?;
    solve(&mut allocator, &q, f, &mut a).map_err(|e| anyhow::anyhow!("--q: {e}"))?;
    let v = case_json(&a, r);
    if args.json {
        out(&format!("{}\n", serde_json::to_string_pretty(&v)?))?;
    } else {
        let mut s = format!("status: {}\n", v["status"].as_str().unwrap_or(""));
        for i in 0..n {
            s.push_str(&format!(
                "  motor {}: T = {:.6} N m, tension {:.4} N, {}\n",
                i + 1,
                a.torques[i],
                a.tensions[i],
                v["active"][i].as_str().unwrap_or("")
            ));
        }
        for b in &a.bound_violations {
            s.push_str(&format!(
                "  motor {} violates its bound: T = {:.6} N m beyond {:.6} N m\n",
                b.motor + 1,
                b.torque,
                b.bound
            ));
        }
        if let Some(nf) = v.get("nearest_force") {
            s.push_str(&format!("  nearest producible force: {nf} N\n"));
        }
        out(&s)?;
    }
    Ok(if a.is_feasible() {
        Outcome::Ok
    } else {
        Outcome::PropertyFails
    })
}
