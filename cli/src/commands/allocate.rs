//! `agon allocate`: static torque allocation, one case or a timed batch.
//!
//! A batch is parsed into typed cases (no JSON value tree), every case is checked
//! before the first byte of output, and the results are streamed through a
//! buffered writer as they are computed, so memory does not grow with the output.

use std::fmt;
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use clap::{Args, ValueEnum};
use serde::de::{self, DeserializeSeed, Deserializer, SeqAccess, Visitor};
use serde::{Deserialize, Serialize};

use super::{out, parse_list};
use crate::Outcome;
use agon_synth::allocation::{
    Allocation, AllocationStatus, Allocator, BoundActivity, Method, TorqueBounds,
};
use agon_synth::BoundsError;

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

/// Most solves `--repeat` may time (their durations are kept for the percentiles).
const MAX_TIMED_SOLVES: usize = 100_000_000;

/// One case of a batch file.
#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a case {\"q\": [x, y], \"force\": [fx, fy]}"
)]
struct Case {
    #[serde(deserialize_with = "de_q")]
    q: [f64; 2],
    #[serde(deserialize_with = "de_force")]
    force: [f64; 2],
}

/// A batch file.
#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a batch {\"tmin\": .., \"tmax\": .., \"cases\": [{\"q\": [x, y], \"force\": [fx, fy]}, ..]}"
)]
struct Batch {
    #[serde(default, deserialize_with = "de_tmin")]
    tmin: Option<f64>,
    #[serde(default, deserialize_with = "de_tmax")]
    tmax: Option<f64>,
    #[serde(deserialize_with = "de_cases")]
    cases: Vec<Case>,
}

/// One number of a named key (the key goes into serde's "expected ..." text,
/// which `JsonFile::parse` prints with the line).
struct NumSeed(&'static str);

impl<'de> DeserializeSeed<'de> for NumSeed {
    type Value = f64;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<f64, D::Error> {
        d.deserialize_f64(self)
    }
}

impl Visitor<'_> for NumSeed {
    type Value = f64;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(self.0)
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<f64, E> {
        Ok(v)
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<f64, E> {
        Ok(v as f64)
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<f64, E> {
        Ok(v as f64)
    }
}

/// `[a, b]` of a named key: exactly two numbers.
struct PairVisitor(&'static str, &'static str);

impl<'de> Visitor<'de> for PairVisitor {
    type Value = [f64; 2];
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(self.0)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<[f64; 2], A::Error> {
        let mut v = [0.0; 2];
        let mut n = 0;
        while let Some(x) = seq.next_element_seed(NumSeed(self.1))? {
            if let Some(slot) = v.get_mut(n) {
                *slot = x;
            }
            n += 1;
        }
        if n != 2 {
            return Err(de::Error::invalid_length(n, &self));
        }
        Ok(v)
    }
}

fn de_q<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
    d.deserialize_seq(PairVisitor(
        "\"q\": [x, y], two numbers (m)",
        "a number (m) in \"q\": [x, y]",
    ))
}

fn de_force<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
    d.deserialize_seq(PairVisitor(
        "\"force\": [fx, fy], two numbers (N)",
        "a number (N) in \"force\": [fx, fy]",
    ))
}

fn de_tmin<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    NumSeed("\"tmin\": a torque (N m)").deserialize(d).map(Some)
}

fn de_tmax<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    NumSeed("\"tmax\": a torque (N m)").deserialize(d).map(Some)
}

struct CasesVisitor;

impl<'de> Visitor<'de> for CasesVisitor {
    type Value = Vec<Case>;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("\"cases\": [{\"q\": [x, y], \"force\": [fx, fy]}, ..]")
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<Case>, A::Error> {
        let mut v = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(1 << 20));
        while let Some(c) = seq.next_element()? {
            v.push(c);
        }
        Ok(v)
    }
}

fn de_cases<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Case>, D::Error> {
    d.deserialize_seq(CasesVisitor)
}

fn method(m: AllocMethod, bias: f64) -> Method {
    match m {
        AllocMethod::Clarabel => Method::Clarabel,
        AllocMethod::Fast => Method::Fast,
        AllocMethod::Bias => Method::Bias { n: bias },
    }
}

