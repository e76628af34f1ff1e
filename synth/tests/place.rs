//! Pole placement: reference values (with provenance), outcomes, bad input, properties.

use agon_synth::observer::decentralized::disturbance_observer_gains;
use agon_synth::place::{acker, place, place_observer, PlaceStatus};
use agon_synth::SynthError;
use faer::{mat, Mat};
use proptest::prelude::*;

fn rows(r: &[&[f64]]) -> Mat<f64> {
    Mat::from_fn(r.len(), r[0].len(), |i, j| r[i][j])
}

fn reals(p: &[f64]) -> Vec<(f64, f64)> {
    p.iter().map(|&x| (x, 0.0)).collect()
}

/// Ogata, Modern Control Engineering (5th ed.), Example 10-1: K = [199, 55, 8].
#[test]
fn ogata_example_10_1_place_and_acker() {
    let a = mat![[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, -5.0, -6.0]];
    let b = mat![[0.0], [0.0], [1.0]];
    let poles = [(-2.0, 4.0), (-2.0, -4.0), (-10.0, 0.0)];
    for s in [
        place(a.as_ref(), b.as_ref(), &poles).unwrap(),
        acker(a.as_ref(), b.as_ref(), &poles).unwrap(),
    ] {
        assert_eq!(s.status, PlaceStatus::Placed, "{}", s.method);
        for (j, k) in [199.0, 55.0, 8.0].iter().enumerate() {
            assert!((s.k[(0, j)] - k).abs() < 1e-9, "{}: {:?}", s.method, s.k);
        }
        assert!(
            s.max_pole_error < 1e-12,
            "{}: {}",
            s.method,
            s.max_pole_error
        );
    }
}

/// docs/experiments.md Y11 / [Y97] 3.2: r = 0.01 m, J = 1e-6 kg m^2, poles -20, -30, -50
/// give k = (100, 3100, -3).
#[test]
fn y11_thesis_observer_gains() {
    let g =
        disturbance_observer_gains(0.01, 1e-6, [(-20.0, 0.0), (-30.0, 0.0), (-50.0, 0.0)]).unwrap();
    assert!((g.k1 - 100.0).abs() < 1e-9);
    assert!((g.k2 - 3100.0).abs() < 1e-9);
    assert!((g.k3 + 3.0).abs() < 1e-9);
    assert!(
        g.closed_form_discrepancy < 1e-9,
        "{}",
        g.closed_form_discrepancy
    );
    assert!(g.max_pole_error < 1e-9, "{}", g.max_pole_error);
    // The numerical route alone gives the same gains.
    let s = place_observer(g.a.as_ref(), g.c.as_ref(), &reals(&[-20.0, -30.0, -50.0])).unwrap();
    for (i, k) in [100.0, 3100.0, -3.0].iter().enumerate() {
        assert!(
            (s.l[(i, 0)] - k).abs() < 1e-9 * k.abs().max(1.0),
            "{:?}",
            s.l
        );
    }
}

#[test]
fn decentralized_observer_complex_poles() {
    let g = disturbance_observer_gains(0.02, 2e-6, [(-40.0, 30.0), (-60.0, 0.0), (-40.0, -30.0)])
        .unwrap();
    // (s + 60)(s^2 + 80 s + 2500) = s^3 + 140 s^2 + 7300 s + 150000
    assert!((g.k1 - 140.0).abs() < 1e-9 && (g.k2 - 7300.0).abs() < 1e-9);
    assert!((g.k3 + 150000.0 * 2e-6 / 0.02).abs() < 1e-9);
    assert!(g.closed_form_discrepancy < 1e-9 && g.max_pole_error < 1e-9);
}

#[test]
fn decentralized_observer_bad_input() {
    let p = [(-20.0, 0.0), (-30.0, 0.0), (-50.0, 0.0)];
    assert!(matches!(
        disturbance_observer_gains(0.0, 1e-6, p),
        Err(SynthError::OutOfRange { .. })
    ));
    assert!(matches!(
        disturbance_observer_gains(0.01, f64::NAN, p),
        Err(SynthError::OutOfRange { .. })
    ));
    let unpaired = [(-20.0, 1.0), (-30.0, 0.0), (-50.0, 0.0)];
    assert!(matches!(
        disturbance_observer_gains(0.01, 1e-6, unpaired),
        Err(SynthError::OutOfRange { .. })
    ));
}

