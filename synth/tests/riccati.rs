//! Riccati solvers: closed forms, SLICOT / CAREX reference problems, random
//! stabilizable and non-stabilizable systems, and every bad-input error.

use agon_synth::riccati::{care, care_g, dare, dare_g, CareOptions, RiccatiStatus};
use agon_synth::SynthError;
use faer::{mat, Mat, MatRef};
use proptest::prelude::*;

fn rel_err(x: MatRef<'_, f64>, want: MatRef<'_, f64>) -> f64 {
    (x - want).norm_l2() / want.norm_l2().max(1.0)
}

fn opts() -> CareOptions<'static> {
    CareOptions::default()
}

#[test]
fn scalar_care_closed_form() {
    // x = (a + sqrt(a^2 + b^2 q / r)) r / b^2
    for &(a, b, q, r) in &[
        (1.0f64, 1.0, 1.0, 1.0),
        (-2.0, 0.5, 3.0, 2.0),
        (10.0, 3.0, 0.1, 0.01),
    ] {
        let want = (a + (a * a + b * b * q / r).sqrt()) * r / (b * b);
        let s = care(
            mat![[a]].as_ref(),
            mat![[b]].as_ref(),
            mat![[q]].as_ref(),
            mat![[r]].as_ref(),
            &opts(),
        )
        .unwrap();
        assert_eq!(s.status, RiccatiStatus::Ok);
        assert!(
            (s.x[(0, 0)] - want).abs() <= 1e-12 * want,
            "{} vs {want}",
            s.x[(0, 0)]
        );
        assert!((s.k[(0, 0)] - b * want / r).abs() <= 1e-12 * (b * want / r).abs());
        assert!(s.spectral_abscissa < 0.0);
    }
}

#[test]
fn scalar_dare_closed_form() {
    // b^2 x^2 + (r - a^2 r - b^2 q) x - q r = 0, positive root
    for &(a, b, q, r) in &[
        (2.0f64, 1.0, 1.0, 1.0),
        (0.5, 2.0, 3.0, 0.5),
        (-1.5, 0.3, 1.0, 1.0),
    ] {
        let p = r - a * a * r - b * b * q;
        let want = (-p + (p * p + 4.0 * b * b * q * r).sqrt()) / (2.0 * b * b);
        let s = dare(
            mat![[a]].as_ref(),
            mat![[b]].as_ref(),
            mat![[q]].as_ref(),
            mat![[r]].as_ref(),
            &opts(),
        )
        .unwrap();
        assert_eq!(s.status, RiccatiStatus::Ok);
        assert!(
            (s.x[(0, 0)] - want).abs() <= 1e-12 * want,
            "{} vs {want}",
            s.x[(0, 0)]
        );
        let k = b * want * a / (r + b * b * want);
        assert!((s.k[(0, 0)] - k).abs() <= 1e-12 * k.abs().max(1.0));
        assert!(s.spectral_abscissa < 1.0);
    }
}

#[test]
fn double_integrator_lqr() {
    let a = mat![[0.0, 1.0], [0.0, 0.0]];
    let b = mat![[0.0], [1.0]];
    let s = care(
        a.as_ref(),
        b.as_ref(),
        Mat::<f64>::identity(2, 2).as_ref(),
        mat![[1.0]].as_ref(),
        &opts(),
    )
    .unwrap();
    let r3 = 3f64.sqrt();
    assert_eq!(s.status, RiccatiStatus::Ok);
    assert!(rel_err(s.x.as_ref(), mat![[r3, 1.0], [1.0, r3]].as_ref()) < 1e-14);
    assert!(rel_err(s.k.as_ref(), mat![[1.0, r3]].as_ref()) < 1e-14);
    assert!(s.residual < 1e-15);
}