/// The status word of the README's contract.
fn status_word(a: &Allocation) -> &'static str {
    match a.status {
        AllocationStatus::Ok if a.bound_violations.is_empty() => "ok",
        AllocationStatus::Ok => "bounds violated",
        AllocationStatus::Infeasible { .. } => "infeasible",
        AllocationStatus::Unpolished { .. } => "unpolished",
        AllocationStatus::NotSolved { .. } => "not solved",
        _ => "unknown",
    }
}

fn activity_word(b: BoundActivity) -> &'static str {
    match b {
        BoundActivity::Free => "Free",
        BoundActivity::AtLower => "AtLower",
        BoundActivity::AtUpper => "AtUpper",
    }
}

#[derive(Serialize)]
struct ViolationOut {
    motor: usize,
    torque: f64,
    bound: f64,
}

/// One case's output (keys of the README's contract).
#[derive(Serialize)]
struct CaseOut<'a> {
    #[serde(skip_serializing_if = "Option::is_none")]
    case: Option<usize>,
    #[serde(rename = "T")]
    t: &'a [f64],
    tensions: &'a [f64],
    status: &'static str,
    active: Vec<&'static str>,
    residual: f64,
    solver_iterations: u32,
    #[serde(skip_serializing_if = "Option::is_none")]
    kkt_residual: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    solver_status: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    nearest_force: Option<[f64; 2]>,
    #[serde(rename = "nearest_T", skip_serializing_if = "Option::is_none")]
    nearest_t: Option<&'a [f64]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    nearest_tensions: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    violation_force_norm: Option<f64>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    bound_violations: Vec<ViolationOut>,
}

fn case_out(a: &Allocation, r: f64, case: Option<usize>) -> CaseOut<'_> {
    let mut c = CaseOut {
        case,
        t: &a.torques,
        tensions: &a.tensions,
        status: status_word(a),
        active: a.active.iter().map(|b| activity_word(*b)).collect(),
        residual: a.residual,
        solver_iterations: a.solver_iterations,
        kkt_residual: None,
        solver_status: None,
        nearest_force: None,
        nearest_t: None,
        nearest_tensions: None,
        violation_force_norm: None,
        bound_violations: a
            .bound_violations
            .iter()
            .map(|b| ViolationOut {
                motor: b.motor + 1,
                torque: b.torque,
                bound: b.bound,
            })
            .collect(),
    };
    match &a.status {
        AllocationStatus::Infeasible {
            nearest_wrench,
            nearest_torques,
            violation_norm,
        } => {
            // w = r W T = r^2 F: the nearest producible net force is w* / r^2.
            c.nearest_force = Some([nearest_wrench[0] / (r * r), nearest_wrench[1] / (r * r)]);
            c.nearest_t = Some(nearest_torques);
            c.nearest_tensions = Some(nearest_torques.iter().map(|t| t / r).collect());
            c.violation_force_norm = Some(violation_norm / (r * r));
        }
        AllocationStatus::Unpolished { kkt_residual } => c.kkt_residual = Some(*kkt_residual),
        AllocationStatus::NotSolved { solver_status } => c.solver_status = Some(solver_status),
        _ => {}
    }
    c
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    let k = ((sorted.len() as f64 - 1.0) * p).round() as usize;
    sorted[k.min(sorted.len() - 1)]
}

/// A finite number given to `flag`.
fn number(flag: &str, s: &str, unit: &str) -> anyhow::Result<f64> {
    let v: f64 = s.trim().parse().map_err(|_| {
        anyhow::anyhow!("{flag}: \"{s}\" is not a number (expected a torque in {unit})")
    })?;
    if !v.is_finite() {
        anyhow::bail!("{flag}: {s} is not finite (expected a finite torque in {unit})");
    }
    Ok(v)
}

/// A torque bound and where it came from (for messages).
struct Bound {
    value: f64,
    /// `--tmin`, `FILE:LINE: tmin` or `DESIGN: controller.torque_min`.
    origin: String,
    /// Given by the user for this run (flag or batch file), not the design's default.
    given: bool,
}

/// The line of `key = ...` in a TOML file's text (for messages naming the design's keys).
fn toml_key_line(text: &str, key: &str) -> Option<usize> {
    text.lines().position(|l| {
        l.trim_start()
            .strip_prefix(key)
            .is_some_and(|rest| rest.trim_start().starts_with('='))
    })
}

