//! `agon care | dare | lqr | dlqr | lqe | dlqe | place --input problem.json`: the
//! linear synthesis solvers on users' own matrices.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context;
use clap::Args;
use faer::Mat;
use serde::Deserialize;
use serde_json::{json, Value};

use super::out;
use crate::Outcome;

/// Which solver.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Solver {
    /// Continuous-time algebraic Riccati equation.
    Care,
    /// Discrete-time algebraic Riccati equation.
    Dare,
    /// Continuous-time LQR.
    Lqr,
    /// Discrete-time LQR.
    Dlqr,
    /// Continuous-time Kalman-Bucy estimator.
    Lqe,
    /// Discrete-time Kalman predictor.
    Dlqe,
    /// Pole placement.
    Place,
}

/// Arguments shared by the linear solvers.
#[derive(Debug, Args)]
pub struct LinearArgs {
    /// Problem file: JSON with keys A, B, Q, R, optional S, G, E, C, N, poles (row-major nested arrays).
    #[arg(long)]
    input: PathBuf,
    /// Print JSON (keys X or K, K, closed_loop_poles as [re, im] pairs, residual, status).
    #[arg(long)]
    json: bool,
    /// Solve the same problem N times and report `timing` (median_s, min_s per solve).
    #[arg(long)]
    repeat: Option<usize>,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum Pole {
    Real(f64),
    Complex([f64; 2]),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
struct Problem {
    A: Vec<Vec<f64>>,
    B: Option<Vec<Vec<f64>>>,
    C: Option<Vec<Vec<f64>>>,
    Q: Option<Vec<Vec<f64>>>,
    R: Option<Vec<Vec<f64>>>,
    S: Option<Vec<Vec<f64>>>,
    N: Option<Vec<Vec<f64>>>,
    G: Option<Vec<Vec<f64>>>,
    E: Option<Vec<Vec<f64>>>,
    poles: Option<Vec<Pole>>,
}

struct Matrices {
    a: Mat<f64>,
    b: Option<Mat<f64>>,
    c: Option<Mat<f64>>,
    q: Option<Mat<f64>>,
    r: Option<Mat<f64>>,
    s: Option<Mat<f64>>,
    g: Option<Mat<f64>>,
    e: Option<Mat<f64>>,
    poles: Vec<(f64, f64)>,
}

fn mat(file: &str, key: &str, m: &Option<Vec<Vec<f64>>>) -> anyhow::Result<Option<Mat<f64>>> {
    m.as_ref()
        .map(|rows| agon_synth::dense::from_rows(key, rows))
        .transpose()
        .map_err(|e| anyhow::anyhow!("{file}: {e}"))
}

fn need<'a>(
    file: &str,
    key: &str,
    what: &str,
    m: &'a Option<Mat<f64>>,
) -> anyhow::Result<&'a Mat<f64>> {
    m.as_ref().ok_or_else(|| {
        anyhow::anyhow!(
            "{file}: key \"{key}\" missing: expected {what} as a row-major nested array"
        )
    })
}

fn forbid(file: &str, solver: &str, keys: &[(&str, bool)]) -> anyhow::Result<()> {
    for (k, present) in keys {
        if *present {
            anyhow::bail!("{file}: key \"{k}\" is not used by {solver}: remove it");
        }
    }
    Ok(())
}

fn poles_json(p: &[(f64, f64)]) -> Value {
    json!(p.iter().map(|&(re, im)| [re, im]).collect::<Vec<_>>())
}

fn rows(m: &Mat<f64>) -> Value {
    json!(agon_synth::dense::to_rows(m.as_ref()))
}

fn status_text(s: &agon_synth::riccati::RiccatiStatus) -> String {
    use agon_synth::riccati::RiccatiStatus as S;
    match s {
        S::Ok => "ok".into(),
        S::NoStabilizingSolution { reason, min_abs_real_part_hamiltonian_eig } => format!(
            "no stabilizing solution: {reason} (min |Re lambda| of the Hamiltonian {min_abs_real_part_hamiltonian_eig:e})"
        ),
        S::NotStabilizable { mode, .. } => format!(
            "not stabilizable: uncontrollable mode {} {:+}i",
            mode.0, mode.1
        ),
        S::NotDetectable { mode, .. } => format!(
            "not detectable: unobservable mode {} {:+}i on the stability boundary",
            mode.0, mode.1
        ),
        S::IterationLimit { residual } => format!("iteration limit (residual {residual:e})"),
        other => format!("{other:?}"),
    }
}

