//! `agon care | dare | lqr | dlqr | lqe | dlqe | place --input problem.json`: the
//! linear synthesis solvers on users' own matrices.//!
//! - `problem.rs`: the problem file; `placed.rs`: errors at the line of their key;
//! - `solve.rs`: one solve; `status.rs`: the outcome words; `output.rs`: JSON and text.

mod output;
mod placed;
mod problem;
mod solve;
pub(crate) mod status;

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use serde_json::json;

use super::out;
use crate::Outcome;
use output::text_report;
use problem::load;
use solve::solve_once;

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
