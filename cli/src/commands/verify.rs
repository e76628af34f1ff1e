//! `agon verify`: the properties of a design (or of a model) over sampled regions, with
//! counterexamples; exit 1 when one fails.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;

use crate::Outcome;

/// Arguments of `agon verify`.
#[derive(Debug, Args)]
pub struct VerifyArgs {
    /// A design file (default: the built-in thesis rig; not with --model), or
    /// `merge FILE...`: combine the `--json` outputs of the shards of one sweep, or
    /// `check-certificate FILE`: re-verify a certificate written by --certify.
    #[arg(value_name = "DESIGN | merge FILE... | check-certificate FILE")]
    targets: Vec<PathBuf>,
    /// Check a model instead of a design: a preset, a .urdf or a .toml file.
    #[arg(long)]
    model: Option<String>,
    /// Tip link and locked joints of a .urdf model (with --model).
    #[command(flatten)]
    urdf: super::UrdfArgs,
    /// Only this property: mass-matrix, skew, identities, lyapunov, torque-bounds,
    /// tension-positivity, voltage, feasibility.
    #[arg(long)]
    property: Option<String>,
    /// Points sampled per property (a grid rounds down to k^d; default: the design's
    /// [verify] samples, else 10000).
    #[arg(long)]
    samples: Option<u64>,
    /// Seed of the uniform and Sobol samplers (default: the design's, else 1).
    #[arg(long)]
    seed: Option<u64>,
    /// Sampler: sobol (scrambled Sobol), uniform (seeded random) or grid (default: the
    /// design's, else sobol).
    #[arg(long)]
    sampler: Option<String>,
    /// Region: xmin,xmax,ymin,ymax (m) for a tendon rig; lo,hi per joint for a chain.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    region: Option<Vec<f64>>,
    /// Largest sampled speed per coordinate, m/s or rad/s (default: the design's, else 0.5).
    #[arg(long)]
    qd_max: Option<f64>,
    /// This run's share of every sample: i/n (points with index = i mod n).
    #[arg(long)]
    shard: Option<String>,
    /// Also draw each sampled property's margin over the configuration plane (with
    /// its zero contour) as DIR/<property>[-<allocation>-<mode>].png.
    #[arg(long, value_name = "DIR")]
    heatmaps: Option<PathBuf>,
    /// Replace a non-empty --heatmaps folder that agon did not write.
    #[arg(long)]
    force: bool,
    /// Threads for the sampling (default: one per core).
    #[arg(long)]
    threads: Option<usize>,
    /// Prove the property (--property) over the region by branch and bound with
    /// interval enclosures: proved, fails (a rechecked counterexample) or undecided.
    #[arg(long)]
    certify: bool,
    /// With --certify: write the certificate (JSON) to this file.
    #[arg(long, value_name = "OUT.json")]
    certificate: Option<PathBuf>,
    /// With --certify --property mass-matrix: also prove lambda_min(M) >= this (kg m^2).
    #[arg(long, value_name = "F")]
    lambda_min: Option<f64>,
    /// With --property observer-certificate and the LMI gain: design it at this decay
    /// rate (1/s, one LMI solve) instead of the largest rate certified (a bisection).
    #[arg(long, value_name = "A")]
    observer_decay: Option<f64>,
    /// With --certify: most boxes enclosed before the verdict is undecided.
    #[arg(long, default_value_t = 200_000)]
    max_boxes: usize,
    /// Print JSON: {"properties": [...]}.
    #[arg(long)]
    json: bool,
}