/// One solve: the JSON result and whether its status is ok.
fn solve_once(solver: Solver, m: &Matrices, file: &str) -> anyhow::Result<(Value, bool)> {
    use agon_synth::riccati::{care, care_g, dare, dare_g, RiccatiOptions, RiccatiStatus};
    let a = m.a.as_ref();
    let opts = RiccatiOptions {
        s: m.s.as_ref().map(|s| s.as_ref()),
        ..RiccatiOptions::default()
    };
    let riccati_json = |sol: &agon_synth::riccati::RiccatiSolution| {
        json!({
            "X": rows(&sol.x),
            "K": rows(&sol.k),
            "closed_loop_poles": poles_json(&sol.closed_loop_poles),
            "residual": sol.residual,
            "status": status_text(&sol.status),
            "symmetry_error": sol.symmetry_error,
            "spectral_abscissa": sol.spectral_abscissa,
            "condition_estimate": sol.condition_estimate,
            "iterations": sol.iterations,
            "refinement_steps": sol.refinement_steps,
        })
    };
    let ctx = || file.to_string();
    match solver {
        Solver::Care | Solver::Dare => {
            forbid(
                file,
                "care/dare",
                &[
                    ("E", m.e.is_some()),
                    ("C", m.c.is_some()),
                    ("poles", !m.poles.is_empty()),
                ],
            )?;
            let q = need(file, "Q", "the state weight Q (n x n)", &m.q)?.as_ref();
            let sol = if let Some(g) = &m.g {
                forbid(
                    file,
                    "the G form",
                    &[
                        ("B", m.b.is_some()),
                        ("R", m.r.is_some()),
                        ("S", m.s.is_some()),
                    ],
                )?;
                if solver == Solver::Care {
                    care_g(a, g.as_ref(), q, &opts)
                } else {
                    dare_g(a, g.as_ref(), q, &opts)
                }
            } else {
                let b = need(file, "B", "the input matrix B (n x m), or G", &m.b)?.as_ref();
                let r = need(file, "R", "the input weight R (m x m)", &m.r)?.as_ref();
                if solver == Solver::Care {
                    care(a, b, q, r, &opts)
                } else {
                    dare(a, b, q, r, &opts)
                }
            }
            .with_context(ctx)?;
            Ok((riccati_json(&sol), sol.status == RiccatiStatus::Ok))
        }
        Solver::Lqr | Solver::Dlqr => {
            forbid(
                file,
                "lqr",
                &[
                    ("E", m.e.is_some()),
                    ("G", m.g.is_some()),
                    ("C", m.c.is_some()),
                ],
            )?;
            let b = need(file, "B", "the input matrix B (n x m)", &m.b)?.as_ref();
            let q = need(file, "Q", "the state weight Q (n x n)", &m.q)?.as_ref();
            let r = need(file, "R", "the input weight R (m x m)", &m.r)?.as_ref();
            let s = m.s.as_ref().map(|s| s.as_ref());
            let sol = if solver == Solver::Lqr {
                agon_synth::lqr(a, b, q, r, s)
            } else {
                agon_synth::dlqr(a, b, q, r, s)
            }
            .with_context(ctx)?;
            let v = json!({
                "K": rows(&sol.k),
                "X": rows(&sol.x),
                "closed_loop_poles": poles_json(&sol.poles),
                "residual": sol.residual,
                "status": status_text(&sol.status),
            });
            Ok((v, sol.status == RiccatiStatus::Ok))
        }
        Solver::Lqe | Solver::Dlqe => {
            forbid(
                file,
                "lqe",
                &[
                    ("B", m.b.is_some()),
                    ("S", m.s.is_some()),
                    ("poles", !m.poles.is_empty()),
                ],
            )?;
            let c = need(file, "C", "the measurement matrix C (p x n)", &m.c)?.as_ref();
            let q = need(file, "Q", "the process noise covariance Q", &m.q)?.as_ref();
            let r = need(
                file,
                "R",
                "the measurement noise covariance R (p x p)",
                &m.r,
            )?
            .as_ref();
            if m.g.is_some() && m.e.is_some() {
                anyhow::bail!("{file}: give the noise input matrix as \"G\" or \"E\", not both");
            }
            let eye = Mat::<f64>::identity(a.nrows(), a.nrows());
            let g = m.g.as_ref().or(m.e.as_ref()).unwrap_or(&eye).as_ref();
            let nn = m.s.as_ref().map(|s| s.as_ref());
            let sol = if solver == Solver::Lqe {
                agon_synth::lqe(a, g, c, q, r, nn)
            } else {
                agon_synth::dlqe(a, g, c, q, r, nn)
            }
            .with_context(ctx)?;
            let v = json!({
                "L": rows(&sol.l),
                "K": rows(&sol.l),
                "X": rows(&sol.p),
                "P": rows(&sol.p),
                "closed_loop_poles": poles_json(&sol.poles),
                "residual": sol.residual,
                "status": status_text(&sol.status),
            });
            Ok((v, sol.status == RiccatiStatus::Ok))
        }
        Solver::Place => {
            let b = need(file, "B", "the input matrix B (n x m)", &m.b)?.as_ref();
            if m.poles.is_empty() {
                anyhow::bail!(
                    "{file}: key \"poles\" missing: expected n poles, numbers or [re, im] pairs"
                );
            }
            let sol = agon_synth::place::place(a, b, &m.poles).with_context(ctx)?;
            let ok = sol.status == agon_synth::PlaceStatus::Placed;
            let v = json!({
                "K": rows(&sol.k),
                "closed_loop_poles": poles_json(&sol.achieved_poles),
                "pole_error": sol.max_pole_error,
                "method": sol.method,
                "status": if ok { "ok".to_string() } else { format!("{:?}", sol.status) },
            });
            Ok((v, ok))
        }
    }
}