#[test]
fn cross_term_matches_transformed_problem() {
    let a = mat![[0.0, 1.0], [-2.0, -0.5]];
    let b = mat![[0.0], [1.0]];
    let q = mat![[2.0, 0.0], [0.0, 1.0]];
    let r = mat![[1.0]];
    let s_cross = mat![[0.3], [0.1]];
    let with = care(
        a.as_ref(),
        b.as_ref(),
        q.as_ref(),
        r.as_ref(),
        &CareOptions::default().cross(s_cross.as_ref()),
    )
    .unwrap();
    let at = &a - &b * s_cross.transpose();
    let qt = &q - &s_cross * s_cross.transpose();
    let without = care(at.as_ref(), b.as_ref(), qt.as_ref(), r.as_ref(), &opts()).unwrap();
    assert_eq!(with.status, RiccatiStatus::Ok);
    assert!(rel_err(with.x.as_ref(), without.x.as_ref()) < 1e-13);
    // K = R^-1 (B^T X + S^T)
    let k = b.transpose() * &with.x + s_cross.transpose();
    assert!(rel_err(with.k.as_ref(), k.as_ref()) < 1e-13);
    let dw = dare(
        a.as_ref(),
        b.as_ref(),
        q.as_ref(),
        r.as_ref(),
        &CareOptions::default().cross(s_cross.as_ref()),
    )
    .unwrap();
    let dwo = dare(at.as_ref(), b.as_ref(), qt.as_ref(), r.as_ref(), &opts()).unwrap();
    assert_eq!(dw.status, RiccatiStatus::Ok);
    assert!(rel_err(dw.x.as_ref(), dwo.x.as_ref()) < 1e-12);
}

#[test]
fn slicot_sb02md_example() {
    // SB02MD documentation example: N = 2, A = [[0, 1], [0, 0]], Q = [[1, 0], [0, 2]],
    // G = [[0, 0], [0, 1]]. Continuous (DICO = 'C'): X = [[2, 1], [1, 2]] as published in
    // SLICOT-Reference examples/SB02MD.res ("The solution matrix X is 2 1 / 1 2", RCOND 0.31),
    // and checked by hand: A^T X + X A - X G X + Q = 0. Same data is CAREX example 1 (BB01AD 1.1, [Laub79] ex. 1).
    let a = mat![[0.0, 1.0], [0.0, 0.0]];
    let g = mat![[0.0, 0.0], [0.0, 1.0]];
    let q = mat![[1.0, 0.0], [0.0, 2.0]];
    let s = care_g(a.as_ref(), g.as_ref(), q.as_ref(), &opts()).unwrap();
    assert_eq!(s.status, RiccatiStatus::Ok);
    assert!(rel_err(s.x.as_ref(), mat![[2.0, 1.0], [1.0, 2.0]].as_ref()) < 1e-14);
    // Discrete (DICO = 'D') on the same data: X = A^T X (I + G X)^-1 A + Q. Since
    // A = e1 e2^T, A^T Y A = Y_11 e2 e2^T, which gives X = diag(1, 3) in closed form.
    let s = dare_g(a.as_ref(), g.as_ref(), q.as_ref(), &opts()).unwrap();
    assert_eq!(s.status, RiccatiStatus::Ok);
    assert!(rel_err(s.x.as_ref(), mat![[1.0, 0.0], [0.0, 3.0]].as_ref()) < 1e-14);
}

#[test]
fn carex_example_2() {
    // CAREX 1.2 ([BLM95] example 2, from Arnold and Laub 1984): A = [[4, 3], [-4.5, -3.5]],
    // B = [1; -1], R = 1, Q = [[9, 6], [6, 4]]; exact X = (1 + sqrt 2) [[9, 6], [6, 4]].
    let a = mat![[4.0, 3.0], [-4.5, -3.5]];
    let b = mat![[1.0], [-1.0]];
    let q = mat![[9.0, 6.0], [6.0, 4.0]];
    let s = care(
        a.as_ref(),
        b.as_ref(),
        q.as_ref(),
        mat![[1.0]].as_ref(),
        &opts(),
    )
    .unwrap();
    assert_eq!(s.status, RiccatiStatus::Ok);
    let want = &q * (1.0 + 2f64.sqrt());
    assert!(
        rel_err(s.x.as_ref(), want.as_ref()) < 1e-12,
        "{}",
        rel_err(s.x.as_ref(), want.as_ref())
    );
    assert!(s.residual < 1e-13);
}

