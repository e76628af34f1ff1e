//! `agon observer`: observer gain tables. `--method decentralized`: per-motor
//! disturbance-observer gains; `lmi`: one constant gain for the elastic rig with a
//! quadratic certificate over the workspace region; `riccati`: the same by the
//! Petersen-Hollot gamma-search; `lqg-nominal`: the thesis's LQG gain at `q = 0` with its
//! stability checked over the same region. The three elastic methods print one table
//! and one set of JSON keys ([`emit_gain`]), plus each method's own keys.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use serde_json::json;

use super::{emit, num, TableFormat};
use crate::Outcome;

/// Observer design methods.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Method {
    /// The 3-state (theta, thetad, Delta f) observer of each motor [Y97 (3.37)-(3.39)].
    Decentralized,
    /// One constant L for the elastic rig over the region, certified by P > 0 at the
    /// vertices of the parameter polytope (docs/models.md 4.6, the LMI route).
    Lmi,
    /// One constant L for the elastic rig over the region by the Petersen-Hollot
    /// gamma-search on the structured norm-bounded cover of F(q) - F(0)
    /// (docs/models.md 4.6, the Riccati route (a), [Y97 (4.34)-(4.45)]).
    Riccati,
    /// The thesis's fallback: the LQG (Kalman) gain at q = 0, checked over the region.
    LqgNominal,
}

/// Where the LMIs are imposed (agon_synth::elastic::LmiPoints).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Points {
    /// The decay-rate bracket on a 5 x 5 grid, then the polytope's vertices.
    GridThenVertices,
    /// The polytope's vertices.
    Vertices,
    /// A 5 x 5 grid of the region.
    Grid,
}

impl Method {
    /// The method's name on the command line and in the JSON.
    fn word(self) -> &'static str {
        match self {
            Method::Decentralized => "decentralized",
            Method::Lmi => "lmi",
            Method::Riccati => "riccati",
            Method::LqgNominal => "lqg-nominal",
        }
    }
}

/// Arguments of `agon observer`.
#[derive(Debug, Args)]
pub struct ObserverArgs {
    /// Design method.
    #[arg(long, value_enum, default_value = "lmi")]
    method: Method,
    /// Design file (default: the thesis rig, with elastic tendons for lmi, riccati and
    /// lqg-nominal).
    #[arg(long)]
    design: Option<PathBuf>,
    /// Observer poles for --method decentralized, comma-separated: real numbers or
    /// complex pairs written a+bi,a-bi.
    #[arg(long, allow_hyphen_values = true)]
    poles: Option<String>,
    /// Required decay rate alpha (1/s): for lmi and lqg-nominal one LMI solve at alpha
    /// (default: the largest rate certified, by bisection); for riccati the search runs
    /// on F(0) + alpha I (default 0), so the reported rate is alpha plus the certificate's.
    #[arg(long)]
    decay: Option<f64>,
    /// Where --method lmi imposes its LMIs: grid-then-vertices (the default: the bracket on
    /// a 5 x 5 grid, then the 81 polytope vertices, certified over the whole region),
    /// vertices (bisection at the vertices from scratch), grid (fast; the grid's P is then
    /// only checked at the vertices).
    #[arg(long, value_enum, default_value = "grid-then-vertices")]
    lmi_points: Points,
    /// The workspace region |x| + |y| <= RADIUS (m) the gain must serve.
    #[arg(long, default_value_t = 0.06)]
    region_radius: f64,
    /// Output format.
    #[arg(long, value_enum, default_value_t = TableFormat::Markdown)]
    format: TableFormat,
    /// Shorthand for --format json (not together with --format).
    #[arg(long, conflicts_with = "format")]
    json: bool,
}

impl ObserverArgs {
    /// The output format, `--json` being `--format json`.
    fn table_format(&self) -> TableFormat {
        if self.json {
            TableFormat::Json
        } else {
            self.format
        }
    }
}