fn scipy_real_a() -> Mat<f64> {
    rows(&[
        &[1.380, -0.2077, 6.715, -5.676],
        &[-0.5814, -4.290, 0.0, 0.6750],
        &[1.067, 4.273, -6.654, 5.893],
        &[0.0480, 4.273, 1.343, -2.104],
    ])
}

fn scipy_real_b() -> Mat<f64> {
    rows(&[&[0.0, 5.679], &[1.136, 1.136], &[0.0, 0.0], &[-3.146, 0.0]])
}

/// SciPy `signal/tests/test_ltisys.py::TestPlacePoles::test_real` (KNV85 Sec. 4, example 1).
#[test]
fn scipy_test_real_knv() {
    let s = place(
        scipy_real_a().as_ref(),
        scipy_real_b().as_ref(),
        &reals(&[-0.2, -0.5, -5.0566, -8.6659]),
    )
    .unwrap();
    assert_eq!(s.status, PlaceStatus::Placed);
    assert_eq!(s.method, "KNV0");
    assert!(s.max_pole_error < 1e-8, "{}", s.max_pole_error);
    println!(
        "scipy test_real: error {:e}, cond {:?}, sweeps {}",
        s.max_pole_error, s.eigenvector_condition, s.iterations
    );
}

/// SciPy `test_real`, the repeated poles (2, 2, 3, 3) with rank B = 2.
#[test]
fn scipy_test_real_repeated_poles() {
    let s = place(
        scipy_real_a().as_ref(),
        scipy_real_b().as_ref(),
        &reals(&[2.0, 2.0, 3.0, 3.0]),
    )
    .unwrap();
    assert_eq!(s.status, PlaceStatus::Placed);
    assert_eq!(s.method, "KNV0");
    assert!(s.max_pole_error < 1e-8, "{}", s.max_pole_error);
    println!("repeated (2,2,3,3): error {:e}", s.max_pole_error);
}

fn jaulin_car() -> (Mat<f64>, Mat<f64>) {
    let mut a = Mat::<f64>::zeros(4, 4);
    a[(0, 1)] = 7.0;
    a[(1, 3)] = 7.0 / 3.0;
    let b = rows(&[&[0.0, 0.0], &[0.0, 0.0], &[1.0, 0.0], &[0.0, 1.0]]);
    (a, b)
}

/// SciPy `test_complex1`: the linearized car of L. Jaulin, Automatique pour la robotique,
/// pp. 184-185, with P = (-3, -1, -2 - i, -2 + i).
#[test]
fn scipy_test_complex1_car() {
    let (a, b) = jaulin_car();
    let s = place(
        a.as_ref(),
        b.as_ref(),
        &[(-3.0, 0.0), (-1.0, 0.0), (-2.0, -1.0), (-2.0, 1.0)],
    )
    .unwrap();
    assert_eq!(s.status, PlaceStatus::Placed);
    assert!(s.max_pole_error < 1e-8, "{}", s.max_pole_error);
    println!("jaulin car: error {:e}", s.max_pole_error);
}

/// SciPy `test_complex1`, the 6x6 / 5-input Monte-Carlo case with three complex pairs.
#[test]
fn scipy_test_complex1_monte_carlo_6x6() {
    let av = [
        -2148., -2902., -2267., -598., -1722., -1829., -165., -283., -2546., -167., -754., -2285.,
        -543., -1700., -584., -2978., -925., -1300., -1583., -984., -386., -2650., -764., -897.,
        -517., -1598., 2., -1709., -291., -338., -153., -1804., -1106., -1168., -867., -2297.,
    ];
    let bv = [
        -108., -374., -524., -1285., -1232., -161., -1204., -672., -637., -15., -483., -23., -931.,
        -780., -1245., -1129., -1290., -1502., -952., -1374., -62., -964., -930., -939., -792.,
        -756., -1437., -491., -1543., -686.,
    ];
    let a = Mat::from_fn(6, 6, |i, j| av[6 * i + j]);
    let b = Mat::from_fn(6, 5, |i, j| bv[5 * i + j]);
    let p = [
        (-25.0, -29.0),
        (-25.0, 29.0),
        (31.0, -42.0),
        (31.0, 42.0),
        (33.0, -41.0),
        (33.0, 41.0),
    ];
    let s = place(a.as_ref(), b.as_ref(), &p).unwrap();
    assert_eq!(s.status, PlaceStatus::Placed);
    assert!(s.max_pole_error < 1e-8, "{}", s.max_pole_error);
    println!(
        "6x6 monte carlo: error {:e}, method {}",
        s.max_pole_error, s.method
    );
}