#[test]
fn no_stabilizing_solution_is_an_outcome() {
    // uncontrollable unstable mode at +1: not stabilizable
    let a = mat![[1.0, 0.0], [0.0, -1.0]];
    let b = mat![[0.0], [1.0]];
    let q = Mat::<f64>::identity(2, 2);
    let s = care(
        a.as_ref(),
        b.as_ref(),
        q.as_ref(),
        mat![[1.0]].as_ref(),
        &opts(),
    )
    .unwrap();
    assert!(
        matches!(s.status, RiccatiStatus::NotStabilizable { mode, .. } if (mode.0 - 1.0).abs() < 1e-8),
        "{:?}",
        s.status
    );
    assert!(s.x[(0, 0)].is_nan());
    let ad = mat![[2.0, 0.0], [0.0, 0.5]];
    let s = dare(
        ad.as_ref(),
        b.as_ref(),
        q.as_ref(),
        mat![[1.0]].as_ref(),
        &opts(),
    )
    .unwrap();
    assert!(
        matches!(s.status, RiccatiStatus::NotStabilizable { mode, .. } if (mode.0 - 2.0).abs() < 1e-8),
        "{:?}",
        s.status
    );
    assert!(s.x[(0, 0)].is_nan());
    // unobservable mode on the imaginary axis (oscillator, Q = 0): not detectable
    let a = mat![[0.0, 1.0], [-1.0, 0.0]];
    let s = care(
        a.as_ref(),
        b.as_ref(),
        Mat::<f64>::zeros(2, 2).as_ref(),
        mat![[1.0]].as_ref(),
        &opts(),
    )
    .unwrap();
    assert!(
        matches!(
            s.status,
            RiccatiStatus::NotDetectable { .. } | RiccatiStatus::NoStabilizingSolution { .. }
        ),
        "{:?}",
        s.status
    );
    assert!(s.x[(0, 0)].is_nan());
}

#[test]
fn bad_inputs_name_the_matrix() {
    let a = Mat::<f64>::identity(2, 2);
    let b = mat![[0.0], [1.0]];
    let q = Mat::<f64>::identity(2, 2);
    let r = mat![[1.0]];
    let o = opts();
    let e = care(
        Mat::<f64>::zeros(2, 3).as_ref(),
        b.as_ref(),
        q.as_ref(),
        r.as_ref(),
        &o,
    )
    .unwrap_err();
    assert!(matches!(e, SynthError::NotSquare { ref what, .. } if what == "A"));
    let e = care(
        a.as_ref(),
        Mat::<f64>::zeros(3, 1).as_ref(),
        q.as_ref(),
        r.as_ref(),
        &o,
    )
    .unwrap_err();
    assert!(matches!(e, SynthError::DimensionMismatch { ref what, .. } if what == "B"));
    let e = dare(
        a.as_ref(),
        b.as_ref(),
        Mat::<f64>::identity(3, 3).as_ref(),
        r.as_ref(),
        &o,
    )
    .unwrap_err();
    assert!(matches!(e, SynthError::DimensionMismatch { ref what, .. } if what == "Q"));
    let e = care(
        a.as_ref(),
        b.as_ref(),
        mat![[1.0, 0.5], [0.0, 1.0]].as_ref(),
        r.as_ref(),
        &o,
    )
    .unwrap_err();
    assert!(matches!(e, SynthError::NotSymmetric { ref what, .. } if what == "Q"));
    let e = care(
        a.as_ref(),
        b.as_ref(),
        q.as_ref(),
        mat![[-1.0]].as_ref(),
        &o,
    )
    .unwrap_err();
    assert!(
        matches!(e, SynthError::NotPositiveDefinite { ref what, min_eigenvalue, .. } if what == "R" && min_eigenvalue == -1.0)
    );
    let e = care(
        a.as_ref(),
        b.as_ref(),
        q.as_ref(),
        Mat::<f64>::identity(2, 2).as_ref(),
        &o,
    )
    .unwrap_err();
    assert!(matches!(e, SynthError::DimensionMismatch { ref what, .. } if what == "R"));
    let mut qn = q.clone();
    qn[(1, 1)] = f64::INFINITY;
    let e = care(a.as_ref(), b.as_ref(), qn.as_ref(), r.as_ref(), &o).unwrap_err();
    assert!(matches!(e, SynthError::NonFinite { .. }));
    let e = care_g(
        a.as_ref(),
        mat![[1.0, 2.0], [0.0, 1.0]].as_ref(),
        q.as_ref(),
        &o,
    )
    .unwrap_err();
    assert!(matches!(e, SynthError::NotSymmetric { ref what, .. } if what == "G"));
    let s3 = Mat::<f64>::zeros(3, 1);
    let e = care(
        a.as_ref(),
        b.as_ref(),
        q.as_ref(),
        r.as_ref(),
        &CareOptions::default().cross(s3.as_ref()),
    )
    .unwrap_err();
    assert!(matches!(e, SynthError::DimensionMismatch { ref what, .. } if what == "S"));
}

