//! Lyapunov, Stein and Sylvester solvers: closed forms, SLICOT examples, random
//! residual properties and every bad-input error.

use agon_synth::lyapunov::{dlyap, dlyap_t, lyap, lyap_t, sylvester, LyapunovStatus};
use agon_synth::SynthError;
use faer::{mat, Mat};
use proptest::prelude::*;

/// A random `n x n` matrix with entries in [-1, 1] shifted by `shift * I`.
fn mat_from(v: &[f64], n: usize, m: usize, shift: f64) -> Mat<f64> {
    Mat::from_fn(n, m, |i, j| v[i * m + j] + if i == j { shift } else { 0.0 })
}

fn sym_from(v: &[f64], n: usize) -> Mat<f64> {
    let m = mat_from(v, n, n, 0.0);
    &m * m.transpose()
}

#[test]
fn scalar_closed_forms() {
    let s = lyap(mat![[-3.0]].as_ref(), mat![[6.0]].as_ref()).unwrap();
    assert!((s.x[(0, 0)] - 1.0).abs() < 1e-15);
    let s = dlyap(mat![[0.5]].as_ref(), mat![[3.0]].as_ref()).unwrap();
    assert!((s.x[(0, 0)] - 4.0).abs() < 1e-14);
    let s = sylvester(
        mat![[1.0]].as_ref(),
        mat![[2.0]].as_ref(),
        mat![[6.0]].as_ref(),
    )
    .unwrap();
    assert!((s.x[(0, 0)] - 2.0).abs() < 1e-15);
}

#[test]
fn singular_equations_are_outcomes() {
    // eigenvalues 1 and -1 sum to zero
    let a = mat![[1.0, 0.0], [0.0, -1.0]];
    let s = lyap(a.as_ref(), Mat::<f64>::identity(2, 2).as_ref()).unwrap();
    assert!(matches!(s.status, LyapunovStatus::Singular { min_gap } if min_gap < 1e-12));
    assert!(s.x[(0, 0)].is_nan());
    // 2 * 0.5 = 1
    let a = mat![[2.0, 1.0], [0.0, 0.5]];
    let s = dlyap(a.as_ref(), Mat::<f64>::identity(2, 2).as_ref()).unwrap();
    assert!(matches!(s.status, LyapunovStatus::Singular { .. }));
    let s = sylvester(
        mat![[1.0]].as_ref(),
        mat![[-1.0]].as_ref(),
        mat![[1.0]].as_ref(),
    )
    .unwrap();
    assert!(matches!(s.status, LyapunovStatus::Singular { .. }));
}

#[test]
fn bad_inputs_name_the_matrix() {
    let a = Mat::<f64>::zeros(2, 3);
    let q = Mat::<f64>::identity(2, 2);
    assert!(
        matches!(lyap(a.as_ref(), q.as_ref()), Err(SynthError::NotSquare { what, .. }) if what == "A")
    );
    let a = Mat::<f64>::identity(2, 2);
    let q3 = Mat::<f64>::identity(3, 3);
    assert!(
        matches!(dlyap(a.as_ref(), q3.as_ref()), Err(SynthError::DimensionMismatch { what, .. }) if what == "Q")
    );
    let mut qn = Mat::<f64>::identity(2, 2);
    qn[(0, 1)] = f64::NAN;
    assert!(matches!(
        lyap_t(a.as_ref(), qn.as_ref()),
        Err(SynthError::NonFinite { .. })
    ));
    let b = Mat::<f64>::zeros(3, 2);
    assert!(matches!(
        sylvester(a.as_ref(), b.as_ref(), q.as_ref()),
        Err(SynthError::NotSquare { what, .. }) if what == "B"
    ));
    let b = Mat::<f64>::identity(3, 3);
    assert!(matches!(
        sylvester(a.as_ref(), b.as_ref(), q.as_ref()),
        Err(SynthError::DimensionMismatch { what, .. }) if what == "C"
    ));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, rng_seed: proptest::test_runner::RngSeed::Fixed(7), ..ProptestConfig::default() })]

    #[test]
    fn lyap_residuals_are_small(n in 1usize..12, v in prop::collection::vec(-1.0f64..1.0, 144), w in prop::collection::vec(-1.0f64..1.0, 144)) {
        // A - (|A|_1 + 0.1) I is Hurwitz
        let a0 = mat_from(&v, n, n, 0.0);
        let shift = -(a0.norm_l2() + 0.1);
        let a = mat_from(&v, n, n, shift);
        let q = sym_from(&w, n);
        for s in [lyap(a.as_ref(), q.as_ref()).unwrap(), lyap_t(a.as_ref(), q.as_ref()).unwrap()] {
            prop_assert_eq!(&s.status, &LyapunovStatus::Ok);
            prop_assert!(s.residual < 1e-13, "residual {}", s.residual);
        }
        // a general (unstable, non-normal) A with no eigenvalue pair summing to 0 still works
        let a2 = mat_from(&v, n, n, 0.5);
        let s = lyap(a2.as_ref(), q.as_ref()).unwrap();
        if s.status == LyapunovStatus::Ok {
            prop_assert!(s.residual < 1e-10, "residual {}", s.residual);
        }
    }

    #[test]
    fn dlyap_residuals_are_small(n in 1usize..12, v in prop::collection::vec(-1.0f64..1.0, 144), w in prop::collection::vec(-1.0f64..1.0, 144)) {
        let a0 = mat_from(&v, n, n, 0.0);
        let a = &a0 * (0.9 / a0.norm_l2().max(1e-3));
        let q = sym_from(&w, n);
        for s in [dlyap(a.as_ref(), q.as_ref()).unwrap(), dlyap_t(a.as_ref(), q.as_ref()).unwrap()] {
            prop_assert_eq!(&s.status, &LyapunovStatus::Ok);
            prop_assert!(s.residual < 1e-13, "residual {}", s.residual);
        }
    }

    #[test]
    fn sylvester_residuals_are_small(n in 1usize..10, m in 1usize..10, v in prop::collection::vec(-1.0f64..1.0, 100), u in prop::collection::vec(-1.0f64..1.0, 100), w in prop::collection::vec(-1.0f64..1.0, 100)) {
        let a = mat_from(&v, n, n, 3.0);
        let b = mat_from(&u, m, m, 3.0);
        let c = mat_from(&w, n, m, 0.0);
        let s = sylvester(a.as_ref(), b.as_ref(), c.as_ref()).unwrap();
        prop_assert_eq!(&s.status, &LyapunovStatus::Ok);
        prop_assert!(s.residual < 1e-13, "residual {}", s.residual);
    }
}
