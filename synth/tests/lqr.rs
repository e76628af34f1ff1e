//! lqr / dlqr / lqe / dlqe against closed forms (scalar and double-integrator cases).

use agon_synth::{dlqe, dlqr, lqe, lqr, RiccatiStatus};
use faer::{mat, Mat};

#[test]
fn scalar_lqr_matches_its_closed_form() {
    // xd = a x + b u, cost q x^2 + r u^2: x = r (a + sqrt(a^2 + b^2 q / r)) / b^2,
    // k = b x / r, closed-loop pole -sqrt(a^2 + b^2 q / r) (e.g. Anderson & Moore 1990, ch. 3).
    for (a, b, q, r) in [
        (1.0, 1.0, 1.0, 1.0),
        (-2.0, 0.5, 3.0, 0.1),
        (5.0, 2.0, 0.01, 4.0),
    ] {
        let s = lqr(
            mat![[a]].as_ref(),
            mat![[b]].as_ref(),
            mat![[q]].as_ref(),
            mat![[r]].as_ref(),
            None,
        )
        .unwrap();
        assert_eq!(s.status, RiccatiStatus::Ok);
        let root = (a * a + b * b * q / r).sqrt();
        let x = r * (a + root) / (b * b);
        assert!(
            (s.x[(0, 0)] - x).abs() < 1e-12 * x.abs().max(1.0),
            "{a} {b} {q} {r}"
        );
        assert!((s.k[(0, 0)] - b * x / r).abs() < 1e-12 * (b * x / r).abs().max(1.0));
        assert!((s.poles[0].0 + root).abs() < 1e-10 * root.max(1.0));
    }
}

#[test]
fn lqr_with_cross_term_equals_the_transformed_problem() {
    // With S, the optimum equals LQR on A - B R^-1 S^T, Q - S R^-1 S^T plus K += R^-1 S^T.
    let a = mat![[0.0, 1.0], [-2.0, -0.3]];
    let b = mat![[0.0], [1.0]];
    let q = mat![[2.0, 0.0], [0.0, 1.0]];
    let r = mat![[0.5]];
    let s = mat![[0.2], [0.1]];
    let with_s = lqr(
        a.as_ref(),
        b.as_ref(),
        q.as_ref(),
        r.as_ref(),
        Some(s.as_ref()),
    )
    .unwrap();
    let rinv_st = s.transpose() * 2.0; // R^-1 S^T with R = 0.5
    let at = &a - &b * &rinv_st;
    let qt = &q - &s * &rinv_st;
    let plain = lqr(at.as_ref(), b.as_ref(), qt.as_ref(), r.as_ref(), None).unwrap();
    assert!((&with_s.x - &plain.x).norm_l2() < 1e-12);
    assert!((&with_s.k - (&plain.k + &rinv_st)).norm_l2() < 1e-12);
}

#[test]
fn dlqr_scalar_is_the_golden_ratio() {
    // x+ = x + u, Q = R = 1: X^2 - X - 1 = 0, X = (1 + sqrt 5) / 2, K = X / (1 + X).
    let s = dlqr(
        mat![[1.0]].as_ref(),
        mat![[1.0]].as_ref(),
        mat![[1.0]].as_ref(),
        mat![[1.0]].as_ref(),
        None,
    )
    .unwrap();
    let x = (1.0 + 5f64.sqrt()) / 2.0;
    assert!((s.x[(0, 0)] - x).abs() < 1e-12);
    assert!((s.k[(0, 0)] - x / (1.0 + x)).abs() < 1e-12);
    assert!(s.poles[0].0.abs() < 1.0);
}