/// A controllable `(A, B)`: companion form with random last row and `b_0 = e_n` (always
/// controllable), plus random extra inputs, made dense by a random similarity
/// `T = I + 0.3 V`; `Q = C C^T + 0.01 I > 0`, so a stabilizing solution exists.
fn random_system(n: usize, m: usize, v: &[f64]) -> (Mat<f64>, Mat<f64>, Mat<f64>) {
    use faer::linalg::solvers::DenseSolveCore;
    let a = Mat::from_fn(n, n, |i, j| {
        if i + 1 == n {
            2.0 * v[j]
        } else {
            f64::from(u8::from(j == i + 1))
        }
    });
    let b = Mat::from_fn(n, m, |i, j| {
        if j == 0 {
            f64::from(u8::from(i + 1 == n))
        } else {
            v[64 + i * 3 + j]
        }
    });
    let t = Mat::from_fn(n, n, |i, j| {
        f64::from(u8::from(i == j)) + 0.3 * v[8 + i * 6 + j]
    });
    let tinv = t.partial_piv_lu().inverse();
    let c = Mat::from_fn(n, n, |i, j| v[88 + i * 8 + j]);
    let q = &c * c.transpose() + Mat::<f64>::identity(n, n) * 1e-2;
    (&tinv * &a * &t, &tinv * &b, q)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, rng_seed: proptest::test_runner::RngSeed::Fixed(11), ..ProptestConfig::default() })]

    /// Random B (generically controllable) and Q > 0: a stabilizing solution exists.
    #[test]
    fn random_stabilizable_systems(n in 1usize..=8, m in 1usize..=3, v in prop::collection::vec(-1.0f64..1.0, 152)) {
        let (a, b, q) = random_system(n, m, &v);
        let r = Mat::<f64>::identity(m, m);
        let s = care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), &opts()).unwrap();
        prop_assert_eq!(&s.status, &RiccatiStatus::Ok);
        prop_assert!(s.residual < 1e-10 * s.condition_estimate.max(1.0), "residual {} cond {}", s.residual, s.condition_estimate);
        prop_assert!(s.spectral_abscissa < 0.0);
        let s = dare(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), &opts()).unwrap();
        prop_assert_eq!(&s.status, &RiccatiStatus::Ok);
        prop_assert!(s.residual < 1e-10 * s.condition_estimate.max(1.0), "residual {} cond {}", s.residual, s.condition_estimate);
        prop_assert!(s.spectral_abscissa < 1.0);
    }

    /// An unstable mode (+1.5 continuous, 1.5 discrete) that B cannot reach, hidden by a
    /// random similarity: the outcome, never an X.
    #[test]
    fn random_non_stabilizable_systems(n in 2usize..=6, m in 1usize..=2, v in prop::collection::vec(-1.0f64..1.0, 152)) {
        let (a0, b0, q) = random_system(n, m, &v);
        // block structure: mode x_0 decoupled from the rest and from the input
        let mut a = a0.clone();
        let mut b = b0.clone();
        for j in 1..n { a[(0, j)] = 0.0; }
        for i in 1..n { a[(i, 0)] = 0.5 * a0[(i, 0)]; }
        a[(0, 0)] = 1.5;
        for j in 0..m { b[(0, j)] = 0.0; }
        // random similarity T = I + 0.3 V
        let t = Mat::from_fn(n, n, |i, j| f64::from(u8::from(i == j)) + 0.3 * v[100 + i * 6 + j]);
        let lu = t.partial_piv_lu();
        use faer::linalg::solvers::DenseSolveCore;
        let tinv = lu.inverse();
        let at = &tinv * &a * &t;
        let bt = &tinv * &b;
        let qt = t.transpose() * &q * &t;
        let r = Mat::<f64>::identity(m, m);
        for s in [
            care(at.as_ref(), bt.as_ref(), qt.as_ref(), r.as_ref(), &opts()).unwrap(),
            dare(at.as_ref(), bt.as_ref(), qt.as_ref(), r.as_ref(), &opts()).unwrap(),
        ] {
            prop_assert!(s.status != RiccatiStatus::Ok, "{:?}", s.status);
            prop_assert!(s.x[(0, 0)].is_nan());
        }
    }
}

