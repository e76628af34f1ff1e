//! The DAREX benchmark collection (Benner, Laub, Mehrmann, SPC 95_22; SLICOT BB01AD)
//! against [`dare`]: status, relative residual and, where the collection gives the exact
//! solution, the relative error `|X - X_exact|_F / |X_exact|_F`.
//!
//! `cargo test -p agon-synth --test darex -- --nocapture --test-threads=1` prints the
//! table. Bounds are the accuracy measured with this solver (debug build, x86-64) times
//! a margin of about 10, or the documented outcome for problems by design without a
//! stabilizing solution.

mod common;

use agon_synth::riccati::{dare, RiccatiOptions, RiccatiSolution};
use common::benchmarks::{darex, darex_problem, Problem};
use common::harness::{self, Row};

/// The solver under test.
fn solver(p: &Problem, opts: &RiccatiOptions<'_>) -> agon_synth::Result<RiccatiSolution> {
    dare(p.a.as_ref(), p.b.as_ref(), p.q.as_ref(), p.r.as_ref(), opts)
}

fn solve(p: &Problem) -> Row {
    harness::solve(solver, p)
}

/// Runs `id`, prints its row and checks `Ok` with the given residual / error bounds.
fn check_ok(id: &str, max_residual: f64, max_error: Option<f64>) -> Row {
    harness::check_ok("DAREX", solver, &darex_problem(id), max_residual, max_error)
}

#[test]
fn table() {
    println!("DAREX (SciPy darex #1-#15 / BB02AD defaults): id, n, m, relative residual, error vs exact, status");
    harness::print_table("DAREX", &darex(), solver);
}

// Bounds: measured value (debug build) times about 10, floored at 1e-14 for the
// residual and 1e-13 for the error.

/// `dare` needs `R` positive definite (it reduces to the G form with `R^-1`); the
/// singular-R examples are rejected with an error, never a wrong `X`.
fn check_rejects_singular_r(id: &str) {
    let p = darex_problem(id);
    let r = solve(&p);
    harness::print_row("DAREX", &p, &r);
    match &r.status {
        Err(e) => assert!(
            e.contains("R: must be positive definite"),
            "DAREX {id}: {e}"
        ),
        Ok(s) => panic!("DAREX {id}: expected the singular-R error, got {s:?}"),
    }
}

#[test]
fn ex_1_1() {
    // Van Dooren 1981, Ex. II: "singular R matrix" (BB02AD NOTES), R = 0 (SciPy darex #3
    // solves it through the extended pencil). Limitation of dare, documented outcome.
    check_rejects_singular_r("1.1");
}

#[test]
fn ex_1_2_scipy() {
    // Ionescu/Weiss 1992: "singular R matrix, nonzero S matrix"; R = [[9, 3], [3, 1]].
    check_rejects_singular_r("1.2s");
}

#[test]
fn ex_1_3() {
    // measured: residual 8.5e-17, error 1.7e-16
    check_ok("1.3", 1e-14, Some(1e-13));
}

#[test]
fn ex_1_5() {
    // measured: residual 4.0e-17
    check_ok("1.5", 1e-14, None);
}

#[test]
fn ex_1_6() {
    // measured: residual 1.2e-16
    check_ok("1.6", 1e-14, None);
}

#[test]
fn ex_1_7() {
    // measured: residual 2.1e-16
    check_ok("1.7", 1e-14, None);
}

#[test]
fn ex_1_8() {
    // measured: residual 7.3e-17
    check_ok("1.8", 1e-14, None);
}

#[test]
fn ex_1_9() {
    // with the BB02AD cross term S. measured: residual 6.9e-17
    check_ok("1.9", 1e-14, None);
}

#[test]
fn ex_1_9_scipy() {
    // measured: residual 2.0e-17
    check_ok("1.9s", 1e-14, None);
}

#[test]
fn ex_1_10() {
    // measured: residual 2.2e-16
    check_ok("1.10", 1e-14, None);
}

#[test]
fn ex_1_12() {
    // measured: residual 1.4e-16
    check_ok("1.12", 1e-14, None);
}

#[test]
fn ex_2_1() {
    // BB02AD default r = 1e6. measured: residual 7.7e-16, error 3.0e-13 (|X| ~ 1.3e4)
    check_ok("2.1", 1e-14, Some(3e-12));
}

#[test]
fn ex_2_1_scipy() {
    // SciPy darex #1 (r = 1). measured: residual 3.4e-16, error 1.5e-16
    check_ok("2.1s", 1e-14, Some(1e-13));
}

#[test]
fn ex_2_2() {
    // "Laub 1979, Ex. 3: increasingly ill-conditioned R-matrix" (BB02AD NOTES), BB02AD
    // default eps = 1e6, cond(R) = 9e12. measured: residual 1.0e-12
    check_ok("2.2", 1e-11, None);
}

#[test]
fn ex_2_2_scipy() {
    // SciPy darex #2 (eps = 1). measured: residual 4.0e-18
    check_ok("2.2s", 1e-14, None);
}

#[test]
fn ex_2_3() {
    // SciPy darex #12, "numerically least accurate example" (SciPy asks 2 decimals of the
    // absolute residual). measured: residual 0, error 0 (exact in floating point)
    check_ok("2.3", 1e-14, Some(1e-13));
}

#[test]
fn ex_2_4() {
    // "Petkov et al. 1989: increasingly bad scaling as eps -> oo" (SciPy darex #13 asks 4
    // decimals). measured: residual 7.7e-17, error 2.4e-16
    check_ok("2.4", 1e-14, Some(1e-13));
}

#[test]
fn ex_2_5() {
    // Pappas et al. 1980 paper machine, eps = 1e8: A has the eigenvalue 1 - 1e-8 and
    // B = 1e-8 e_1, so x11 ~ 3e7 is ill conditioned (SciPy darex #14 asks 6 decimals,
    // relaxed to 2e-4). measured: residual 0, error 5.6e-10
    check_ok("2.5", 1e-14, Some(1e-8));
}

#[test]
fn ex_4_1() {
    // SciPy darex #15 (asks 10 decimals). measured: residual 0, error 0
    check_ok("4.1", 1e-14, Some(1e-13));
}