/// Parses `-20`, `-3+4i`, `-3-4i` (also with `j`).
fn parse_pole(s: &str) -> anyhow::Result<(f64, f64)> {
    let t = s.trim();
    let bad = || {
        anyhow::anyhow!("--poles: \"{t}\" is not a pole (expected a number such as -20, or a complex number such as -3+4i)")
    };
    let Some(body) = t.strip_suffix('i').or_else(|| t.strip_suffix('j')) else {
        let re: f64 = t.parse().map_err(|_| bad())?;
        return if re.is_finite() {
            Ok((re, 0.0))
        } else {
            Err(bad())
        };
    };
    // Split at the last sign that is not an exponent's or the leading one.
    let bytes = body.as_bytes();
    let split = (1..bytes.len())
        .rev()
        .find(|&k| (bytes[k] == b'+' || bytes[k] == b'-') && !matches!(bytes[k - 1], b'e' | b'E'))
        .ok_or_else(bad)?;
    let re: f64 = body[..split].parse().map_err(|_| bad())?;
    let im_text = &body[split..];
    let im: f64 = match im_text {
        "+" => 1.0,
        "-" => -1.0,
        _ => im_text.parse().map_err(|_| bad())?,
    };
    if !(re.is_finite() && im.is_finite()) {
        return Err(bad());
    }
    Ok((re, im))
}

/// Runs the command.
pub fn run(args: &ObserverArgs) -> anyhow::Result<Outcome> {
    if args.method != Method::Decentralized {
        return robust(args);
    }
    let Some(poles) = args.poles.as_deref() else {
        anyhow::bail!("--poles: required with --method decentralized (expected 3 poles, e.g. --poles -20,-30,-50)");
    };
    let design = super::read_design(args.design.as_deref())?;
    let params = match &design.setup.plant {
        agon_plant::PlantModel::TendonStiff(p) => p.params,
        agon_plant::PlantModel::TendonElastic(p) => p.params,
        _ => anyhow::bail!(
            "{}: plant: the decentralized observer needs a tendon rig (kind = \"tendon-stiff\" or \"tendon-elastic\")",
            design.source
        ),
    };
    let poles: Vec<(f64, f64)> = poles
        .split(',')
        .map(parse_pole)
        .collect::<anyhow::Result<_>>()?;
    let Ok(p3) = <[(f64, f64); 3]>::try_from(poles.as_slice()) else {
        anyhow::bail!(
            "--poles: expected 3 poles for the (theta, thetad, Delta f) observer, got {}",
            poles.len()
        );
    };
    if let Some(&(re, im)) = p3.iter().find(|(re, _)| *re >= 0.0) {
        anyhow::bail!(
            "--poles: {} is not in the open left half plane (expected Re < 0: the observer's error must decay)",
            if im == 0.0 { format!("{re}") } else { format!("{re}{im:+}i") }
        );
    }
    if let Some(&(re, im)) = p3
        .iter()
        .find(|&&(re, im)| im != 0.0 && !p3.iter().any(|&(r2, i2)| r2 == re && i2 == -im))
    {
        anyhow::bail!(
            "--poles: {re}{im:+}i has no conjugate {re}{:+}i (expected complex poles in conjugate pairs: the gains are real)",
            -im
        );
    }
    let (r, j) = (params.pulley_radius, params.rotor_inertia);
    let g = agon_synth::disturbance_observer_gains(r, j, p3)
        .map_err(|e| anyhow::anyhow!("--poles: {e}"))?;
    let motors = design.n_motors();
    let rows: Vec<Vec<String>> = (1..=motors)
        .map(|i| vec![i.to_string(), num(g.k1), num(g.k2), num(g.k3)])
        .collect();
    let value = json!({
        "method": args.method.word(),
        "design": design.name,
        "r": r,
        "J": j,
        "poles": p3.iter().map(|&(re, im)| [re, im]).collect::<Vec<_>>(),
        "k": [g.k1, g.k2, g.k3],
        "motors": (1..=motors).map(|i| json!({"motor": i, "k1": g.k1, "k2": g.k2, "k3": g.k3})).collect::<Vec<_>>(),
        "achieved_poles": g.achieved_poles.iter().map(|&(re, im)| [re, im]).collect::<Vec<_>>(),
        "pole_error": g.max_pole_error,
        "closed_form_discrepancy": g.closed_form_discrepancy,
    });
    let format = args.table_format();
    emit(
        &format!(
            "Decentralized disturbance observer, s^3 + k1 s^2 + k2 s - (r/J) k3 (r = {r} m, J = {j} kg m^2) [Y97 (3.37)-(3.39)]"
        ),
        &["motor", "k1", "k2", "k3"],
        &rows,
        &value,
        format,
    )?;
    Ok(Outcome::Ok)
}