/// SciPy `test_complex1`, the 5x5 case with one real pole and two complex pairs.
#[test]
fn scipy_test_complex1_5x5() {
    let av = [
        0.,
        7.,
        0.,
        0.,
        0.,
        0.,
        0.,
        7. / 3.,
        0.,
        0.,
        0.,
        0.,
        0.,
        0.,
        0.,
        0.,
        0.,
        0.,
        0.,
        5.,
        0.,
        0.,
        0.,
        0.,
        9.,
    ];
    let bv = [0., 0., 0., 0., 1., 0., 0., 1., 2., 3.];
    let a = Mat::from_fn(5, 5, |i, j| av[5 * i + j]);
    let b = Mat::from_fn(5, 2, |i, j| bv[2 * i + j]);
    for p in [
        vec![
            (-2.0, 0.0),
            (-3.0, 1.0),
            (-3.0, -1.0),
            (-1.0, 1.0),
            (-1.0, -1.0),
        ],
        vec![
            (-2.0, 0.0),
            (-3.0, 0.0),
            (-4.0, 0.0),
            (-1.0, 1.0),
            (-1.0, -1.0),
        ],
    ] {
        let s = place(a.as_ref(), b.as_ref(), &p).unwrap();
        assert_eq!(s.status, PlaceStatus::Placed);
        assert!(s.max_pole_error < 1e-8, "{}", s.max_pole_error);
        println!("5x5: error {:e}", s.max_pole_error);
    }
}

/// SciPy `test_tricky_B`: square full-rank B (X = I) and a single column of it.
#[test]
fn scipy_test_tricky_b() {
    let a = scipy_real_a();
    let b = rows(&[
        &[0.0, 5.679, 1.136, 1.136],
        &[0.0, 0.0, -3.146, 0.0],
        &[1.0, 2.0, 3.0, 4.0],
        &[5.0, 6.0, 7.0, 8.0],
    ]);
    for p in [
        reals(&[-0.2, -0.5, -5.0566, -8.6659]),
        vec![(-2.0, 1.0), (-2.0, -1.0), (-3.0, 0.0), (-2.0, 0.0)],
    ] {
        let s = place(a.as_ref(), b.as_ref(), &p).unwrap();
        assert_eq!((s.status.clone(), s.iterations), (PlaceStatus::Placed, 0));
        assert!(s.max_pole_error < 1e-8, "{}", s.max_pole_error);
    }
    let b1 = b.as_ref().subcols(0, 1).to_owned();
    let s = place(
        a.as_ref(),
        b1.as_ref(),
        &[(-2.0, 1.0), (-2.0, -1.0), (-3.0, 0.0), (-2.0, 0.0)],
    )
    .unwrap();
    assert_eq!(s.status, PlaceStatus::Placed);
    assert!(s.max_pole_error < 1e-8, "{}", s.max_pole_error);
}

/// A double pole with a single input is fine (the gain is unique), and a triple pole
/// with rank B = 2 goes through the single-input reduction.
#[test]
fn repeated_poles_beyond_rank_b() {
    let a = mat![[0.0, 1.0], [0.0, 0.0]];
    let b = mat![[0.0], [1.0]];
    let s = place(a.as_ref(), b.as_ref(), &reals(&[-1.0, -1.0])).unwrap();
    assert_eq!(s.status, PlaceStatus::Placed);
    assert!((s.k[(0, 0)] - 1.0).abs() < 1e-12 && (s.k[(0, 1)] - 2.0).abs() < 1e-12);
    // 3 states, 2 inputs, triple pole.
    let a = mat![[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 2.0, 3.0]];
    let b = mat![[0.0, 1.0], [0.0, 0.0], [1.0, 0.0]];
    let s = place(a.as_ref(), b.as_ref(), &reals(&[-2.0, -2.0, -2.0])).unwrap();
    assert_eq!(s.status, PlaceStatus::Placed, "{}", s.method);
    // a triple eigenvalue of a Jordan block is computed to ~eps^(1/3)
    assert!(s.max_pole_error < 1e-4, "{}", s.max_pole_error);
    println!(
        "triple pole via B g: error {:e}, method {}",
        s.max_pole_error, s.method
    );
}