/// Counts per status and the 0-based indices of the cases that are not ok.
#[derive(Default, Serialize)]
struct Tally {
    ok: usize,
    infeasible: usize,
    infeasible_cases: Vec<usize>,
    unpolished_cases: Vec<usize>,
    not_solved_cases: Vec<usize>,
    bounds_violated_cases: Vec<usize>,
}

impl Tally {
    fn add(&mut self, i: usize, a: &Allocation) {
        match status_word(a) {
            "ok" => self.ok += 1,
            "infeasible" => {
                self.infeasible += 1;
                self.infeasible_cases.push(i);
            }
            "unpolished" => self.unpolished_cases.push(i),
            "bounds violated" => self.bounds_violated_cases.push(i),
            _ => self.not_solved_cases.push(i),
        }
    }

    fn all_ok(&self, cases: usize) -> bool {
        self.ok == cases
    }
}

/// Runs the command. Exit 1 when any case is not `ok` (infeasible, unpolished,
/// not solved, or bounds violated by the bias method).
pub fn run(args: &AllocateArgs) -> anyhow::Result<Outcome> {
    // Flags that do not go together, before anything is read.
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
    let repeat = match &args.repeat {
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
    };
    let design = match &args.design {
        Some(p) => agon_design::Design::from_file(p)?,
        None => agon_design::Design::thesis_rig()?,
    };
    let Some(geometry) = design.setup.plant.tendon_geometry().cloned() else {
        anyhow::bail!("{}: plant: allocation needs a tendon rig", design.source);
    };
    let r = match &design.setup.plant {
        agon_plant::PlantModel::TendonStiff(p) => p.params.pulley_radius,
        agon_plant::PlantModel::TendonElastic(p) => p.params.pulley_radius,
        _ => anyhow::bail!("{}: plant: allocation needs a tendon rig", design.source),
    };
    let n = geometry.n_tendons();
    let design_key = |key: &str| -> String {
        let line = args
            .design
            .as_ref()
            .and_then(|p| std::fs::read_to_string(p).ok())
            .and_then(|text| toml_key_line(&text, key.rsplit('.').next().unwrap_or(key)));
        match line {
            Some(l) => format!("{}:{}: {key}", design.source, l + 1),
            None => format!("{}: {key}", design.source),
        }
    };
    if args.method == AllocMethod::Fast && n != 4 {
        anyhow::bail!(
            "--method fast needs exactly 4 tendons, the design has {n} ({}); use --method clarabel",
            design_key("plant.passage_points")
        );
    }
    let input = match &args.batch {
        Some(p) => Some(super::input::JsonFile::read(p)?),
        None => None,
    };
    let batch: Option<Batch> = match &input {
        Some(f) => Some(f.parse()?),
        None => None,
    };

    // Bounds: flag, else batch file, else design.
    let [d_min, d_max] = design.setup.controller.torque_bounds;
    let bound = |flag: &'static str,
                 key: &'static str,
                 from_batch: Option<f64>,
                 design_value: f64,
                 design_name: &str|
     -> anyhow::Result<Bound> {
        let given = |value, origin| Bound {
            value,
            origin,
            given: true,
        };
        Ok(match (args_value(args, flag), from_batch, &input) {
            (Some(s), _, _) => given(number(flag, s, "N m")?, flag.to_owned()),
            (None, Some(v), Some(f)) => {
                let origin = match f.key_line(key) {
                    Some(l) => format!("{}:{l}: {key}", f.name),
                    None => format!("{}: {key}", f.name),
                };
                given(v, origin)
            }
            _ => Bound {
                value: design_value,
                origin: design_key(design_name),
                given: false,
            },
        })
    };
    let t_min = bound(
        "--tmin",
        "tmin",
        batch.as_ref().and_then(|b| b.tmin),
        d_min,
        "controller.torque_min",
    )?;
    let t_max = bound(
        "--tmax",
        "tmax",
        batch.as_ref().and_then(|b| b.tmax),
        d_max,
        "controller.torque_max",
    )?;
    // The bounds' own rule (TorqueBounds), worded for where each bound came from;
    // `allocate` also needs a finite tmax.
    let bounds = match TorqueBounds::uniform(n, t_min.value, t_max.value)
        .and_then(|b| b.require_finite_upper().map(|()| b))
    {
        Ok(b) => b,
        Err(BoundsError::Negative { .. }) => anyhow::bail!(
            "{}: {} N m is negative: expected a torque >= 0 (a tendon can only pull)",
            t_min.origin,
            t_min.value
        ),
        Err(BoundsError::Unbounded { .. }) => {
            anyhow::bail!("{}: expected a finite torque (N m)", t_max.origin)
        }
        Err(BoundsError::Crossed { .. }) => {
            let (blame, other, what) = if t_min.given || !t_max.given {
                (&t_min, &t_max, "exceeds the largest torque")
            } else {
                (&t_max, &t_min, "is below the smallest torque")
            };
            anyhow::bail!(
                "{}: {} N m {what} {} N m ({}): expected tmin <= tmax",
                blame.origin,
                blame.value,
                other.value,
                other.origin
            );
        }
        Err(e) => anyhow::bail!("{} / {}: {e}", t_min.origin, t_max.origin),
    };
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
        if b.cases.is_empty() {
            return Err(input.error(
                "cases",
                "is empty: expected at least one {\"q\": [x, y], \"force\": [fx, fy]}",
            ));
        }
        // Every case is checked before the first byte of output.
        for (i, c) in b.cases.iter().enumerate() {
            if let Err(e) = geometry.check_configuration(&c.q) {
                return Err(input.error_nth("q", i, &format!("cases[{i}].q"), e));
            }
        }
        if let Some(reps) = repeat {
            if reps.saturating_mul(b.cases.len()) > MAX_TIMED_SOLVES {
                anyhow::bail!(
                    "--repeat: {reps} x {} cases is more than {MAX_TIMED_SOLVES} timed solves",
                    b.cases.len()
                );
            }
        }
        drop(input);
        return run_batch(args, &b.cases, repeat, &mut allocator, &solve, r);
    }

    let (Some(q), Some(f)) = (&args.q, &args.force) else {
        let missing = if args.q.is_none() {
            "--q x,y"
        } else {
            "--force fx,fy"
        };
        anyhow::bail!(
            "allocate: expected {missing} (both --q x,y and --force fx,fy, or --batch cases.json)"
        );
    };
    let q = parse_list("--q", q)?;
    if q.len() != 2 {
        anyhow::bail!("--q: expected 2 numbers x,y (m), got {}", q.len());
    }
    let f = parse_list("--force", f)?;
    let f: [f64; 2] = f
        .as_slice()
        .try_into()
        .map_err(|_| anyhow::anyhow!("--force: expected 2 numbers fx,fy (N), got {}", f.len()))?;
    geometry
        .check_configuration(&q)
        .map_err(|e| anyhow::anyhow!("--q: {e}"))?;
    let mut a = Allocation::empty();
    solve(&mut allocator, &q, f, &mut a)?;
    if args.json {
        let v = case_out(&a, r, None);
        out(&format!("{}\n", serde_json::to_string_pretty(&v)?))?;
    } else {
        let mut s = format!("status: {}", status_word(&a));
        match &a.status {
            AllocationStatus::Unpolished { kkt_residual } => {
                s.push_str(&format!(" (KKT residual {kkt_residual:.3e} N m)"));
            }
            AllocationStatus::NotSolved { solver_status } => {
                s.push_str(&format!(" (Clarabel: {solver_status})"));
            }
            _ => {}
        }
        s.push('\n');
        for i in 0..n {
            s.push_str(&format!(
                "  motor {}: T = {:.6} N m, tension {:.4} N, {}\n",
                i + 1,
                a.torques[i],
                a.tensions[i],
                activity_word(a.active[i])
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
        if let Some(nf) = case_out(&a, r, None).nearest_force {
            s.push_str(&format!(
                "  nearest producible force: [{}, {}] N\n",
                nf[0], nf[1]
            ));
        }
        out(&s)?;
    }
    Ok(if status_word(&a) == "ok" {
        Outcome::Ok
    } else {
        Outcome::PropertyFails
    })
}

fn args_value<'a>(args: &'a AllocateArgs, flag: &str) -> Option<&'a String> {
    match flag {
        "--tmin" => args.tmin.as_ref(),
        "--tmax" => args.tmax.as_ref(),
        _ => None,
    }
}

