//! `agon gains pd`: PD gains from (wn, zeta) and their M(q0) scaling [Y97 (3.17)].

use clap::{Args, Subcommand};
use serde_json::json;

use super::{emit, num, parse_list, TableFormat};
use crate::Outcome;

/// `agon gains ...`.
#[derive(Debug, Subcommand)]
pub enum GainsCommand {
    /// kp = wn^2, kv = 2 zeta wn, and K = M(q0) k for PD+ [Y97 (3.17)].
    Pd(PdArgs),
}

/// Arguments of `agon gains pd`.
#[derive(Debug, Args)]
pub struct PdArgs {
    /// Natural frequency of the error dynamics (rad/s).
    #[arg(long)]
    wn: f64,
    /// Damping ratio.
    #[arg(long)]
    zeta: f64,
    /// Also print K = M(q0) k at this configuration (comma-separated).
    #[arg(long, allow_hyphen_values = true)]
    mass_matrix_at: Option<String>,
    /// The model for M(q0): a preset, URDF or design file (default thesis-rig).
    #[arg(long, default_value = "thesis-rig")]
    model: String,
    /// Tip link and locked joints of a .urdf model.
    #[command(flatten)]
    urdf: super::UrdfArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = TableFormat::Markdown)]
    format: TableFormat,
    /// Shorthand for --format json (not together with --format).
    #[arg(long, conflicts_with = "format")]
    json: bool,
}

/// Runs the command.
pub fn run(cmd: &GainsCommand) -> anyhow::Result<Outcome> {
    let GainsCommand::Pd(args) = cmd;
    let g = agon_synth::pd_gains(args.wn, args.zeta)
        .map_err(|e| anyhow::anyhow!("--wn/--zeta: {e}"))?;
    let mut rows: Vec<(String, String, String)> = vec![
        ("wn".into(), num(g.wn), "rad/s".into()),
        ("zeta".into(), num(g.zeta), "".into()),
        ("kp".into(), num(g.kp), "1/s^2".into()),
        ("kv".into(), num(g.kv), "1/s".into()),
    ];
    let mut value = json!({ "wn": g.wn, "zeta": g.zeta, "kp": g.kp, "kv": g.kv });
    if let Some(q) = &args.mass_matrix_at {
        let q0 = parse_list("--mass-matrix-at", q)?;
        let model = agon_design::load_model_with(&args.model, &args.urdf.options()?)?;
        super::print_warnings(&model.warnings);
        let m = agon_synth::mass_matrix_at(model.system.as_ref(), &q0)
            .map_err(|e| anyhow::anyhow!("--mass-matrix-at: model {}: {e}", model.name))?;
        let k = agon_synth::scale_gains(&g, &m);
        let to_rows = |x: &nalgebra::DMatrix<f64>| {
            agon_synth::dense::to_rows(agon_synth::dense::to_faer(x).as_ref())
        };
        for (name, mat) in [
            ("M(q0)", &m),
            ("Kp = M(q0) kp", &k.kp),
            ("Kv = M(q0) kv", &k.kv),
        ] {
            for (i, r) in to_rows(mat).iter().enumerate() {
                let cells: Vec<String> = r.iter().map(|&v| num(v)).collect();
                rows.push((format!("{name} row {}", i + 1), cells.join(" "), "".into()));
            }
        }
        value["model"] = json!(model.name);
        value["q0"] = json!(q0);
        value["M_q0"] = json!(to_rows(&m));
        value["Kp"] = json!(to_rows(&k.kp));
        value["Kv"] = json!(to_rows(&k.kv));
    }
    let format = if args.json {
        TableFormat::Json
    } else {
        args.format
    };
    emit(
        "PD gains [Y97 (3.3), (3.17)]",
        &["quantity", "value", "unit"],
        &rows
            .iter()
            .map(|(a, b, c)| vec![a.clone(), b.clone(), c.clone()])
            .collect::<Vec<_>>(),
        &value,
        format,
    )?;
    Ok(Outcome::Ok)
}
