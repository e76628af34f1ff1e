//! `agon observer --method decentralized`: per-motor disturbance-observer gains.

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
}

/// Arguments of `agon observer`.
#[derive(Debug, Args)]
pub struct ObserverArgs {
    /// Design method.
    #[arg(long, value_enum)]
    method: Method,
    /// Design file giving the pulley radius r and rotor inertia J (default: the thesis rig).
    #[arg(long)]
    design: Option<PathBuf>,
    /// Observer poles, comma-separated: real numbers or complex pairs written a+bi,a-bi.
    #[arg(long, allow_hyphen_values = true)]
    poles: String,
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
    let design = super::read_design(args.design.as_deref())?;
    let params = match &design.setup.plant {
        agon_plant::PlantModel::TendonStiff(p) => p.params,
        agon_plant::PlantModel::TendonElastic(p) => p.params,
        _ => anyhow::bail!(
            "{}: plant: the decentralized observer needs a tendon rig (kind = \"tendon-stiff\" or \"tendon-elastic\")",
            design.source
        ),
    };
    let poles: Vec<(f64, f64)> = args
        .poles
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