/// `--method lmi`, `lqg-nominal` and `riccati` on the elastic rig.
fn robust(args: &ObserverArgs) -> anyhow::Result<Outcome> {
    use agon_synth::elastic::{
        check_fixed_gain, design_lmi_observer, ElasticLpv, ObserverDesign, RobustObserverOptions,
        WorkspaceRegion,
    };
    let method = args.method.word();
    let (name, rig) = match args.design.as_deref() {
        None => (
            "thesis rig, elastic tendons".to_string(),
            agon_plant::ElasticTendonPositioner::thesis_rig(),
        ),
        Some(path) => {
            let design = agon_design::Design::from_file(path)?;
            match &design.setup.plant {
                agon_plant::PlantModel::TendonElastic(p) => (design.name.clone(), p.clone()),
                other => anyhow::bail!(
                    "{}: plant: --method {method} needs an elastic tendon rig (expected kind = \"tendon-elastic\", got \"{}\")",
                    design.source,
                    match other {
                        agon_plant::PlantModel::TendonStiff(_) => "tendon-stiff",
                        _ => "chain",
                    }
                ),
            }
        }
    };
    if let Some(a) = args.decay {
        if !(a.is_finite() && a >= 0.0) {
            anyhow::bail!("--decay: expected a finite decay rate >= 0 (1/s), got {a}");
        }
    }
    let region = WorkspaceRegion::diamond(args.region_radius)
        .map_err(|e| anyhow::anyhow!("--region-radius: {e}"))?;
    if args.method == Method::Riccati {
        return riccati(args, &name, &rig, &region);
    }
    let lpv = ElasticLpv::new(&rig);
    let mut o = RobustObserverOptions::new(region.clone());
    o.decay = args.decay;
    o.points = match args.lmi_points {
        Points::GridThenVertices => agon_synth::elastic::LmiPoints::GridThenVertices(5),
        Points::Vertices => agon_synth::elastic::LmiPoints::Vertices,
        Points::Grid => agon_synth::elastic::LmiPoints::Grid(5),
    };
    if let Some(a) = args.decay {
        // check_fixed_gain searches the largest rate; capped at its lower end `a`, the
        // search is the one feasibility solve at `a` (a second one at the smallest
        // positive rate when a = 0).
        o.lmi.alpha = a;
        o.search.alpha_cap = a.max(f64::MIN_POSITIVE);
    }
    let obs = if args.method == Method::Lmi {
        design_lmi_observer(&lpv, &o).map_err(|e| anyhow::anyhow!("--region-radius: {e}"))?
    } else {
        let nominal = agon_synth::ElasticObserver::design(
            &rig,
            &ObserverDesign::thesis(lpv.n_tendons()),
            &vec![0.0; lpv.nx()],
        )?;
        check_fixed_gain(&lpv, nominal.gain(), &o)
            .map_err(|e| anyhow::anyhow!("--region-radius: {e}"))?
    };
    let mut extra = serde_json::Map::new();
    extra.insert("lmi_solves".into(), obs.solves.into());
    let more = json!({
        "lmi_decay_rate": obs.lmi_decay_rate,
        "grid_decay_rate": obs.grid_decay_rate,
        "decay_rate_upper_status": obs.decay_upper_status.map(|s| s.as_str()),
        "region_decay_rate_upper": obs.region_decay_upper.map(|u| u.0),
        "region_decay_rate_upper_status": obs.region_decay_upper.map(|u| u.1.as_str()),
        "lmi_points": match obs.points {
            agon_synth::elastic::LmiPoints::Grid(_) => "grid",
            _ => "vertices",
        },
    });
    if let serde_json::Value::Object(m) = more {
        extra.extend(m);
    }
    emit_gain(
        args,
        &GainTable {
            method,
            design: &name,
            region: &region,
            n_tendons: lpv.n_tendons(),
            l: Some(&obs.l),
            p: obs.p.as_ref(),
            decay_rate: obs.decay_rate,
            decay_upper: obs.decay_upper,
            certified: obs.certified,
            status: obs.status.as_str(),
            vertex_margins: &obs.vertex_margins,
            grid: Some(&obs.grid),
            tightness: &obs.tightness,
        },
        extra,
    )
}

