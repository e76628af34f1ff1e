//! `agon care | dare | lqr | dlqr | lqe | dlqe | place --input problem.json`: the
//! linear synthesis solvers on users' own matrices.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use faer::Mat;
use serde_json::{json, Value};

use super::input::JsonFile;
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
    /// Print JSON (keys X or K, K, closed_loop_poles as [re, im] pairs, residual, status, status_detail, ...; see the README).
    #[arg(long)]
    json: bool,
    /// Solve the same problem N times and report `timing` (median_s, min_s per solve).
    #[arg(long)]
    repeat: Option<usize>,
}

/// The keys a problem file may have.
const KEYS: [&str; 10] = ["A", "B", "C", "Q", "R", "S", "N", "G", "E", "poles"];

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
    /// The user's name of the cross term, "S" or "N".
    cross_key: &'static str,
}

/// `FILE:LINE: label: message`, the line being that of `key`.
fn error_at(
    input: &JsonFile,
    key: &str,
    label: &str,
    message: impl std::fmt::Display,
) -> anyhow::Error {
    match input.key_line(key) {
        Some(line) => anyhow::anyhow!("{}:{line}: {label}: {message}", input.name),
        None => anyhow::anyhow!("{}: {label}: {message}", input.name),
    }
}

/// A matrix key: a non-empty list of equally long rows of finite numbers.
fn matrix(input: &JsonFile, key: &str, v: &Value) -> anyhow::Result<Mat<f64>> {
    let expected =
        "expected a matrix as a row-major nested array of numbers, e.g. [[1, 0], [0, 1]]";
    let Some(rows) = v.as_array() else {
        return Err(input.error(key, format!("{expected}, got {}", kind(v))));
    };
    if rows.is_empty() {
        return Err(input.error(key, format!("{expected}, got an empty array")));
    }
    let mut out: Vec<Vec<f64>> = Vec::with_capacity(rows.len());
    for (i, row) in rows.iter().enumerate() {
        let Some(cells) = row.as_array() else {
            return Err(error_at(
                input,
                key,
                &format!("{key}[{i}]"),
                format!("{expected}: row {i} is {}, not an array", kind(row)),
            ));
        };
        let mut r = Vec::with_capacity(cells.len());
        for (j, x) in cells.iter().enumerate() {
            match x.as_f64() {
                Some(f) => r.push(f),
                None => {
                    return Err(error_at(
                        input,
                        key,
                        &format!("{key}[{i}][{j}]"),
                        format!("expected a number, got {}", kind(x)),
                    ))
                }
            }
        }
        out.push(r);
    }
    agon_synth::dense::from_rows(key, &out).map_err(|e| synth_error(input, key, &e))
}

/// What a JSON value is, for messages.
fn kind(v: &Value) -> String {
    match v {
        Value::Null => "null".into(),
        Value::Bool(b) => format!("{b}"),
        Value::Number(n) => format!("the number {n}"),
        Value::String(t) => format!("the string {t:?}"),
        Value::Array(a) => format!("an array of {}", a.len()),
        Value::Object(_) => "an object".into(),
    }
}

/// A library error, placed at the line of the key it names (its first word, e.g. `Q`
/// of "Q: must be ..."), or at `fallback`'s line.
fn synth_error(input: &JsonFile, fallback: &str, e: &agon_synth::SynthError) -> anyhow::Error {
    let msg = e.to_string();
    let word: String = msg
        .chars()
        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
        .collect();
    let key = if KEYS.contains(&word.as_str()) && input.key_line(&word).is_some() {
        word
    } else {
        fallback.to_string()
    };
    match input.key_line(&key) {
        Some(line) => anyhow::anyhow!("{}:{line}: {msg}", input.name),
        None => anyhow::anyhow!("{}: {msg}", input.name),
    }
}

/// The poles: numbers (real poles) or `[re, im]` pairs.
fn poles(input: &JsonFile, v: &Value) -> anyhow::Result<Vec<(f64, f64)>> {
    let Some(list) = v.as_array() else {
        return Err(input.error(
            "poles",
            format!(
                "expected a list of poles, numbers or [re, im] pairs, got {}",
                kind(v)
            ),
        ));
    };
    let mut out = Vec::with_capacity(list.len());
    for (i, p) in list.iter().enumerate() {
        let pair = p
            .as_array()
            .filter(|a| a.len() == 2)
            .and_then(|a| Some((a[0].as_f64()?, a[1].as_f64()?)));
        match (p.as_f64(), pair) {
            (Some(re), _) => out.push((re, 0.0)),
            (None, Some(z)) => out.push(z),
            _ => {
                return Err(error_at(
                    input,
                    "poles",
                    &format!("poles[{i}]"),
                    format!("expected a number or a [re, im] pair, got {}", kind(p)),
                ))
            }
        }
    }
    Ok(out)
}

