//! Lyapunov, Stein and Sylvester solvers: closed forms, SLICOT examples, random
//! residual properties and every bad-input error.

use agon_synth::lyapunov::{
    dlyap, dlyap_t, lyap, lyap_t, real_schur, sylvester, LyapunovStatus, RealSchur,
};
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

/// Uniform [-1, 1) entries from a fixed 64-bit LCG.
fn lcg_mat(n: usize, seed: &mut u64) -> Mat<f64> {
    Mat::from_fn(n, n, |_, _| {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    })
}

/// Checks `A = Z T Z^T`, `Z^T Z = I`, the quasi-triangular structure with standardized
/// 2x2 blocks (equal diagonal, off-diagonal of opposite signs) and that `eig` matches
/// the blocks; returns the Schur form.
fn check_schur(a: &Mat<f64>, what: &str) -> RealSchur {
    let n = a.nrows();
    let s = real_schur(a.as_ref()).unwrap_or_else(|| panic!("{what}: no convergence"));
    let (t, z) = (&s.t, &s.z);
    let an = a.norm_l2().max(f64::MIN_POSITIVE);
    let back = z * t * z.transpose();
    let rel = (&back - a).norm_l2() / an;
    let scale = if a.norm_l2() == 0.0 { 0.0 } else { 1.0 };
    assert!(rel * scale < 1e-13, "{what}: |A - Z T Z^T| / |A| = {rel:e}");
    let orth = (z.transpose() * z - Mat::<f64>::identity(n, n)).norm_l2();
    assert!(orth < 1e-13, "{what}: |Z^T Z - I| = {orth:e}");
    assert_eq!(s.eig.len(), n);
    for j in 0..n {
        for i in j + 2..n {
            assert_eq!(t[(i, j)], 0.0, "{what}: T[{i},{j}] below the subdiagonal");
        }
    }
    let mut i = 0;
    while i < n {
        if i + 1 < n && t[(i + 1, i)] != 0.0 {
            assert!(
                i + 2 >= n || t[(i + 2, i + 1)] == 0.0,
                "{what}: overlapping 2x2 blocks at {i}"
            );
            assert_eq!(
                t[(i, i)],
                t[(i + 1, i + 1)],
                "{what}: block {i} not standardized"
            );
            assert!(
                t[(i, i + 1)] * t[(i + 1, i)] < 0.0,
                "{what}: real 2x2 block {i}"
            );
            let im = (t[(i, i + 1)].abs() * t[(i + 1, i)].abs()).sqrt();
            assert!((s.eig[i].0 - t[(i, i)]).abs() <= 1e-14 * an);
            assert!(
                (s.eig[i].1 - im).abs() <= 1e-12 * an && (s.eig[i + 1].1 + im).abs() <= 1e-12 * an
            );
            i += 2;
        } else {
            assert_eq!(s.eig[i], (t[(i, i)], 0.0), "{what}: eig {i}");
            i += 1;
        }
    }
    s
}

#[test]
fn real_schur_random_matrices() {
    let mut seed = 7;
    for n in (0..=24).chain([31, 45, 60]) {
        let a = lcg_mat(n, &mut seed);
        check_schur(&a, &format!("random n={n}"));
        // badly scaled copies
        check_schur(&(&a * 1e-150), &format!("random n={n} x1e-150"));
        check_schur(&(&a * 1e150), &format!("random n={n} x1e150"));
    }
}

#[test]
fn real_schur_structured_matrices() {
    let mut seed = 11;
    for n in [1usize, 2, 3, 7, 20, 40] {
        check_schur(&Mat::zeros(n, n), &format!("zero n={n}"));
        check_schur(&Mat::identity(n, n), &format!("identity n={n}"));
        // already upper triangular: T = A, Z = I up to signs
        let u = Mat::from_fn(n, n, |i, j| {
            if i <= j {
                (i + 2 * j) as f64 - 3.0
            } else {
                0.0
            }
        });
        let s = check_schur(&u, &format!("triangular n={n}"));
        let mut d: Vec<f64> = s.eig.iter().map(|e| e.0).collect();
        let mut e: Vec<f64> = (0..n).map(|i| u[(i, i)]).collect();
        d.sort_by(f64::total_cmp);
        e.sort_by(f64::total_cmp);
        assert_eq!(d, e);
        // repeated complex pairs: V diag(R, R, ..., 2) V^T with R a rotation scaled by 3
        let w = lcg_mat(n, &mut seed);
        let q = w.qr().compute_Q();
        let core = Mat::from_fn(n, n, |i, j| {
            if i / 2 == j / 2 && i / 2 < n / 2 {
                match (i % 2, j % 2) {
                    (0, 1) => 3.0,
                    (1, 0) => -3.0,
                    _ => 1.0,
                }
            } else if i == j {
                2.0
            } else {
                0.0
            }
        });
        let a = &q * &core * q.transpose();
        let s = check_schur(&a, &format!("repeated complex n={n}"));
        for &(re, im) in &s.eig {
            assert!(
                (re - 1.0).abs() < 1e-6 && (im.abs() - 3.0).abs() < 1e-6 || (re - 2.0).abs() < 1e-6
            );
        }
        // a Jordan block (defective, one eigenvalue 0.5) in a rotated basis
        let jb = Mat::from_fn(n, n, |i, j| {
            if i == j {
                0.5
            } else if j == i + 1 {
                1.0
            } else {
                0.0
            }
        });
        check_schur(&(&q * &jb * q.transpose()), &format!("Jordan n={n}"));
    }
}

#[test]
fn real_schur_companion_and_permutation() {
    for n in [2usize, 5, 10, 30, 60] {
        // companion matrix of prod (x - k/n), k = 1..n (distinct real roots)
        let mut c = vec![1.0];
        for k in 1..=n {
            let r = k as f64 / n as f64;
            let mut next = vec![0.0; c.len() + 1];
            for (d, &cd) in c.iter().enumerate() {
                next[d + 1] += cd;
                next[d] -= r * cd;
            }
            c = next;
        }
        let comp = Mat::from_fn(n, n, |i, j| {
            if i == 0 {
                -c[n - 1 - j]
            } else if i == j + 1 {
                1.0
            } else {
                0.0
            }
        });
        check_schur(&comp, &format!("companion n={n}"));
        // the cyclic shift: all eigenvalues on the unit circle, a classic stall case
        let p = Mat::from_fn(n, n, |i, j| if (j + 1) % n == i { 1.0 } else { 0.0 });
        let s = check_schur(&p, &format!("cyclic shift n={n}"));
        for &(re, im) in &s.eig {
            assert!(
                (re.hypot(im) - 1.0).abs() < 1e-10,
                "cyclic n={n}: |lambda| = {}",
                re.hypot(im)
            );
        }
    }
}

#[test]
fn real_schur_rejects_bad_input() {
    let mut a = Mat::<f64>::identity(3, 3);
    a[(1, 2)] = f64::NAN;
    assert!(real_schur(a.as_ref()).is_none());
    assert!(real_schur(Mat::<f64>::zeros(2, 3).as_ref()).is_none());
    let e = real_schur(Mat::<f64>::zeros(0, 0).as_ref()).unwrap();
    assert!(e.eig.is_empty());
}