/// A pole multiplicity beyond rank B where no plain reduction `(A, B g)` is controllable
/// (a non-cyclic A) is reached by Heymann's `K = F + g k`: placed, one Jordan block.
#[test]
fn multiplicity_beyond_rank_b_by_heymann_reduction() {
    let a = Mat::<f64>::zeros(3, 3);
    let b = mat![[1.0, 0.0], [0.0, 1.0], [1.0, 1.0]];
    // rank B = 2 < 3 = n: (0, B) is not controllable: outcome Uncontrollable.
    let s = place(a.as_ref(), b.as_ref(), &reals(&[-1.0, -1.0, -1.0])).unwrap();
    assert!(
        matches!(s.status, PlaceStatus::Uncontrollable { .. }),
        "{:?}",
        s.status
    );
    // A = diag(1, 1, 2) with B of rank 2 is controllable; the eigenvalue 1 has geometric
    // multiplicity 2, so no (A, B g) is controllable, but (A - B F, B g) is for almost
    // every F: the triple pole is placed.
    let a = mat![[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 2.0]];
    let b = mat![[1.0, 0.0], [0.0, 1.0], [1.0, 1.0]];
    let s = place(a.as_ref(), b.as_ref(), &reals(&[-1.0, -1.0, -1.0])).unwrap();
    assert_eq!(s.status, PlaceStatus::Placed, "{}", s.method);
    // a triple pole is held to PLACE_TOL^(1/3) = 1e-2
    assert!((s.pole_tolerance - 1e-2).abs() < 1e-12);
    assert!(s.max_pole_error <= 1e-2, "{}", s.max_pole_error);
    // issue 7: A = [[0,1,0],[0,0,0],[0,0,0]], B = [e2, e3], triple pole -1; the issue's
    // K = [[1, 2, 0], [0, 0, 1]] shows it is placeable.
    let a = mat![[0.0, 1.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]];
    let b = mat![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
    let k_issue = mat![[1.0, 2.0, 0.0], [0.0, 0.0, 1.0]];
    let ev = (&a - &b * &k_issue).eigenvalues().unwrap();
    // a Jordan block of size 3: computed eigenvalues split by ~eps^(1/3)
    assert!(ev
        .iter()
        .all(|z: &faer::c64| (z.re + 1.0).abs() < 1e-4 && z.im.abs() < 1e-4));
    let s = place(a.as_ref(), b.as_ref(), &reals(&[-1.0, -1.0, -1.0])).unwrap();
    assert_eq!(s.status, PlaceStatus::Placed, "{}", s.method);
    assert!(s.max_pole_error <= 1e-2, "{}", s.max_pole_error);
    println!(
        "issue 7 triple pole: error {:e}, method {}",
        s.max_pole_error, s.method
    );
}

/// A deterministic Gaussian-like random matrix (sum of 4 uniforms, LCG).
fn pseudo_random(n: usize, m: usize, seed: &mut u64) -> Mat<f64> {
    Mat::from_fn(n, m, |_, _| {
        (0..4)
            .map(|_| {
                *seed = seed
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                (*seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            })
            .sum::<f64>()
    })
}

/// Issue 7: a random single-input system of order 10 or 30 came back "ok" with a pole
/// error of 13.2 or 3.5e20. Whatever the accuracy reached, the status must agree with it:
/// `Placed` only within the tolerance, else `Inaccurate` carrying the error.
#[test]
fn single_input_status_is_honest() {
    let mut seed = 7;
    for n in [10, 20, 30] {
        let a = pseudo_random(n, n, &mut seed);
        let b = pseudo_random(n, 1, &mut seed);
        let poles: Vec<(f64, f64)> = (0..n).map(|i| (-1.0 - i as f64, 0.0)).collect();
        let s = place(a.as_ref(), b.as_ref(), &poles).unwrap();
        println!(
            "n = {n}: error {:e}, status {:?}",
            s.max_pole_error, s.status
        );
        match &s.status {
            PlaceStatus::Placed => assert!(s.max_pole_error <= s.pole_tolerance),
            PlaceStatus::Inaccurate {
                max_pole_error,
                tolerance,
            } => {
                assert!(*max_pole_error > *tolerance);
                assert_eq!(*max_pole_error, s.max_pole_error);
            }
            other => panic!("n = {n}: {other:?}"),
        }
    }
    // n = 30 with poles -1..-30 cannot be had from one input in double precision.
    assert!(matches!(
        place(
            pseudo_random(30, 30, &mut seed).as_ref(),
            pseudo_random(30, 1, &mut seed).as_ref(),
            &(0..30).map(|i| (-1.0 - i as f64, 0.0)).collect::<Vec<_>>()
        )
        .unwrap()
        .status,
        PlaceStatus::Inaccurate { .. }
    ));
}

#[test]
fn uncontrollable_system_is_an_outcome() {
    // The mode +1 is not actuated.
    let a = mat![[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -2.0, -3.0]];
    let b = mat![[0.0], [0.0], [1.0]];
    let s = place(a.as_ref(), b.as_ref(), &reals(&[-1.0, -2.0, -3.0])).unwrap();
    match &s.status {
        PlaceStatus::Uncontrollable {
            fixed_modes,
            controllable_dim,
        } => {
            assert_eq!(*controllable_dim, 2);
            assert_eq!(fixed_modes.len(), 1);
            assert!((fixed_modes[0].0 - 1.0).abs() < 1e-12);
        }
        other => panic!("expected Uncontrollable, got {other:?}"),
    }
    assert!(s.k.norm_l2() == 0.0);
    // SciPy test_errors: ones(4, 4), ones(4, 2) is uncontrollable.
    let s = place(
        Mat::<f64>::ones(4, 4).as_ref(),
        Mat::<f64>::ones(4, 2).as_ref(),
        &reals(&[1.0, 2.0, 3.0, 4.0]),
    )
    .unwrap();
    assert!(matches!(s.status, PlaceStatus::Uncontrollable { .. }));
    // the observer dual: velocity-only measurement of a double integrator
    let a = mat![[0.0, 1.0], [0.0, 0.0]];
    let c = mat![[0.0, 1.0]];
    let o = place_observer(a.as_ref(), c.as_ref(), &reals(&[-1.0, -2.0])).unwrap();
    assert!(matches!(o.status, PlaceStatus::Uncontrollable { .. }));
}

#[test]
fn bad_input_errors() {
    let (a, b) = jaulin_car();
    let p4 = reals(&[-1.0, -2.0, -3.0, -4.0]);
    let non_square = Mat::<f64>::zeros(4, 3);
    assert!(matches!(
        place(non_square.as_ref(), b.as_ref(), &p4),
        Err(SynthError::NotSquare { .. })
    ));
    let b3 = b.as_ref().subrows(0, 3).to_owned();
    assert!(matches!(
        place(a.as_ref(), b3.as_ref(), &p4),
        Err(SynthError::DimensionMismatch { .. })
    ));
    // SciPy test_errors: a complex pole without its conjugate.
    let unpaired = [(-2.0, 1.0), (-2.0, -1.0), (-2.0, 3.0), (-2.0, 0.0)];
    assert!(matches!(
        place(a.as_ref(), b.as_ref(), &unpaired),
        Err(SynthError::OutOfRange { .. })
    ));
    assert!(matches!(
        place(a.as_ref(), b.as_ref(), &p4[..3]),
        Err(SynthError::DimensionMismatch { .. })
    ));
    let mut p5 = p4.clone();
    p5.push((-5.0, 0.0));
    assert!(matches!(
        place(a.as_ref(), b.as_ref(), &p5),
        Err(SynthError::DimensionMismatch { .. })
    ));
    let nan_pole = [(-1.0, 0.0), (f64::NAN, 0.0), (-3.0, 0.0), (-4.0, 0.0)];
    assert!(matches!(
        place(a.as_ref(), b.as_ref(), &nan_pole),
        Err(SynthError::NonFinite { .. })
    ));
    let mut a_nan = a.clone();
    a_nan[(1, 2)] = f64::INFINITY;
    assert!(matches!(
        place(a_nan.as_ref(), b.as_ref(), &p4),
        Err(SynthError::NonFinite { .. })
    ));
    assert!(matches!(
        acker(a.as_ref(), b.as_ref(), &p4),
        Err(SynthError::DimensionMismatch { .. })
    ));
    let c_bad = Mat::<f64>::zeros(1, 3);
    assert!(matches!(
        place_observer(a.as_ref(), c_bad.as_ref(), &p4),
        Err(SynthError::DimensionMismatch { .. })
    ));
}

/// Random controllable `(A, B)` from a seeded generator; poles in conjugate pairs.
fn system_strategy() -> impl Strategy<Value = (Mat<f64>, Mat<f64>, Vec<(f64, f64)>)> {
    (1usize..=6, 1usize..=3)
        .prop_flat_map(|(n, m)| {
            let m = m.min(n);
            (
                prop::collection::vec(-2.0f64..2.0, n * n),
                prop::collection::vec(-2.0f64..2.0, n * m),
                prop::collection::vec((-5.0f64..-0.5, 0.0f64..3.0, any::<bool>()), n),
                Just((n, m)),
            )
        })
        .prop_map(|(av, bv, pv, (n, m))| {
            let a = Mat::from_fn(n, n, |i, j| av[n * i + j]);
            let b = Mat::from_fn(n, m, |i, j| bv[m * i + j]);
            let mut poles = Vec::with_capacity(n);
            let mut k = 0;
            while poles.len() < n {
                let (re, im, complex) = pv[k];
                k += 1;
                if complex && poles.len() + 2 <= n && im > 0.1 {
                    poles.push((re, im));
                    poles.push((re, -im));
                } else {
                    poles.push((re, 0.0));
                }
            }
            (a, b, poles)
        })
}

/// Condition number of the eigenvector matrix of `m` (unit columns).
fn eigenvector_condition(m: &Mat<f64>) -> f64 {
    let e = m.eigen().unwrap();
    let u = e.U();
    let mut x = u.to_owned();
    for j in 0..x.ncols() {
        let nrm = x.col(j).norm_l2();
        for i in 0..x.nrows() {
            x[(i, j)] /= faer::c64::new(nrm, 0.0);
        }
    }
    let sv = x.singular_values().unwrap();
    sv[0] / sv[sv.len() - 1]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, rng_seed: proptest::test_runner::RngSeed::Fixed(0x5eed), ..ProptestConfig::default() })]
    #[test]
    fn random_controllable_systems_are_placed((a, b, poles) in system_strategy()) {
        let s = place(a.as_ref(), b.as_ref(), &poles).unwrap();
        // Random Gaussian-like pairs are controllable almost surely; skip the rare miss.
        prop_assume!(!matches!(s.status, PlaceStatus::Uncontrollable { .. }));
        // "Placed" exactly when every pole is within its tolerance.
        match &s.status {
            PlaceStatus::Placed => prop_assert!(s.max_pole_error <= s.pole_tolerance),
            PlaceStatus::Inaccurate { max_pole_error, .. } => {
                prop_assert!(*max_pole_error > 1e-6);
            }
            other => prop_assert!(false, "{:?}", other),
        }
        // 1e-6 relative, unless the closed-loop eigenproblem itself is ill-conditioned:
        // then the bound is the first-order perturbation bound kappa(X) eps |A - B K|.
        let acl = &a - &b * &s.k;
        let kappa = eigenvector_condition(&acl);
        let bound = 1e-6_f64.max(100.0 * kappa * f64::EPSILON * acl.norm_l2());
        prop_assert!(
            s.max_pole_error < bound,
            "error {} > {} (kappa {}) method {} poles {:?}", s.max_pole_error, bound, kappa, s.method, poles
        );
    }
}