fn need<'a>(
    input: &JsonFile,
    key: &str,
    what: &str,
    m: &'a Option<Mat<f64>>,
) -> anyhow::Result<&'a Mat<f64>> {
    m.as_ref().ok_or_else(|| {
        anyhow::anyhow!(
            "{}: key \"{key}\" missing: expected {what} as a row-major nested array",
            input.name
        )
    })
}

fn forbid(input: &JsonFile, solver: &str, keys: &[(&str, bool)]) -> anyhow::Result<()> {
    for (k, present) in keys {
        if *present {
            return Err(input.error(k, format!("not used by {solver}: remove it")));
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

/// A number for a message: plain when moderate, else in exponent form (never 300 digits).
fn num(x: f64) -> String {
    if x == 0.0 || (1e-4..1e6).contains(&x.abs()) {
        let t = format!("{x:.6}");
        let t = t.trim_end_matches('0').trim_end_matches('.');
        if t == "-0" {
            "0".into()
        } else {
            t.into()
        }
    } else {
        format!("{x:.6e}")
    }
}

/// The stable kebab-case word of a Riccati outcome and a sentence with its evidence.
fn riccati_status(s: &agon_synth::riccati::RiccatiStatus) -> (&'static str, String) {
    use agon_synth::riccati::RiccatiStatus as S;
    match s {
        S::Ok => ("ok", "stabilizing solution, residual below 1e-8".into()),
        S::NoStabilizingSolution {
            reason,
            min_abs_real_part_hamiltonian_eig,
        } => (
            "no-stabilizing-solution",
            format!(
                "{reason} (min |Re lambda| of the Hamiltonian, DARE: min ||lambda| - 1| of the \
                 symplectic pencil, {})",
                num(*min_abs_real_part_hamiltonian_eig)
            ),
        ),
        S::NotStabilizable { mode, .. } => (
            "not-stabilizable",
            format!(
                "uncontrollable mode {} {:+}i of A outside the stability region",
                num(mode.0),
                num(mode.1)
            ),
        ),
        S::NotDetectable { mode, .. } => (
            "not-detectable",
            format!(
                "unobservable mode {} {:+}i of (Q, A) on the stability boundary",
                num(mode.0),
                num(mode.1)
            ),
        ),
        S::IllConditioned {
            condition_estimate,
            residual,
        } => (
            "ill-conditioned",
            format!(
                "a stabilizing solution exists, but could not be computed in double precision \
                 to a stable closed loop with residual below 1e-8 (condition estimate {}, \
                 residual reached {})",
                num(*condition_estimate),
                num(*residual)
            ),
        ),
        S::IterationLimit { residual } => (
            "iteration-limit",
            format!("iteration limit, residual reached {}", num(*residual)),
        ),
        _ => ("failed", "unknown outcome".into()),
    }
}

/// The stable kebab-case word of a pole-placement outcome and a sentence with its evidence.
fn place_status(s: &agon_synth::PlaceStatus) -> (&'static str, String) {
    use agon_synth::PlaceStatus as P;
    match s {
        P::Placed => (
            "ok",
            format!(
                "every pole placed to its tolerance ({} relative, k-th root for a k-fold pole)",
                agon_synth::place::PLACE_TOL
            ),
        ),
        P::Inaccurate {
            max_pole_error,
            tolerance,
        } => (
            "inaccurate",
            format!(
                "a closed-loop pole misses its target by {} relative, tolerance {}",
                num(*max_pole_error),
                num(*tolerance)
            ),
        ),
        P::Uncontrollable {
            fixed_modes,
            controllable_dim,
        } => (
            "uncontrollable",
            format!(
                "(A, B) is not controllable: controllable subspace of dimension {controllable_dim}, \
                 fixed modes {}",
                fixed_modes
                    .iter()
                    .map(|m| format!("{} {:+}i", num(m.0), num(m.1)))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ),
        P::MultiplicityExceedsRank {
            pole,
            multiplicity,
            rank_b,
        } => (
            "multiplicity-exceeds-rank",
            format!(
                "pole {} {:+}i requested {multiplicity} times with rank B = {rank_b}, and no \
                 single-input reduction was found controllable",
                num(pole.0),
                num(pole.1)
            ),
        ),
        P::SingularEigenvectors {
            reciprocal_condition,
        } => (
            "singular-eigenvectors",
            format!(
                "the closed-loop eigenvector matrix is singular (reciprocal condition {})",
                num(*reciprocal_condition)
            ),
        ),
        _ => ("failed", "unknown outcome".into()),
    }
}

/// One solve: the JSON result and whether its status is ok.
fn solve_once(solver: Solver, m: &Matrices, input: &JsonFile) -> anyhow::Result<(Value, bool)> {
    use agon_synth::riccati::{care, care_g, dare, dare_g, RiccatiOptions, RiccatiStatus};
    let a = m.a.as_ref();
    let opts = RiccatiOptions {
        s: m.s.as_ref().map(|s| s.as_ref()),
        ..RiccatiOptions::default()
    };
    let riccati_json = |sol: &agon_synth::riccati::RiccatiSolution| {
        let (word, detail) = riccati_status(&sol.status);
        json!({
            "X": rows(&sol.x),
            "K": rows(&sol.k),
            "closed_loop_poles": poles_json(&sol.closed_loop_poles),
            "residual": sol.residual,
            "status": word,
            "status_detail": detail,
            "symmetry_error": sol.symmetry_error,
            "spectral_abscissa": sol.spectral_abscissa,
            "condition_estimate": sol.condition_estimate,
            "iterations": sol.iterations,
            "refinement_steps": sol.refinement_steps,
        })
    };
    let fail = |e: agon_synth::SynthError| synth_error(input, "A", &e);
    match solver {
        Solver::Care | Solver::Dare => {
            let name = if solver == Solver::Care {
                "care"
            } else {
                "dare"
            };
            forbid(
                input,
                name,
                &[
                    ("E", m.e.is_some()),
                    ("C", m.c.is_some()),
                    ("poles", !m.poles.is_empty()),
                ],
            )?;
            let q = need(input, "Q", "the state weight Q (n x n)", &m.q)?.as_ref();
            let sol = if let Some(g) = &m.g {
                forbid(
                    input,
                    "the G form",
                    &[
                        ("B", m.b.is_some()),
                        ("R", m.r.is_some()),
                        (m.cross_key, m.s.is_some()),
                    ],
                )?;
                if solver == Solver::Care {
                    care_g(a, g.as_ref(), q, &opts)
                } else {
                    dare_g(a, g.as_ref(), q, &opts)
                }
            } else {
                let b = need(input, "B", "the input matrix B (n x m), or G", &m.b)?.as_ref();
                let r = need(input, "R", "the input weight R (m x m)", &m.r)?.as_ref();
                if solver == Solver::Care {
                    care(a, b, q, r, &opts)
                } else {
                    dare(a, b, q, r, &opts)
                }
            }
            .map_err(fail)?;
            Ok((riccati_json(&sol), sol.status == RiccatiStatus::Ok))
        }
        Solver::Lqr | Solver::Dlqr => {
            let name = if solver == Solver::Lqr { "lqr" } else { "dlqr" };
            forbid(
                input,
                name,
                &[
                    ("E", m.e.is_some()),
                    ("G", m.g.is_some()),
                    ("C", m.c.is_some()),
                    ("poles", !m.poles.is_empty()),
                ],
            )?;
            let b = need(input, "B", "the input matrix B (n x m)", &m.b)?.as_ref();
            let q = need(input, "Q", "the state weight Q (n x n)", &m.q)?.as_ref();
            let r = need(input, "R", "the input weight R (m x m)", &m.r)?.as_ref();
            let s = m.s.as_ref().map(|s| s.as_ref());
            let sol = if solver == Solver::Lqr {
                agon_synth::lqr(a, b, q, r, s)
            } else {
                agon_synth::dlqr(a, b, q, r, s)
            }
            .map_err(|e| cross_named(input, m.cross_key, "S", &e))?;
            let (word, detail) = riccati_status(&sol.status);
            let v = json!({
                "K": rows(&sol.k),
                "X": rows(&sol.x),
                "closed_loop_poles": poles_json(&sol.poles),
                "residual": sol.residual,
                "status": word,
                "status_detail": detail,
            });
            Ok((v, sol.status == RiccatiStatus::Ok))
        }
        Solver::Lqe | Solver::Dlqe => {
            let name = if solver == Solver::Lqe { "lqe" } else { "dlqe" };
            forbid(
                input,
                name,
                &[
                    ("B", m.b.is_some()),
                    ("S", m.s.is_some() && m.cross_key == "S"),
                    ("poles", !m.poles.is_empty()),
                ],
            )?;
            let c = need(input, "C", "the measurement matrix C (p x n)", &m.c)?.as_ref();
            let q = need(input, "Q", "the process noise covariance Q", &m.q)?.as_ref();
            let r = need(
                input,
                "R",
                "the measurement noise covariance R (p x p)",
                &m.r,
            )?
            .as_ref();
            if m.g.is_some() && m.e.is_some() {
                return Err(input.error(
                    "E",
                    "give the noise input matrix as \"G\" or \"E\", not both",
                ));
            }
            let eye = Mat::<f64>::identity(a.nrows(), a.nrows());
            let g = m.g.as_ref().or(m.e.as_ref()).unwrap_or(&eye).as_ref();
            let nn = m.s.as_ref().map(|s| s.as_ref());
            let sol = if solver == Solver::Lqe {
                agon_synth::lqe(a, g, c, q, r, nn)
            } else {
                agon_synth::dlqe(a, g, c, q, r, nn)
            }
            .map_err(fail)?;
            let (word, detail) = riccati_status(&sol.status);
            let v = json!({
                "L": rows(&sol.l),
                "K": rows(&sol.l),
                "X": rows(&sol.p),
                "P": rows(&sol.p),
                "closed_loop_poles": poles_json(&sol.poles),
                "residual": sol.residual,
                "status": word,
                "status_detail": detail,
            });
            Ok((v, sol.status == RiccatiStatus::Ok))
        }
        Solver::Place => {
            forbid(
                input,
                "place",
                &[
                    ("C", m.c.is_some()),
                    ("Q", m.q.is_some()),
                    ("R", m.r.is_some()),
                    (m.cross_key, m.s.is_some()),
                    ("G", m.g.is_some()),
                    ("E", m.e.is_some()),
                ],
            )?;
            let b = need(input, "B", "the input matrix B (n x m)", &m.b)?.as_ref();
            if m.poles.is_empty() {
                anyhow::bail!(
                    "{}: key \"poles\" missing: expected n poles, numbers or [re, im] pairs",
                    input.name
                );
            }
            let sol = agon_synth::place::place(a, b, &m.poles)
                .map_err(|e| synth_error(input, "poles", &e))?;
            let ok = sol.status == agon_synth::PlaceStatus::Placed;
            let (word, detail) = place_status(&sol.status);
            let v = json!({
                "K": rows(&sol.k),
                "closed_loop_poles": poles_json(&sol.achieved_poles),
                "pole_error": sol.max_pole_error,
                "pole_tolerance": sol.pole_tolerance,
                "method": sol.method,
                "iterations": sol.iterations,
                "eigenvector_condition": sol.eigenvector_condition,
                "status": word,
                "status_detail": detail,
            });
            Ok((v, ok))
        }
    }
}

/// A library error about the cross term named `lib` ("S"), reported under the user's
/// key `user` ("S" or "N").
fn cross_named(
    input: &JsonFile,
    user: &str,
    lib: &str,
    e: &agon_synth::SynthError,
) -> anyhow::Error {
    let msg = e.to_string();
    match msg.strip_prefix(&format!("{lib}:")) {
        Some(rest) if user != lib => match input.key_line(user) {
            Some(line) => anyhow::anyhow!("{}:{line}: {user}:{rest}", input.name),
            None => anyhow::anyhow!("{}: {user}:{rest}", input.name),
        },
        _ => synth_error(input, "A", e),
    }
}

fn load(args: &LinearArgs) -> anyhow::Result<(Matrices, JsonFile)> {
    let input = JsonFile::read(&args.input)?;
    let file = input.name.clone();
    let root: Value = input.parse()?;
    let Some(obj) = root.as_object() else {
        anyhow::bail!(
            "{file}: expected a JSON object with keys among {}, got {}",
            KEYS.join(", "),
            kind(&root)
        );
    };
    for k in obj.keys() {
        if !KEYS.contains(&k.as_str()) {
            return Err(input.error(
                k,
                format!("unknown key: expected one of {}", KEYS.join(", ")),
            ));
        }
    }
    let get = |key: &str| -> anyhow::Result<Option<Mat<f64>>> {
        obj.get(key).map(|v| matrix(&input, key, v)).transpose()
    };
    let Some(a) = get("A")? else {
        anyhow::bail!(
            "{file}: key \"A\" missing: expected the state matrix A (n x n) as a row-major nested array"
        );
    };
    let (s, n) = (get("S")?, get("N")?);
    if s.is_some() && n.is_some() {
        return Err(input.error("N", "give the cross term as \"S\" or \"N\", not both"));
    }
    let cross_key = if n.is_some() { "N" } else { "S" };
    let m = Matrices {
        a,
        b: get("B")?,
        c: get("C")?,
        q: get("Q")?,
        r: get("R")?,
        s: s.or(n),
        g: get("G")?,
        e: get("E")?,
        poles: obj
            .get("poles")
            .map(|v| poles(&input, v))
            .transpose()?
            .unwrap_or_default(),
        cross_key,
    };
    if obj.get("poles").is_some() && m.poles.is_empty() {
        return Err(input.error("poles", "expected n poles, got an empty list"));
    }
    Ok((m, input))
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
    let (m, input) = load(args)?;
    let (mut value, ok) = solve_once(solver, &m, &input)?;
    if let Some(n) = args.repeat {
        if n == 0 {
            anyhow::bail!("--repeat: expected a count >= 1, got 0");
        }
        let mut times = Vec::with_capacity(n);
        for _ in 0..n {
            let t0 = Instant::now();
            let r = solve_once(solver, &m, &input)?;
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
