//! `agon plant eval`: a model's terms at one state.

use anyhow::Context;
use clap::Args;
use nalgebra::{DMatrix, DVector};
use serde_json::json;

use super::{out, parse_list};
use crate::Outcome;

/// Arguments of `agon plant eval`.
#[derive(Debug, Args)]
pub struct EvalArgs {
    /// A preset (thesis-rig, thesis-rig-elastic, ta81-arm, planar-2link), a URDF file or a design file.
    #[arg(long)]
    model: String,
    /// Tip link and locked joints of a .urdf model.
    #[command(flatten)]
    urdf: super::UrdfArgs,
    /// Configuration q, comma-separated.
    #[arg(long, allow_hyphen_values = true)]
    q: String,
    /// Velocity qd, comma-separated (default: zeros).
    #[arg(long, allow_hyphen_values = true)]
    qd: Option<String>,
    /// Print JSON (keys M, C, g, Mdot, h, J, row-major nested arrays).
    #[arg(long)]
    json: bool,
}

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

fn fmt_mat(name: &str, m: &DMatrix<f64>) -> String {
    let mut s = format!("{name} =\n");
    for r in rows(m) {
        let cells: Vec<String> = r.iter().map(|v| format!("{v:>14.6e}")).collect();
        s.push_str(&format!("  [{}]\n", cells.join(" ")));
    }
    s
}

fn fmt_vec(name: &str, v: &DVector<f64>) -> String {
    let cells: Vec<String> = v.iter().map(|x| format!("{x:.6e}")).collect();
    format!("{name} = [{}]\n", cells.join(", "))
}

/// Runs the command.
pub fn run(args: &EvalArgs) -> anyhow::Result<Outcome> {
    let model = agon_design::load_model_with(&args.model, &args.urdf.options()?)?;
    super::print_warnings(&model.warnings);
    let q = parse_list("--q", &args.q)?;
    let nq = model.system.nq();
    let qd = match &args.qd {
        Some(s) => parse_list("--qd", s)?,
        None => vec![0.0; nq],
    };
    let ctx = || format!("model {}", model.name);
    let terms = model.system.eval(&q, &qd).with_context(ctx)?;
    let ny = model.output.ny();
    let mut h = DVector::zeros(ny);
    let mut j = DMatrix::zeros(ny, nq);
    let mut jdqd = DVector::zeros(ny);
    model.output.output(&q, &mut h).with_context(ctx)?;
    model.output.jacobian(&q, &mut j).with_context(ctx)?;
    model
        .output
        .jacobian_dot_qd(&q, &qd, &mut jdqd)
        .with_context(ctx)?;
    let terms_list: [(&str, &[f64]); 7] = [
        ("M", terms.m.as_slice()),
        ("C", terms.c.as_slice()),
        ("g", terms.g.as_slice()),
        ("Mdot", terms.mdot.as_slice()),
        ("h", h.as_slice()),
        ("J", j.as_slice()),
        ("Jdot qd", jdqd.as_slice()),
    ];
    if let Some((name, _)) = terms_list
        .iter()
        .find(|(_, v)| v.iter().any(|x| !x.is_finite()))
    {
        anyhow::bail!(
            "--q/--qd: model {}: {name} overflows at this state (not finite); expected a state whose terms are representable in f64",
            model.name
        );
    }
    if args.json {
        let v = json!({
            "model": model.name,
            "nq": nq,
            "q": q,
            "qd": qd,
            "M": rows(&terms.m),
            "C": rows(&terms.c),
            "g": terms.g.as_slice(),
            "Mdot": rows(&terms.mdot),
            "h": h.as_slice(),
            "J": rows(&j),
            "Jdot_qd": jdqd.as_slice(),
        });
        out(&format!("{}\n", serde_json::to_string_pretty(&v)?))?;
    } else {
        let mut s = format!("model {} (nq = {nq})\n", model.name);
        s.push_str(&fmt_vec("q", &DVector::from_column_slice(&q)));
        s.push_str(&fmt_vec("qd", &DVector::from_column_slice(&qd)));
        s.push_str(&fmt_mat("M", &terms.m));
        s.push_str(&fmt_mat("C", &terms.c));
        s.push_str(&fmt_vec("g", &terms.g));
        s.push_str(&fmt_mat("Mdot", &terms.mdot));
        s.push_str(&fmt_vec("h", &h));
        s.push_str(&fmt_mat("J", &j));
        s.push_str(&fmt_vec("Jdot qd", &jdqd));
        out(&s)?;
    }
    Ok(Outcome::Ok)
}