#[test]
fn lqe_is_the_dual_of_lqr() {
    // lqe(A, G, C, Qn, Rn) = lqr(A^T, C^T, G Qn G^T, Rn)^T (python-control's definition).
    let a = mat![[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-0.5, -1.0, -0.2]];
    let g = mat![[0.0], [0.3], [1.0]];
    let c = mat![[1.0, 0.0, 0.0]];
    let qn = mat![[2.0]];
    let rn = mat![[0.1]];
    let e = lqe(
        a.as_ref(),
        g.as_ref(),
        c.as_ref(),
        qn.as_ref(),
        rn.as_ref(),
        None,
    )
    .unwrap();
    assert_eq!(e.status, RiccatiStatus::Ok);
    let gq = &g * &qn * g.transpose();
    let d = lqr(a.transpose(), c.transpose(), gq.as_ref(), rn.as_ref(), None).unwrap();
    assert!((&e.l - d.k.transpose()).norm_l2() < 1e-12);
    // The estimator is stable: eig(A - L C) in the open left half-plane.
    assert!(e.poles.iter().all(|p| p.0 < 0.0));
    // Discrete predictor for a stable A: Schur stable.
    let ad = mat![[0.9, 0.1], [0.0, 0.8]];
    let gd = Mat::<f64>::identity(2, 2);
    let cd = mat![[1.0, 0.0]];
    let k = dlqe(
        ad.as_ref(),
        gd.as_ref(),
        cd.as_ref(),
        gd.as_ref(),
        mat![[1.0]].as_ref(),
        None,
    )
    .unwrap();
    assert_eq!(k.status, RiccatiStatus::Ok);
    assert!(k.poles.iter().all(|p| p.0.hypot(p.1) < 1.0));
}

#[test]
fn lqe_rejects_mismatched_shapes() {
    let e = lqe(
        mat![[0.0, 1.0], [0.0, 0.0]].as_ref(),
        mat![[1.0], [0.0]].as_ref(),
        mat![[1.0, 0.0, 0.0]].as_ref(),
        mat![[1.0]].as_ref(),
        mat![[1.0]].as_ref(),
        None,
    );
    assert!(matches!(
        e,
        Err(agon_synth::SynthError::DimensionMismatch { .. })
    ));
}

/// Issue 7: the regulators minimize a cost, so an indefinite Q (or cost matrix with S)
/// is refused, naming the matrix; care itself keeps accepting it.
#[test]
fn regulators_refuse_indefinite_weights() {
    use agon_synth::SynthError;
    let a = mat![[0.0, 1.0], [0.0, 0.0]];
    let b = mat![[0.0], [1.0]];
    let q_bad = mat![[1.0, 0.0], [0.0, -1.0]];
    let r = mat![[1.0]];
    for res in [
        lqr(a.as_ref(), b.as_ref(), q_bad.as_ref(), r.as_ref(), None),
        dlqr(a.as_ref(), b.as_ref(), q_bad.as_ref(), r.as_ref(), None),
    ] {
        match res {
            Err(SynthError::NotPositiveDefinite {
                what,
                min_eigenvalue,
                ..
            }) => {
                assert_eq!(what, "Q");
                assert!((min_eigenvalue + 1.0).abs() < 1e-12);
            }
            other => panic!("{other:?}"),
        }
    }
    // Q = I, R = 1 are fine alone, but S = [0; 2] makes [[Q, S], [S^T, R]] indefinite
    // (eigenvalues 1, 1 +/- 2).
    let q = Mat::<f64>::identity(2, 2);
    let s = mat![[0.0], [2.0]];
    match lqr(
        a.as_ref(),
        b.as_ref(),
        q.as_ref(),
        r.as_ref(),
        Some(s.as_ref()),
    ) {
        Err(SynthError::NotPositiveDefinite { what, .. }) => assert_eq!(what, "S"),
        other => panic!("{other:?}"),
    }
    // A C^T C weight with rounding (min eigenvalue ~ -1e-17) is accepted.
    let c = mat![[0.1, 0.3]];
    let qc = c.transpose() * &c;
    assert!(lqr(a.as_ref(), b.as_ref(), qc.as_ref(), r.as_ref(), None).is_ok());
    // The estimators: an indefinite process-noise covariance is refused as "Q".
    let cm = mat![[1.0, 0.0]];
    let g = Mat::<f64>::identity(2, 2);
    match lqe(
        a.as_ref(),
        g.as_ref(),
        cm.as_ref(),
        q_bad.as_ref(),
        r.as_ref(),
        None,
    ) {
        Err(SynthError::NotPositiveDefinite { what, .. }) => assert_eq!(what, "Q"),
        other => panic!("{other:?}"),
    }
    match dlqe(
        a.as_ref(),
        g.as_ref(),
        cm.as_ref(),
        q.as_ref(),
        mat![[-1.0]].as_ref(),
        None,
    ) {
        Err(SynthError::NotPositiveDefinite { what, .. }) => assert_eq!(what, "R"),
        other => panic!("{other:?}"),
    }
    // care with the indefinite Q solves (or reports an outcome) without an error.
    assert!(agon_synth::riccati::care(
        a.as_ref(),
        b.as_ref(),
        q_bad.as_ref(),
        r.as_ref(),
        &Default::default()
    )
    .is_ok());
}
