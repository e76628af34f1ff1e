//! The CAREX benchmark collection (Benner, Laub, Mehrmann, SPC 95_22; SLICOT BB01AD)
//! against [`care`]: status, relative residual and, where the collection gives the exact
//! solution, the relative error `|X - X_exact|_F / |X_exact|_F`.
//!
//! `cargo test -p agon-synth --test carex -- --nocapture --test-threads=1` prints the
//! table. Bounds are the accuracy measured with this solver (debug build, x86-64) times
//! a margin of about 10, or the documented outcome for problems by design without a
//! stabilizing solution.

mod common;

use agon_synth::riccati::{care, RiccatiOptions, RiccatiSolution, RiccatiStatus};
use common::benchmarks::{carex, carex_problem, Problem};
use common::harness::{self, Row};

/// The solver under test.
fn solver(p: &Problem, opts: &RiccatiOptions<'_>) -> agon_synth::Result<RiccatiSolution> {
    care(p.a.as_ref(), p.b.as_ref(), p.q.as_ref(), p.r.as_ref(), opts)
}

fn solve(p: &Problem) -> Row {
    harness::solve(solver, p)
}

/// Runs `id`, prints its row and checks `Ok` with the given residual / error bounds.
fn check_ok(id: &str, max_residual: f64, max_error: Option<f64>) -> Row {
    harness::check_ok("CAREX", solver, &carex_problem(id), max_residual, max_error)
}

#[test]
fn table() {
    println!("CAREX (BB01AD defaults): id, n, m, relative residual, error vs exact, status");
    harness::print_table("CAREX", &carex(), solver);
}

/// Runs `id`, prints its row and checks the outcome `want` (a non-`Ok` status: the
/// problem has no stabilizing solution; X is then NaN, checked in `solve`).
fn check_outcome(id: &str, want: fn(&RiccatiStatus) -> bool) {
    let p = carex_problem(id);
    let r = solve(&p);
    harness::print_row("CAREX", &p, &r);
    match &r.status {
        Ok(s) => assert!(want(s), "CAREX {id}: {s:?}"),
        Err(e) => panic!("CAREX {id}: error {e}"),
    }
}

// Bounds: measured value (debug build) times about 10, floored at 1e-14 for the
// residual and 1e-13 for the error.

#[test]
fn ex_1_1() {
    // measured: residual 9.7e-17, error 1.2e-16
    check_ok("1.1", 1e-14, Some(1e-13));
}

#[test]
fn ex_1_2() {
    // measured: residual 5.2e-17, error 1.9e-15
    check_ok("1.2", 1e-14, Some(1e-13));
}

#[test]
fn ex_1_3() {
    // measured: residual 2.1e-16
    check_ok("1.3", 1e-14, None);
}

#[test]
fn ex_1_4() {
    // measured: residual 7.7e-16
    check_ok("1.4", 1e-14, None);
}

#[test]
fn ex_1_5() {
    // measured: residual 4.0e-16
    check_ok("1.5", 1e-14, None);
}

#[test]
fn ex_1_6() {
    // measured: residual 6.4e-17 (SciPy's test asks only 6 decimals of the residual)
    check_ok("1.6", 1e-14, None);
}

#[test]
fn ex_2_1() {
    // measured (with balancing): residual 6.9e-18, error 1.1e-21. SciPy xfails this case ("Bad residual
    // accuracy", carex #7): |X| ~ 2e12 makes its absolute residual test fail.
    check_ok("2.1", 1e-14, Some(1e-13));
}

#[test]
fn ex_2_2() {
    // BB01AD default eps = 1e-8: "control weighting matrix singular as EPS -> 0"
    // (BB01AD NOTES / [BLM95] Ex. 2.2); cond(R) ~ 4e8 and the residual is limited by it.
    // measured: residual 8.3e-10 (still below accept_residual = 1e-8, status Ok).
    check_ok("2.2", 1e-8, None);
}

#[test]
fn ex_2_2_scipy() {
    // SciPy carex #8 (eps = 1e-6, SciPy asks 5 decimals). measured: residual 7.7e-12
    check_ok("2.2s", 1e-10, None);
}

#[test]
fn ex_2_3() {
    // measured: residual 1.2e-16, error 1.6e-16
    check_ok("2.3", 1e-14, Some(1e-13));
}

#[test]
fn ex_2_4() {
    // "Bai/Qian 1994: ill-conditioned Hamiltonian for EPS -> 0" (BB01AD NOTES), eps = 1e-7:
    // Q = eps^2 I, the small eigenvalue of X is (1 + sqrt 2) eps with closed-loop pole
    // -sqrt 2 eps, so the forward error is ~ u |X| / (sqrt 2 eps) ~ 3e-9 for a backward
    // stable solve. measured: residual 8.8e-17, error 1.4e-9.
    check_ok("2.4", 1e-14, Some(1e-8));
}

#[test]
fn ex_2_4_scipy() {
    // SciPy carex #10 (Q = I). measured: residual 1.8e-16, error 2.5e-16
    check_ok("2.4s", 1e-14, Some(1e-13));
}