/// `--method riccati`: the Petersen-Hollot gamma-search on the structured cover
/// (`agon_synth::robust::elastic_riccati_observer`), with its per-class evidence. No
/// admissible `gamma` is an answer (exit 0, `certified: false`), not an error.
fn riccati(
    args: &ObserverArgs,
    name: &str,
    rig: &agon_plant::ElasticTendonPositioner,
    region: &agon_synth::elastic::WorkspaceRegion,
) -> anyhow::Result<Outcome> {
    use agon_synth::robust::{
        elastic_riccati_observer, ElasticRiccatiOptions, GammaClass, RiccatiObserverStatus,
    };
    let o = ElasticRiccatiOptions {
        radius: args.region_radius,
        decay: args.decay.unwrap_or(0.0),
        ..ElasticRiccatiOptions::default()
    };
    let r =
        elastic_riccati_observer(rig, &o).map_err(|e| anyhow::anyhow!("--region-radius: {e}"))?;
    let status = match r.status {
        RiccatiObserverStatus::Certified => "solved",
        RiccatiObserverStatus::NoAdmissibleGamma => "no admissible gamma",
        _ => "not certified",
    };
    // The search ran on the dual; the observer's gamma is 1 / gamma_dual, so every range
    // is inverted (and reversed) into the observer form.
    let dual = &r.search.dual;
    let evidence = |c: &GammaClass| -> serde_json::Value {
        match c {
            GammaClass::Admissible {
                min_eig_ratio,
                decay_rate,
            } => json!({"min_eig_ratio": min_eig_ratio, "decay_rate": decay_rate}),
            GammaClass::ImaginaryAxis {
                eigenvalue,
                relative_real_part,
            } => {
                json!({"hamiltonian_eigenvalue": [eigenvalue.0, eigenvalue.1], "relative_real_part": relative_real_part})
            }
            GammaClass::NotPositiveDefinite { min_eig, max_eig } => {
                json!({"min_eig": min_eig, "max_eig": max_eig})
            }
            GammaClass::NotCertified { decay_rate } => json!({"decay_rate": decay_rate}),
            GammaClass::NoStabilizingSolution(s) | GammaClass::Unresolved(s) => {
                let (word, why) = super::linear::status::riccati_status(s);
                json!({"care": word, "reason": why})
            }
            _ => serde_json::Value::Null,
        }
    };
    let mut classes = Vec::with_capacity(dual.runs.len());
    let mut first = 0;
    for run in &dual.runs {
        let points = dual.scan.get(first..first + run.points).unwrap_or_default();
        first += run.points;
        let Some(mid) = points.get(points.len() / 2) else {
            continue;
        };
        classes.push(json!({
            "class": gamma_class_word(&mid.class),
            "gamma_lo": 1.0 / run.gamma_hi,
            "gamma_hi": 1.0 / run.gamma_lo,
            "points": run.points,
            "evidence_gamma": 1.0 / mid.gamma,
            "evidence": evidence(&mid.class),
        }));
    }
    classes.reverse();
    let admissible: Vec<serde_json::Value> = dual
        .admissible
        .iter()
        .rev()
        .map(|iv| {
            json!({
                "lo": 1.0 / iv.hi,
                "hi": 1.0 / iv.lo,
                "lo_at_scan_limit": iv.hi_at_scan_limit,
                "hi_at_scan_limit": iv.lo_at_scan_limit,
            })
        })
        .collect();
    let scan_range = match (dual.scan.first(), dual.scan.last()) {
        (Some(a), Some(b)) => json!([1.0 / b.gamma, 1.0 / a.gamma]),
        _ => serde_json::Value::Null,
    };
    let certificate = r.search.observer.as_ref().map(|obs| {
        let c = &obs.certificate;
        json!({
            "holds": c.holds,
            "decay_rate": c.decay_rate,
            "max_eig": c.max_eig,
            "min_eig_P": c.min_eig_p,
            "scaled_margin": c.scaled_margin,
            "rounding_bound": c.rounding_bound,
        })
    });
    let cover = &r.cover;
    let mut extra = serde_json::Map::new();
    extra.insert("gamma".into(), json!(r.gamma));
    extra.insert("gamma_admissible".into(), admissible.into());
    extra.insert("gamma_classes".into(), classes.into());
    extra.insert("gamma_scan_range".into(), scan_range);
    extra.insert("gamma_scan_points".into(), dual.scan.len().into());
    extra.insert("gamma_evaluations".into(), dual.evaluations.into());
    extra.insert("riccati_certificate".into(), json!(certificate));
    extra.insert("decay_shift".into(), r.decay_shift.into());
    extra.insert(
        "cover".into(),
        json!({
            "structure": "F(q) - F(0) = D blockdiag(dW / rho, dW^T / rho) E, dW = W(q) - W(0)",
            "rho": cover.rho,
            "grid_max": cover.grid_max,
            "worst_q": cover.worst_q,
            "lipschitz": cover.lipschitz,
            "cover_radius": cover.cover_radius,
            "grid_points": cover.grid_points,
            "block_weight": o.block_weight,
        }),
    );
    extra.insert("weights".into(), json!({"Q": o.q_weight, "R": o.r_weight}));
    emit_gain(
        args,
        &GainTable {
            method: args.method.word(),
            design: name,
            region,
            n_tendons: rig.geometry.n_tendons(),
            l: r.l.as_ref(),
            p: r.p.as_ref(),
            decay_rate: r.decay_rate,
            decay_upper: None,
            certified: r.status == RiccatiObserverStatus::Certified,
            status,
            vertex_margins: &r.vertex_margins,
            grid: r.grid.as_ref(),
            tightness: &r.tightness,
        },
        extra,
    )
}