/// Issue 7: verdicts must not depend on scaling. `A = [[0, 1e30], [0, 0]]` with `Q = I`
/// is detectable and stabilizable (CAREX 2.3's family at eps = 1e30, X = [[t/eps, 1],
/// [1, t]], t = sqrt(1 + 2 eps)); the double integrator with `Q = 1e-300 I`,
/// `R = 1e300` is controllable, and balancing turns it into the standard one
/// (X = [[sqrt 2 q^(3/4) r^(1/4), sqrt(q r)], [., sqrt 2 q^(1/4) r^(3/4)]] = [[sqrt2 1e-150, 1], [1, sqrt2 1e150]]).
#[test]
fn scaling_does_not_change_the_verdict() {
    let opts = CareOptions::default();
    let e = 1e30_f64;
    let a = mat![[0.0, e], [0.0, 0.0]];
    let q = Mat::<f64>::identity(2, 2);
    let t = (1.0 + 2.0 * e).sqrt();
    for (b, r) in [
        (mat![[0.0], [1.0]], mat![[1.0]]),
        (Mat::<f64>::identity(2, 2), Mat::<f64>::identity(2, 2)),
    ] {
        let s = care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), &opts).unwrap();
        assert_eq!(s.status, RiccatiStatus::Ok, "{:?}", s.status);
        if b.ncols() == 1 {
            assert!((s.x[(1, 1)] / t - 1.0).abs() < 1e-12, "{:?}", s.x);
            assert!((s.x[(0, 1)] - 1.0).abs() < 1e-12, "{:?}", s.x);
        }
    }
    let a = mat![[0.0, 1.0], [0.0, 0.0]];
    let b = mat![[0.0], [1.0]];
    let q = mat![[1e-300, 0.0], [0.0, 1e-300]];
    let r = mat![[1e300]];
    let s = care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), &opts).unwrap();
    assert_eq!(s.status, RiccatiStatus::Ok, "{:?}", s.status);
    let sq2 = 2f64.sqrt();
    assert!((s.x[(0, 1)] - 1.0).abs() < 1e-12, "{:?}", s.x);
    assert!(
        (s.x[(1, 1)] / (sq2 * 1e150) - 1.0).abs() < 1e-12,
        "{:?}",
        s.x
    );
    assert!(
        (s.x[(0, 0)] / (sq2 * 1e-150) - 1.0).abs() < 1e-12,
        "{:?}",
        s.x
    );
    // still a true verdict: an uncontrollable unstable mode is named
    let a = mat![[1.0, 0.0], [0.0, -1.0]];
    let s = care(
        a.as_ref(),
        b.as_ref(),
        Mat::<f64>::identity(2, 2).as_ref(),
        mat![[1.0]].as_ref(),
        &opts,
    )
    .unwrap();
    assert!(
        matches!(s.status, RiccatiStatus::NotStabilizable { mode, .. } if (mode.0 - 1.0).abs() < 1e-12),
        "{:?}",
        s.status
    );
}