/// The batch: each case's output written as it is computed (JSON: one line per
/// case inside `"results": [...]`), then the tally and the timing.
fn run_batch(
    args: &AllocateArgs,
    cases: &[Case],
    repeat: Option<usize>,
    allocator: &mut Allocator,
    solve: &impl Fn(&mut Allocator, &[f64], [f64; 2], &mut Allocation) -> agon_synth::Result<()>,
    r: f64,
) -> anyhow::Result<Outcome> {
    let stdout = std::io::stdout();
    let mut w = std::io::BufWriter::with_capacity(1 << 16, stdout.lock());
    let method_name = format!("{:?}", args.method).to_lowercase();
    let mut tally = Tally::default();
    let mut a = Allocation::empty();
    let write = |w: &mut std::io::BufWriter<_>, s: &[u8]| -> anyhow::Result<bool> {
        match w.write_all(s) {
            Ok(()) => Ok(true),
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(false),
            Err(e) => Err(super::stdout_failed(&e)),
        }
    };
    // `open`: stdout still takes output (false after a closed pipe).
    let mut open = true;
    if args.json {
        let head = format!("{{\n  \"method\": \"{method_name}\",\n  \"results\": [\n");
        open = write(&mut w, head.as_bytes())?;
    }
    let mut line = Vec::with_capacity(512);
    for (i, c) in cases.iter().enumerate() {
        solve(allocator, &c.q, c.force, &mut a)
            .map_err(|e| anyhow::anyhow!("--batch: cases[{i}]: {e}"))?;
        tally.add(i, &a);
        if args.json && open {
            line.clear();
            line.extend_from_slice(b"    ");
            serde_json::to_writer(&mut line, &case_out(&a, r, Some(i)))?;
            line.extend_from_slice(if i + 1 < cases.len() { b",\n" } else { b"\n" });
            open = write(&mut w, &line)?;
        }
    }
    let timing = match repeat {
        Some(reps) => {
            let mut per = Vec::with_capacity(reps * cases.len());
            for _ in 0..reps {
                for c in cases {
                    let t0 = Instant::now();
                    solve(allocator, &c.q, c.force, &mut a)?;
                    per.push(t0.elapsed().as_secs_f64());
                }
            }
            per.sort_by(f64::total_cmp);
            Some(serde_json::json!({
                "median_s_per_instance": percentile(&per, 0.5),
                "p90_s_per_instance": percentile(&per, 0.9),
                "min_s_per_instance": per[0],
                "instances": per.len(),
            }))
        }
        None => None,
    };
    if open {
        let text = if args.json {
            let mut tail = serde_json::to_value(&tally)?;
            tail["cases"] = cases.len().into();
            if let Some(t) = &timing {
                tail["timing"] = t.clone();
            }
            let body = serde_json::to_string_pretty(&tail)?;
            // `{ ...keys... }` continues the object after "results".
            let keys = body
                .trim()
                .trim_start_matches('{')
                .trim_end_matches('}')
                .trim_end();
            format!("  ],{keys}\n}}\n")
        } else {
            let list = |v: &[usize]| {
                let shown: Vec<String> = v.iter().take(20).map(ToString::to_string).collect();
                let more = if v.len() > 20 { ", ..." } else { "" };
                format!("{}{more}", shown.join(", "))
            };
            let mut s = format!(
                "method: {method_name}\ncases: {}\nok: {}\n",
                cases.len(),
                tally.ok
            );
            for (word, v) in [
                ("infeasible", &tally.infeasible_cases),
                ("unpolished", &tally.unpolished_cases),
                ("not solved", &tally.not_solved_cases),
                ("bounds violated", &tally.bounds_violated_cases),
            ] {
                if !v.is_empty() {
                    s.push_str(&format!("{word}: {} (cases {})\n", v.len(), list(v)));
                }
            }
            if let Some(t) = &timing {
                s.push_str(&format!(
                    "timing: median {:.3e} s, p90 {:.3e} s, min {:.3e} s per instance ({} instances)\n",
                    t["median_s_per_instance"].as_f64().unwrap_or(f64::NAN),
                    t["p90_s_per_instance"].as_f64().unwrap_or(f64::NAN),
                    t["min_s_per_instance"].as_f64().unwrap_or(f64::NAN),
                    t["instances"]
                ));
            }
            s
        };
        if write(&mut w, text.as_bytes())? {
            match w.flush() {
                Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
                    return Err(super::stdout_failed(&e))
                }
                _ => {}
            }
        }
    }
    Ok(if tally.all_ok(cases.len()) {
        Outcome::Ok
    } else {
        Outcome::PropertyFails
    })
}