fn load(args: &LinearArgs) -> anyhow::Result<(Matrices, String)> {
    let input = super::input::JsonFile::read(&args.input)?;
    let file = input.name.clone();
    let p: Problem = input.parse()?;
    let poles = p
        .poles
        .unwrap_or_default()
        .into_iter()
        .map(|x| match x {
            Pole::Real(re) => (re, 0.0),
            Pole::Complex([re, im]) => (re, im),
        })
        .collect();
    let m = Matrices {
        a: agon_synth::dense::from_rows("A", &p.A).map_err(|e| anyhow::anyhow!("{file}: {e}"))?,
        b: mat(&file, "B", &p.B)?,
        c: mat(&file, "C", &p.C)?,
        q: mat(&file, "Q", &p.Q)?,
        r: mat(&file, "R", &p.R)?,
        s: match (mat(&file, "S", &p.S)?, mat(&file, "N", &p.N)?) {
            (Some(_), Some(_)) => {
                anyhow::bail!("{file}: give the cross term as \"S\" or \"N\", not both")
            }
            (s, n) => s.or(n),
        },
        g: mat(&file, "G", &p.G)?,
        e: mat(&file, "E", &p.E)?,
        poles,
    };
    Ok((m, file))
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Runs one solver command. Exit 1 when there is no solution (the status says why).
pub fn run(solver: Solver, args: &LinearArgs) -> anyhow::Result<Outcome> {
    let (m, file) = load(args)?;
    let (mut value, ok) = solve_once(solver, &m, &file)?;
    if let Some(n) = args.repeat {
        if n == 0 {
            anyhow::bail!("--repeat: expected a count >= 1, got 0");
        }
        let mut times = Vec::with_capacity(n);
        for _ in 0..n {
            let t0 = Instant::now();
            let r = solve_once(solver, &m, &file)?;
            times.push(t0.elapsed().as_secs_f64());
            std::hint::black_box(r);
        }
        let min = times.iter().copied().fold(f64::INFINITY, f64::min);
        value["timing"] = json!({ "median_s": median(&mut times), "min_s": min, "repeat": n });
    }
    if args.json {
        out(&format!("{}\n", serde_json::to_string_pretty(&value)?))?;
    } else {
        out(&text_report(&value))?;
    }
    Ok(if ok {
        Outcome::Ok
    } else {
        Outcome::PropertyFails
    })
}

fn text_report(v: &Value) -> String {
    let mut s = String::new();
    if let Some(obj) = v.as_object() {
        for (k, x) in obj {
            match x {
                Value::Array(rows) if rows.iter().all(Value::is_array) && !rows.is_empty() => {
                    s.push_str(&format!("{k} =\n"));
                    for r in rows {
                        let cells: Vec<String> = r
                            .as_array()
                            .map(|c| {
                                c.iter()
                                    .map(|x| match x.as_f64() {
                                        Some(f) => format!("{f:>14.6e}"),
                                        None => format!("{x:>14}"),
                                    })
                                    .collect()
                            })
                            .unwrap_or_default();
                        s.push_str(&format!("  [{}]\n", cells.join(" ")));
                    }
                }
                other => s.push_str(&format!("{k} = {other}\n")),
            }
        }
    }
    s
}