/// Runs the command.
pub fn run(args: &VerifyArgs) -> anyhow::Result<Outcome> {
    if args
        .targets
        .first()
        .is_some_and(|t| t.as_os_str() == "merge")
    {
        return merge(&args.targets[1..], args.json);
    }
    if args
        .targets
        .first()
        .is_some_and(|t| t.as_os_str() == "check-certificate")
    {
        return super::verify_certify::check(&args.targets[1..], args.json);
    }
    if let Some(a) = args.observer_decay {
        if !(a.is_finite() && a >= 0.0) {
            anyhow::bail!("--observer-decay: expected a finite decay rate >= 0 (1/s), got {a}");
        }
        if args.certify {
            anyhow::bail!("--observer-decay: not with --certify (the proof is for the gain of the largest certified rate)");
        }
    }
    if args.certify {
        return certify(args);
    }
    if args.certificate.is_some() || args.lambda_min.is_some() {
        anyhow::bail!("--certificate and --lambda-min: only with --certify");
    }
    if args.targets.len() > 1 {
        anyhow::bail!(
            "verify: expected one design file, got {} ({}); to combine shard results use agon verify merge FILE...",
            args.targets.len(),
            args.targets
                .iter()
                .map(|t| t.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let design_path = args.targets.first();
    let sampler = match &args.sampler {
        None => None,
        Some(k) => Some(agon_verify::Sampler::from_key(k).ok_or_else(|| {
            anyhow::anyhow!("--sampler: unknown sampler \"{k}\": expected sobol, uniform or grid")
        })?),
    };
    if let Some(p) = &args.property {
        agon_verify::suite::check_property_name(p)?;
    }
    if let Some(q) = args.qd_max {
        if !(q.is_finite() && q >= 0.0) {
            anyhow::bail!("--qd-max: expected a finite speed >= 0, got {q}");
        }
    }
    if args.samples == Some(0) {
        anyhow::bail!("--samples: expected at least 1, got 0");
    }
    let shard = match &args.shard {
        None => (0, 1),
        Some(s) => parse_shard(s)?,
    };
    if let Some(t) = args.threads {
        if t == 0 {
            anyhow::bail!("--threads: expected at least 1, got 0");
        }
        // The global pool is built once per process; agon runs one command.
        rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build_global()
            .map_err(|e| anyhow::anyhow!("--threads {t}: {e}"))?;
    }
    // The design, if any: its [verify] table gives the defaults the flags override.
    let subject = match (&args.model, design_path) {
        (Some(m), Some(d)) => anyhow::bail!(
            "--model {m}: checks a model, not the design {} (give one or the other)",
            d.display()
        ),
        (Some(m), None) => Subject::Model(Box::new(load_model_plant(m, &args.urdf)?)),
        (None, _) if args.urdf.given() => anyhow::bail!(
            "--tip/--lock: apply to a .urdf model given with --model (a design file sets tip_link and locked under [plant])"
        ),
        (None, d) => Subject::Design(Box::new(super::read_design(d.map(PathBuf::as_path))?)),
    };
    let dv = match &subject {
        Subject::Design(d) => d.verify.clone(),
        Subject::Model(_) => agon_design::VerifyDesign::default(),
    };
    let observer = |n: &str| n == "observer-certificate";
    let checks_observer = match &args.property {
        Some(p) => observer(p),
        None => dv.properties.iter().any(|n| observer(n)),
    };
    if args.observer_decay.is_some() && !checks_observer {
        anyhow::bail!("--observer-decay: only with --property observer-certificate (or a design whose [verify] properties list it)");
    }
    let bar = progress_bar();
    // The design's (or a model's default) options, then the flags over them.
    let mut opts = dv.suite_options();
    if let Some(n) = args.samples {
        opts.sample.samples = n;
    }
    if let Some(k) = args.seed {
        opts.sample.seed = k;
    }
    if let Some(k) = sampler {
        opts.sample.sampler = k;
    }
    opts.sample.shard = shard;
    if let Some(p) = &args.property {
        opts.only = vec![p.clone()];
    }
    if let Some(r) = &args.region {
        opts.region = Some(r.clone());
    }
    if let Some(q) = args.qd_max {
        opts.qd_max = q;
    }
    opts.map = args.heatmaps.as_ref().map(|_| HEATMAP_GRID);
    opts.observer_decay = args.observer_decay;
    opts.progress = bar
        .clone()
        .map(|b| std::sync::Arc::new(move |k: u64| b.inc(k)) as agon_verify::suite::Progress);
    let reports = match &subject {
        Subject::Model(plant) => agon_verify::verify_model(plant, &opts).context("--model")?,
        Subject::Design(design) => {
            agon_design::verify(design, Some(&design.workspace.wrench), &opts)
                .with_context(|| format!("invalid design {}", design.source))?
        }
    };
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    if let Some(dir) = &args.heatmaps {
        super::verify_maps::write(dir, args.force, &reports)?;
    }
    print(&reports, args.json)
}

/// The grid of `--heatmaps` (each cell the smallest margin over
/// [`agon_verify::MAP_INNER_DRAWS`] draws of the other coordinates).
const HEATMAP_GRID: (usize, usize) = (61, 61);

/// A spinner counting the sampled points, on a terminal's stderr only (never in a
/// pipe or a CI log).
fn progress_bar() -> Option<indicatif::ProgressBar> {
    use std::io::IsTerminal;
    if !std::io::stderr().is_terminal() {
        return None;
    }
    let b = indicatif::ProgressBar::new_spinner();
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{spinner} {human_pos} states checked ({per_sec})")
    {
        b.set_style(style);
    }
    b.enable_steady_tick(std::time::Duration::from_millis(120));
    Some(b)
}

/// `--certify`: one property proved over the region (see verify_certify.rs).
fn certify(args: &VerifyArgs) -> anyhow::Result<Outcome> {
    if let Some(s) = &args.shard {
        anyhow::bail!("--shard {s}: not with --certify (a proof covers the whole region; narrow --region to split it)");
    }
    if args.targets.len() > 1 {
        anyhow::bail!(
            "verify --certify: expected one design file, got {}",
            args.targets.len()
        );
    }
    let region = args.region.as_deref();
    let (p, c) = (args.property.as_deref(), args.certificate.as_deref());
    let m = super::verify_certify::Search {
        max_boxes: args.max_boxes,
        lambda_min: args.lambda_min,
    };
    match &args.model {
        Some(model) => {
            if let Some(d) = args.targets.first() {
                anyhow::bail!(
                    "--model {model}: checks a model, not the design {} (give one or the other)",
                    d.display()
                );
            }
            let plant = load_model_plant(model, &args.urdf)?;
            super::verify_certify::run(&plant, None, p, region, m, c, args.json)
        }
        None if args.urdf.given() => anyhow::bail!(
            "--tip/--lock: apply to a .urdf model given with --model (a design file sets tip_link and locked under [plant])"
        ),
        None => {
            let design = super::read_design(args.targets.first().map(PathBuf::as_path))?;
            let ctl = &design.setup.controller;
            let limits = super::verify_certify::DesignLimits {
                torque_bounds: ctl.torque_bounds,
                bias_torque: ctl.bias_torque,
                forces: design.workspace.wrench.clone(),
            };
            super::verify_certify::run(
                &design.setup.plant,
                Some(&limits),
                p,
                region,
                m,
                c,
                args.json,
            )
            .with_context(|| format!("design {}", design.source))
        }
    }
}

/// Prints the reports (JSON or one line each); exit 1 when a gating property fails.
fn print(reports: &[agon_verify::PropertyReport], json: bool) -> anyhow::Result<Outcome> {
    let fails = reports
        .iter()
        .any(|r| r.fails() && r.details.get("baseline") != Some(&serde_json::Value::Bool(true)));
    let text = if json {
        format!(
            "{}\n",
            serde_json::to_string_pretty(&serde_json::json!({ "properties": reports }))?
        )
    } else {
        reports.iter().map(line).collect()
    };
    super::out(&text)?;
    Ok(if fails {
        Outcome::PropertyFails
    } else {
        Outcome::Ok
    })
}

/// `agon verify merge FILE...`: the shards' `--json` outputs as one verdict.
fn merge(files: &[PathBuf], json: bool) -> anyhow::Result<Outcome> {
    if files.is_empty() {
        anyhow::bail!("verify merge: expected the --json outputs of the shards, got no file");
    }
    #[derive(serde::Deserialize)]
    struct Output {
        properties: Vec<agon_verify::PropertyReport>,
    }
    let mut shards = Vec::with_capacity(files.len());
    for f in files {
        let input = super::input::JsonFile::read(f)?;
        let o: Output = input.parse()?;
        shards.push(o.properties);
    }
    let merged = agon_verify::merge(&shards).context("verify merge")?;
    print(&merged, json)
}

/// The plant of `--model`, with `--tip`/`--lock`, its warnings printed.
fn load_model_plant(model: &str, urdf: &super::UrdfArgs) -> anyhow::Result<agon_plant::PlantModel> {
    let (plant, warnings) = agon_design::load_plant_with(model, &urdf.options()?)?;
    super::print_warnings(&warnings);
    Ok(plant)
}

/// What is checked: a model (`--model`) or a design (the built-in one by default).
enum Subject {
    Model(Box<agon_plant::PlantModel>),
    Design(Box<agon_design::Design>),
}

/// `i/n` with `0 <= i < n`.
fn parse_shard(s: &str) -> anyhow::Result<(u64, u64)> {
    let parsed = s
        .split_once('/')
        .and_then(|(i, n)| Some((i.trim().parse().ok()?, n.trim().parse().ok()?)));
    match parsed {
        Some((i, n)) if n > 0 && i < n => Ok((i, n)),
        _ => anyhow::bail!("--shard: expected i/n with 0 <= i < n (e.g. 0/4), got \"{s}\""),
    }
}

/// One line per property: verdict, name, where it was checked, and the worst point.
fn line(r: &agon_verify::PropertyReport) -> String {
    let mark = match r.status {
        agon_verify::Status::Holds => "holds",
        agon_verify::Status::Proved => "proved",
        agon_verify::Status::Fails => "FAILS",
        agon_verify::Status::Undecided => "undecided",
    };
    let mut tags = Vec::new();
    for k in ["allocation", "mode"] {
        if let Some(serde_json::Value::String(v)) = r.details.get(k) {
            tags.push(v.clone());
        }
    }
    if r.details.get("baseline") == Some(&serde_json::Value::Bool(true)) {
        tags.push("baseline, not gating".into());
    }
    let tags = if tags.is_empty() {
        String::new()
    } else {
        format!(" [{}]", tags.join(", "))
    };
    let mut s = format!(
        "{mark}: {}{tags}: {} samples, worst value {}",
        r.property,
        r.samples,
        super::num(r.worst_value)
    );
    for (k, v) in &r.bounds {
        s.push_str(&format!(", {k} {v}"));
    }
    if r.status == agon_verify::Status::Fails {
        if let Some(c) = &r.counterexample {
            let at = c
                .point
                .iter()
                .map(|(k, v)| format!("{k} = {v}"))
                .collect::<Vec<_>>()
                .join(", ");
            s.push_str(&format!(" at {at}"));
            match (&c.component, c.index) {
                (Some(what), _) => s.push_str(&format!(" ({what})")),
                (None, Some(i)) => s.push_str(&format!(" (#{})", i + 1)),
                (None, None) => {}
            }
        }
    }
    if let Some(why) = &r.reason {
        s.push_str(&format!(" ({why})"));
    }
    s.push('\n');
    s
}
