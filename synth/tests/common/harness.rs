//! The CAREX / DAREX test harness: one solve, its row in the printed table, and the
//! `Ok`-with-bounds check, shared by `carex.rs` and `darex.rs`.

use agon_synth::riccati::{RiccatiOptions, RiccatiSolution, RiccatiStatus};
use agon_synth::Result;

use super::benchmarks::Problem;

/// Which solver a collection exercises.
pub type Solver = fn(&Problem, &RiccatiOptions<'_>) -> Result<RiccatiSolution>;

/// What one solve gave.
#[derive(Debug)]
pub struct Row {
    pub status: std::result::Result<RiccatiStatus, String>,
    pub residual: f64,
    pub error: Option<f64>,
}

/// Solves `p` (with its cross term, if any) and checks that an outcome other than
/// `Ok` carries a NaN-filled `X`.
pub fn solve(solver: Solver, p: &Problem) -> Row {
    let mut opts = RiccatiOptions::default();
    if let Some(s) = &p.s {
        opts = opts.cross(s.as_ref());
    }
    match solver(p, &opts) {
        Ok(sol) => {
            let error = p.x.as_ref().map(|x| (&sol.x - x).norm_l2() / x.norm_l2());
            if sol.status != RiccatiStatus::Ok {
                let n = sol.x.nrows();
                let all_nan = (0..n).all(|i| (0..n).all(|j| sol.x[(i, j)].is_nan()));
                assert!(all_nan, "{}: X must be NaN-filled without Ok", p.id);
            }
            Row {
                status: Ok(sol.status),
                residual: sol.residual,
                error,
            }
        }
        Err(e) => Row {
            status: Err(e.to_string()),
            residual: f64::NAN,
            error: None,
        },
    }
}

pub fn status_name(s: &std::result::Result<RiccatiStatus, String>) -> String {
    match s {
        Ok(RiccatiStatus::Ok) => "Ok".into(),
        Ok(RiccatiStatus::NoStabilizingSolution { .. }) => "NoStabilizingSolution".into(),
        Ok(RiccatiStatus::NotStabilizable { .. }) => "NotStabilizable".into(),
        Ok(RiccatiStatus::NotDetectable { .. }) => "NotDetectable".into(),
        Ok(RiccatiStatus::IterationLimit { .. }) => "IterationLimit".into(),
        Ok(other) => format!("{other:?}"),
        Err(e) => format!("Err({e})"),
    }
}

pub fn print_row(collection: &str, p: &Problem, r: &Row) {
    let err = r.error.map_or("-".to_string(), |e| format!("{e:.2e}"));
    println!(
        "{collection} {:<5} n={:<3} m={:<3} residual={:<9.2e} error={:<9} status={}",
        p.id,
        p.n(),
        p.m(),
        r.residual,
        err,
        status_name(&r.status)
    );
}

/// Solves `p`, prints its row and checks `Ok` with the given residual / error bounds.
pub fn check_ok(
    collection: &str,
    solver: Solver,
    p: &Problem,
    max_residual: f64,
    max_error: Option<f64>,
) -> Row {
    let id = p.id;
    let r = solve(solver, p);
    print_row(collection, p, &r);
    assert_eq!(r.status, Ok(RiccatiStatus::Ok), "{collection} {id}: {r:?}");
    assert!(
        r.residual <= max_residual,
        "{collection} {id}: residual {:e}",
        r.residual
    );
    if let Some(max) = max_error {
        let e = r.error.expect("exact solution known");
        assert!(e <= max, "{collection} {id}: error {e:e}");
    }
    r
}

/// Prints the whole collection's table; a panic inside the solver is reported as
/// a row, not the end of the table.
pub fn print_table(collection: &str, problems: &[Problem], solver: Solver) {
    for p in problems {
        match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| solve(solver, p))) {
            Ok(r) => print_row(collection, p, &r),
            Err(_) => println!(
                "{collection} {:<5} n={:<3} m={:<3} PANIC inside the solver",
                p.id,
                p.n(),
                p.m()
            ),
        }
    }
}