/// The stable kebab-case word of a gamma class.
fn gamma_class_word(c: &agon_synth::robust::GammaClass) -> &'static str {
    use agon_synth::robust::GammaClassKind as K;
    match c.kind() {
        K::Admissible => "admissible",
        K::ImaginaryAxis => "imaginary-axis",
        K::NotPositiveDefinite => "not-positive-definite",
        K::NotCertified => "not-certified",
        K::NoStabilizingSolution => "no-stabilizing-solution",
        K::Unresolved => "unresolved",
        _ => "unknown",
    }
}

/// What the elastic rig's observer methods (lmi, lqg-nominal, riccati) print: the gain,
/// its certificate and the checks, in the units of the unscaled model.
struct GainTable<'a> {
    method: &'static str,
    design: &'a str,
    region: &'a agon_synth::elastic::WorkspaceRegion,
    n_tendons: usize,
    l: Option<&'a nalgebra::DMatrix<f64>>,
    p: Option<&'a nalgebra::DMatrix<f64>>,
    decay_rate: Option<f64>,
    decay_upper: Option<f64>,
    certified: bool,
    status: &'a str,
    vertex_margins: &'a [f64],
    grid: Option<&'a agon_synth::elastic::GridCheck>,
    tightness: &'a agon_synth::elastic::Tightness,
}

