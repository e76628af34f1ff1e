//! `agon allocate`: static torque allocation, one case or a timed batch.
//!
//! A batch is parsed into typed cases (no JSON value tree), every case is checked
//! before the first byte of output, and the results are streamed through a
//! buffered writer as they are computed, so memory does not grow with the output.//!
//! - `input.rs`: the batch file; `bounds.rs`: the torque bounds and their origins;
//! - `single.rs`: one case; `batch.rs`: a batch; `output.rs`: what is printed.

mod batch;
mod bounds;
mod input;
mod output;
mod single;

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use crate::Outcome;
use agon_synth::allocation::{Allocation, Allocator, Method};
use bounds::{design_key, number, torque_bounds, Origins};
use input::Batch;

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
    /// Smallest motor torque (N m, >= 0); default the batch file's "tmin", else the design's torque_min.
    #[arg(long, allow_hyphen_values = true)]
    tmin: Option<String>,
    /// Largest motor torque (N m); default the batch file's "tmax", else the design's torque_max.
    #[arg(long, allow_hyphen_values = true)]
    tmax: Option<String>,
    /// QP objective |T - T_ref|^2 with this T_ref (N m, within [tmin, tmax]) for every motor (default |T|^2).
    #[arg(long, allow_hyphen_values = true)]
    tref: Option<String>,
    /// Allocation method.
    #[arg(long, value_enum, default_value_t = AllocMethod::Clarabel)]
    method: AllocMethod,
    /// Many instances from a JSON file: {"tmin": .., "tmax": .., "cases": [{"q": [x, y], "force": [fx, fy]}, ..]}.
    #[arg(long)]
    batch: Option<PathBuf>,
    /// With --batch: solve every instance N more times and report timing per instance.
    #[arg(long, allow_hyphen_values = true)]
    repeat: Option<String>,
    /// Print JSON (keys T, tensions, status, nearest_force when infeasible).
    #[arg(long)]
    json: bool,
}

fn method(m: AllocMethod, bias: f64) -> Method {
    match m {
        AllocMethod::Clarabel => Method::Clarabel,
        AllocMethod::Fast => Method::Fast,
        AllocMethod::Bias => Method::Bias { n: bias },
    }
}

/// The flags that do not go together, before anything is read.
fn check_flags(args: &AllocateArgs) -> anyhow::Result<()> {
    if args.batch.is_some() {
        for (given, flag) in [(&args.q, "--q"), (&args.force, "--force")] {
            if given.is_some() {
                anyhow::bail!(
                    "{flag}: not with --batch (the cases' q and force come from the batch file)"
                );
            }
        }
    } else if args.repeat.is_some() {
        anyhow::bail!(
            "--repeat: only with --batch (it times the batch's cases), not with --q/--force"
        );
    }
    if args.tref.is_some() && args.method == AllocMethod::Bias {
        anyhow::bail!(
            "--tref: only with --method clarabel or fast (--method bias uses the design's controller.bias_torque)"
        );
    }
    Ok(())
}

/// `--repeat N`, a count >= 1.
fn repeat_count(args: &AllocateArgs) -> anyhow::Result<Option<usize>> {
    Ok(match &args.repeat {
        Some(s) => {
            let n: usize = s.trim().parse().map_err(|_| {
                anyhow::anyhow!("--repeat: \"{s}\" is not a count (expected a whole number >= 1)")
            })?;
            if n == 0 {
                anyhow::bail!("--repeat: expected a count >= 1, got 0");
            }
            Some(n)
        }
        None => None,
    })
}

/// Runs the command. Exit 1 when any case is not `ok` (infeasible, unpolished,
/// not solved, or bounds violated by the bias method).
pub fn run(args: &AllocateArgs) -> anyhow::Result<Outcome> {
    check_flags(args)?;
    let repeat = repeat_count(args)?;
    let design = super::read_design(args.design.as_deref())?;
    let Some(geometry) = design.setup.plant.tendon_geometry().cloned() else {
        anyhow::bail!("{}: plant: allocation needs a tendon rig", design.source);
    };
    let r = match &design.setup.plant {
        agon_plant::PlantModel::TendonStiff(p) => p.params.pulley_radius,
        agon_plant::PlantModel::TendonElastic(p) => p.params.pulley_radius,
        _ => anyhow::bail!("{}: plant: allocation needs a tendon rig", design.source),
    };
    let n = geometry.n_tendons();
    if args.method == AllocMethod::Fast && n != 4 {
        anyhow::bail!(
            "--method fast needs exactly 4 tendons, the design has {n} ({}); use --method clarabel",
            design_key(args, &design.source, "plant.passage_points")
        );
    }
    let input = match &args.batch {
        Some(p) => Some(super::input::JsonFile::read(p)?),
        None => None,
    };
    let origins = Origins {
        args,
        input: input.as_ref(),
        source: &design.source,
    };
    let batch: Option<Batch> = match &input {
        Some(f) => Some(f.parse()?),
        None => None,
    };

    // Bounds: flag, else batch file, else design.
    let [d_min, d_max] = design.setup.controller.torque_bounds;
    let t_min = origins.bound(
        "--tmin",
        "tmin",
        batch.as_ref().and_then(|b| b.tmin),
        d_min,
        "controller.torque_min",
    )?;
    let t_max = origins.bound(
        "--tmax",
        "tmax",
        batch.as_ref().and_then(|b| b.tmax),
        d_max,
        "controller.torque_max",
    )?;
    let bounds = torque_bounds(n, &t_min, &t_max)?;
    let objective = match &args.tref {
        Some(s) => {
            let t = number("--tref", s, "N m")?;
            if t < t_min.value || t > t_max.value {
                anyhow::bail!(
                    "--tref: {t} N m is outside [tmin, tmax] = [{}, {}] N m: expected a reference torque the motors can hold",
                    t_min.value,
                    t_max.value
                );
            }
            agon_synth::allocation::Objective::Reference(vec![t; n])
        }
        None => agon_synth::allocation::Objective::MinNorm,
    };
    let mut allocator = Allocator::new(r, bounds, objective)
        .map_err(|e| anyhow::anyhow!("{} / {}: {e}", t_min.origin, t_max.origin))?;
    let m = method(args.method, design.setup.controller.bias_torque);
    let solve = |al: &mut Allocator, q: &[f64], f: [f64; 2], a: &mut Allocation| {
        al.allocate_at_into(m, &geometry, q, &[r * r * f[0], r * r * f[1]], a)
    };

    if let (Some(b), Some(input)) = (batch, input) {
        batch::check(&b, &input, &geometry, repeat)?;
        drop(input);
        return batch::run_batch(args, &b.cases, repeat, &mut allocator, &solve, r);
    }
    single::run_single(args, &mut allocator, &solve, &geometry, r)
}