#[test]
fn ex_2_5() {
    // "Laub 1992: H-infinity problem, eigenvalues +/- EPS +/- i" (BB01AD NOTES) with the
    // BB01AD default eps = 0: the Hamiltonian eigenvalues are +/- i, on the imaginary
    // axis. BB01AD's X = [[2, 1], [1, 1]] gives A - B B^T X = [[0, -1], [1, 0]] (poles
    // +/- i), not stable: no stabilizing solution, the boundary case. (SciPy's carex #11
    // accepts the residual of that X; it does not check stability.)
    check_outcome("2.5", |s| {
        matches!(s, RiccatiStatus::NoStabilizingSolution { min_abs_real_part_hamiltonian_eig, .. }
            if *min_abs_real_part_hamiltonian_eig < 1e-6)
    });
}

#[test]
fn ex_2_6() {
    // "Petkov et al. 1987: increasingly badly scaled Hamiltonian as EPS -> oo", eps = 1e6.
    // SciPy xfails it (carex #12, "Bad Residual Accuracy"). measured: residual 1.0e-16,
    // error 2.6e-16
    check_ok("2.6", 1e-14, Some(1e-13));
}

#[test]
fn ex_2_7() {
    // measured: residual 1.3e-16
    check_ok("2.7", 1e-14, None);
}

#[test]
fn ex_2_8() {
    // measured: residual 8.4e-17
    check_ok("2.8", 1e-14, None);
}

#[test]
fn ex_2_9() {
    // measured: residual 2.6e-16
    check_ok("2.9", 1e-14, None);
}

#[test]
fn ex_3_1() {
    // measured: residual 9.7e-17
    check_ok("3.1", 1e-14, None);
}

#[test]
fn ex_3_2() {
    // measured: residual 8.3e-17, error 7.4e-15
    check_ok("3.2", 1e-14, Some(1e-13));
}

#[test]
fn ex_4_1() {
    // "Laub 1979, Ex.6: ill-conditioned Riccati equation"; SciPy xfails it (carex #17,
    // "Bad Residual Accuracy"). measured: residual 1.4e-16
    check_ok("4.1", 1e-14, None);
}

#[test]
fn ex_4_2() {
    // Rosen/Wang 1992 heat flow, n = 100, m = 1 (SciPy carex #18 passes with 12 decimals).
    // This problem made faer's QZ (then used for the Schur form in Newton refinement)
    // panic with a subtract overflow; the own Francis QR of lyapunov::schur fixed it.
    // measured: residual 4.5e-17.
    check_ok("4.2", 1e-14, None);
}

#[test]
fn ex_4_3() {
    // "Hench et al. 1995: coupled springs, dashpots and masses"; SciPy xfails it
    // (carex #19, "Bad Residual Accuracy"). measured: residual 7.5e-16
    check_ok("4.3", 1e-14, None);
}

/// Issue 7: problems with a stabilizing solution must be solved, or come back as
/// `IllConditioned` with the condition estimate - never "no solution". Runs `id` at
/// `eps` and returns the row after checking that.
fn solved_or_ill_conditioned(id: &str, eps: f64) -> Row {
    let p = common::benchmarks::carex_at(id, eps);
    let r = solve(&p);
    harness::print_row("CAREX", &p, &r);
    match &r.status {
        Ok(RiccatiStatus::Ok) => {}
        Ok(RiccatiStatus::IllConditioned {
            condition_estimate, ..
        }) => assert!(condition_estimate.is_finite() || condition_estimate.is_infinite()),
        other => panic!("CAREX {id} at eps = {eps:e}: {other:?}"),
    }
    r
}

#[test]
fn ex_2_1_at_eps_1e_10() {
    // |X| ~ 2 / eps^2 = 2e20; balancing makes G' and Q' of one size.
    // measured: Ok, residual 2.1e-18, error 6.6e-25
    let r = solved_or_ill_conditioned("2.1", 1e-10);
    assert!(matches!(r.status, Ok(RiccatiStatus::Ok)));
    assert!(r.residual < 1e-14, "{}", r.residual);
    assert!(r.error.is_some_and(|e| e < 1e-12), "{:?}", r.error);
}

#[test]
fn ex_2_2_at_eps_1e_12() {
    // cond(R) ~ 4e12: G = B R^-1 B^T carries that error. measured: IllConditioned,
    // condition estimate 1.1e6, residual reached 1.1e-5 (above accept_residual = 1e-8).
    let r = solved_or_ill_conditioned("2.2", 1e-12);
    if matches!(r.status, Ok(RiccatiStatus::Ok)) {
        assert!(r.residual <= 1e-8, "{}", r.residual);
    }
}

#[test]
fn ex_2_5_at_eps_1e_6() {
    // Hamiltonian eigenvalues +/- 1e-6 +/- i: 1e-6 from the axis, above the 1e-8 |H|
    // boundary test; X = [[2, 1], [1, 1]] exactly. The sign function does not get there;
    // Newton from the stable eigenvectors does. measured: Ok, residual 2.6e-16, error 3.2e-10.
    let r = solved_or_ill_conditioned("2.5", 1e-6);
    if matches!(r.status, Ok(RiccatiStatus::Ok)) {
        assert!(r.residual < 1e-10, "{}", r.residual);
        assert!(r.error.is_some_and(|e| e < 1e-4), "{:?}", r.error);
    }
}