/// Prints `t` (Markdown, CSV: the rows of `L`; JSON: the keys of the README's `agon
/// observer` row, then the method's own `extra` keys).
fn emit_gain(
    args: &ObserverArgs,
    t: &GainTable<'_>,
    extra: serde_json::Map<String, serde_json::Value>,
) -> anyhow::Result<Outcome> {
    let n = t.n_tendons;
    let mut state_order: Vec<String> = ["x", "y", "xd", "yd"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    state_order.extend((1..=n).map(|i| format!("v{i}")));
    state_order.extend((1..=n).map(|i| format!("z{i}")));
    let mut output_order: Vec<String> = vec!["x".into(), "y".into()];
    output_order.extend((1..=n).map(|i| format!("z{i}")));
    let rows_of = |m: &nalgebra::DMatrix<f64>| -> Vec<Vec<f64>> {
        (0..m.nrows())
            .map(|i| m.row(i).iter().copied().collect())
            .collect()
    };
    let grid = t.grid;
    let mut value = json!({
        "method": t.method,
        "design": t.design,
        "region": t.region.name(),
        "state_order": state_order,
        "output_order": output_order,
        "L": t.l.map(rows_of),
        "P": t.p.map(rows_of),
        "decay_rate": t.decay_rate,
        "decay_rate_upper": t.decay_upper,
        "certified": t.certified,
        "solver_status": t.status,
        "vertices": t.vertex_margins.len(),
        "min_vertex_margin": t.vertex_margins.iter().copied().fold(f64::INFINITY, f64::min),
        "check_grid_points": grid.map(|g| g.points),
        "worst_certificate_eigenvalue": grid.and_then(|g| g.max_certificate_eigenvalue),
        "worst_certificate_eigenvalue_at": grid.and_then(|g| g.max_certificate_eigenvalue_at),
        "max_frozen_real_part": grid.map(|g| g.max_real_part),
        "max_frozen_real_part_at": grid.map(|g| g.max_real_part_at),
        "polytope_spans_rad": t.tightness.spans,
        "polytope_bulges": t.tightness.bulges,
    });
    if let Some(map) = value.as_object_mut() {
        map.extend(extra);
    }
    let mut columns: Vec<&str> = vec!["state"];
    columns.extend(output_order.iter().map(String::as_str));
    let rows: Vec<Vec<String>> = t.l.map_or_else(Vec::new, |l| {
        (0..l.nrows())
            .map(|i| {
                let mut r = vec![state_order[i].clone()];
                r.extend(l.row(i).iter().map(|&v| num(v)));
                r
            })
            .collect()
    });
    let region = t.region.name();
    let verdict = match (t.certified, t.decay_rate) {
        (true, Some(a)) => format!("certified over {region} with decay rate {} 1/s", num(a)),
        _ => format!(
            "no quadratic certificate over {region} (solver: {})",
            t.status
        ),
    };
    let format = args.table_format();
    emit(
        &format!(
            "Observer gain L ({}, {}): {verdict}; xhat' = F(q) xhat + L (y - H xhat) + G T (docs/models.md 4.6)",
            t.method, t.design
        ),
        &columns,
        &rows,
        &value,
        format,
    )?;
    Ok(Outcome::Ok)
}

#[cfg(test)]
mod tests {
    use super::parse_pole;

    #[test]
    fn poles_parse() {
        assert_eq!(parse_pole("-20").unwrap(), (-20.0, 0.0));
        assert_eq!(parse_pole("-3+4i").unwrap(), (-3.0, 4.0));
        assert_eq!(parse_pole("-3-4j").unwrap(), (-3.0, -4.0));
        assert_eq!(parse_pole("-1e-3+2e-3i").unwrap(), (-1e-3, 2e-3));
        assert!(parse_pole("x").is_err());
    }
}
