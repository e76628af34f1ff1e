//! `agon observer`: observer gain tables. `--method decentralized`: per-motor
//! disturbance-observer gains; `lmi`: one constant gain for the elastic rig with a
//! quadratic certificate over the workspace region; `lqg-nominal`: the thesis's LQG gain
//! at `q = 0` with its stability checked over the same region.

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

/// Arguments of `agon observer`.
#[derive(Debug, Args)]
pub struct ObserverArgs {
    /// Design method.
    #[arg(long, value_enum, default_value = "lmi")]
    method: Method,
    /// Design file (default: the thesis rig, with elastic tendons for lmi and
    /// lqg-nominal).
    #[arg(long)]
    design: Option<PathBuf>,
    /// Observer poles for --method decentralized, comma-separated: real numbers or
    /// complex pairs written a+bi,a-bi.
    #[arg(long, allow_hyphen_values = true)]
    poles: Option<String>,
    /// Required decay rate alpha (1/s) for lmi (default: the largest one certified).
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
        "method": "decentralized",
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
    let format = if args.json {
        TableFormat::Json
    } else {
        args.format
    };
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

/// `--method lmi` and `--method lqg-nominal` on the elastic rig.
fn robust(args: &ObserverArgs) -> anyhow::Result<Outcome> {
    use agon_synth::elastic::{
        check_fixed_gain, design_lmi_observer, ElasticLpv, ObserverDesign, RobustObserverOptions,
        WorkspaceRegion,
    };
    let (name, rig) = match args.design.as_deref() {
        None => (
            "thesis rig, elastic tendons".to_string(),
            agon_plant::ElasticTendonPositioner::thesis_rig(),
        ),
        Some(path) => {
            let design = agon_design::Design::from_file(path)?;
            match &design.setup.plant {
                agon_plant::PlantModel::TendonElastic(p) => (design.name.clone(), p.clone()),
                _ => anyhow::bail!(
                    "{}: plant: --method lmi and lqg-nominal need an elastic tendon rig (kind = \"tendon-elastic\")",
                    design.source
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
    let lpv = ElasticLpv::new(&rig);
    let mut o = RobustObserverOptions::new(region.clone());
    o.decay = args.decay;
    o.points = match args.lmi_points {
        Points::GridThenVertices => agon_synth::elastic::LmiPoints::GridThenVertices(5),
        Points::Vertices => agon_synth::elastic::LmiPoints::Vertices,
        Points::Grid => agon_synth::elastic::LmiPoints::Grid(5),
    };
    let (method, obs) = match args.method {
        Method::Lmi => (
            "lmi",
            design_lmi_observer(&lpv, &o).map_err(|e| anyhow::anyhow!("--region-radius: {e}"))?,
        ),
        _ => {
            let nominal = agon_synth::ElasticObserver::design(
                &rig,
                &ObserverDesign::thesis(lpv.n_tendons()),
                &vec![0.0; lpv.nx()],
            )?;
            (
                "lqg-nominal",
                check_fixed_gain(&lpv, nominal.gain(), &o)
                    .map_err(|e| anyhow::anyhow!("--region-radius: {e}"))?,
            )
        }
    };
    let n = lpv.n_tendons();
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
    let value = json!({
        "method": method,
        "design": name,
        "region": region.name(),
        "state_order": state_order,
        "output_order": output_order,
        "L": rows_of(&obs.l),
        "P": obs.p.as_ref().map(rows_of),
        "decay_rate": obs.decay_rate,
        "lmi_decay_rate": obs.lmi_decay_rate,
        "grid_decay_rate": obs.grid_decay_rate,
        "decay_rate_upper_status": obs.decay_upper_status.map(|s| s.as_str()),
        "region_decay_rate_upper": obs.region_decay_upper.map(|u| u.0),
        "region_decay_rate_upper_status": obs.region_decay_upper.map(|u| u.1.as_str()),
        "lmi_points": match obs.points {
            agon_synth::elastic::LmiPoints::Grid(_) => "grid",
            _ => "vertices",
        },
        "decay_rate_upper": obs.decay_upper,
        "certified": obs.certified,
        "solver_status": obs.status.as_str(),
        "lmi_solves": obs.solves,
        "vertices": obs.vertex_margins.len(),
        "min_vertex_margin": obs.vertex_margins.iter().copied().fold(f64::INFINITY, f64::min),
        "check_grid_points": obs.grid.points,
        "worst_certificate_eigenvalue": obs.grid.max_certificate_eigenvalue,
        "worst_certificate_eigenvalue_at": obs.grid.max_certificate_eigenvalue_at,
        "max_frozen_real_part": obs.grid.max_real_part,
        "max_frozen_real_part_at": obs.grid.max_real_part_at,
        "polytope_spans_rad": obs.tightness.spans,
        "polytope_bulges": obs.tightness.bulges,
    });
    let mut columns: Vec<&str> = vec!["state"];
    columns.extend(output_order.iter().map(String::as_str));
    let rows: Vec<Vec<String>> = (0..obs.l.nrows())
        .map(|i| {
            let mut r = vec![state_order[i].clone()];
            r.extend(obs.l.row(i).iter().map(|&v| num(v)));
            r
        })
        .collect();
    let verdict = match (obs.certified, obs.decay_rate) {
        (true, Some(a)) => format!(
            "certified over {} with decay rate {} 1/s",
            region.name(),
            num(a)
        ),
        _ => format!(
            "no quadratic certificate over {} (solver: {})",
            region.name(),
            obs.status.as_str()
        ),
    };
    let format = if args.json {
        TableFormat::Json
    } else {
        args.format
    };
    emit(
        &format!("Observer gain L ({method}, {name}): {verdict}; xhat' = F(q) xhat + L (y - H xhat) + G T (docs/models.md 4.6)"),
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
