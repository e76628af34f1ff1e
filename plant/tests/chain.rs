//! Tests of `agon_plant::chain`: identities of natural systems (docs/models.md 1) on the
//! presets, the URDF fixture and random chains; closed forms; bad input.

#![allow(clippy::unwrap_used, clippy::panic)] // tests may unwrap and panic
use std::path::PathBuf;

use agon_plant::chain::{
    planar_2link, planar_2link_with_tip, ta81_arm, ta81_arm_with_task_map, FramePointMap, Joint,
    JointKind, Link, SerialChain, Ta81TaskMap,
};
use agon_plant::{NaturalSystem, OutputMap, PlantError, Terms};
use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, Vector3};
use proptest::prelude::*;

// ---------------------------------------------------------------- helpers

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn urdf_arm() -> SerialChain {
    SerialChain::from_urdf_file(&fixture("ta81_arm.urdf")).unwrap()
}

fn mass(s: &dyn NaturalSystem, q: &[f64]) -> DMatrix<f64> {
    let n = s.nq();
    let mut m = DMatrix::zeros(n, n);
    s.mass_matrix(q, &mut m).unwrap();
    m
}

fn coriolis(s: &dyn NaturalSystem, q: &[f64], qd: &[f64]) -> DMatrix<f64> {
    let n = s.nq();
    let mut c = DMatrix::zeros(n, n);
    s.coriolis_matrix(q, qd, &mut c).unwrap();
    c
}

fn mdot(s: &dyn NaturalSystem, q: &[f64], qd: &[f64]) -> DMatrix<f64> {
    let n = s.nq();
    let mut m = DMatrix::zeros(n, n);
    s.mass_matrix_dot(q, qd, &mut m).unwrap();
    m
}

fn grav(s: &dyn NaturalSystem, q: &[f64]) -> DVector<f64> {
    let mut g = DVector::zeros(s.nq());
    s.gravity(q, &mut g).unwrap();
    g
}

fn invdyn(s: &dyn NaturalSystem, q: &[f64], qd: &[f64], qdd: &[f64]) -> DVector<f64> {
    let mut t = DVector::zeros(s.nq());
    s.inverse_dynamics(q, qd, qdd, &mut t).unwrap();
    t
}

/// `q + h e_k`.
fn bump(q: &[f64], k: usize, h: f64) -> Vec<f64> {
    let mut v = q.to_vec();
    v[k] += h;
    v
}

/// `q + h v`.
fn along(q: &[f64], v: &[f64], h: f64) -> Vec<f64> {
    q.iter().zip(v).map(|(a, b)| a + h * b).collect()
}

/// Central finite difference of `M` along `e_k`.
fn fd_dm(s: &dyn NaturalSystem, q: &[f64], k: usize, h: f64) -> DMatrix<f64> {
    (mass(s, &bump(q, k, h)) - mass(s, &bump(q, k, -h))) / (2.0 * h)
}

/// Absolute tolerance scaled by the size of the reference.
fn close(a: &DMatrix<f64>, b: &DMatrix<f64>, rel: f64) -> bool {
    let scale = 1.0 + b.amax().max(a.amax());
    (a - b).amax() <= rel * scale
}

fn closev(a: &DVector<f64>, b: &DVector<f64>, rel: f64) -> bool {
    let scale = 1.0 + b.amax().max(a.amax());
    (a - b).amax() <= rel * scale
}

/// All identities of docs/models.md 1 at one state.
fn check_identities(s: &dyn NaturalSystem, q: &[f64], qd: &[f64], qdd: &[f64]) {
    let n = s.nq();
    let m = mass(s, q);
    let c = coriolis(s, q, qd);
    let md = mdot(s, q, qd);
    let g = grav(s, q);
    let qdv = DVector::from_column_slice(qd);
    let qddv = DVector::from_column_slice(qdd);

    // M symmetric positive definite.
    assert!(close(&m, &m.transpose(), 1e-12), "M not symmetric: {m}");
    assert!(m.clone().cholesky().is_some(), "M not PD: {m}");
    // C(q, 0) = 0.
    let c0 = coriolis(s, q, &vec![0.0; n]);
    assert!(c0.amax() == 0.0, "C(q,0) = {c0}");
    // Mdot = C + C^T.
    assert!(close(&md, &(&c + c.transpose()), 1e-10), "Mdot != C + C^T");
    // x^T (Mdot - 2C) x = 0 for x = qd and x = qdd.
    let skew = &md - &c * 2.0;
    for x in [&qdv, &qddv] {
        let v = (x.transpose() * &skew * x)[(0, 0)];
        assert!(v.abs() <= 1e-10 * (1.0 + skew.amax()) * (1.0 + x.norm_squared()));
    }
    // C qd = ID(q, qd, 0) - g.
    let vp = invdyn(s, q, qd, &vec![0.0; n]) - &g;
    assert!(closev(&(&c * &qdv), &vp, 1e-10), "C qd != ID(q,qd,0) - g");
    // ID(q, qd, qdd) = M qdd + C qd + g.
    let tau = invdyn(s, q, qd, qdd);
    assert!(closev(&tau, &(&m * &qddv + &c * &qdv + &g), 1e-10));
    // 1/2 qd^T M qd = kinetic_energy.
    let t = 0.5 * (qdv.transpose() * &m * &qdv)[(0, 0)];
    let ke = s.kinetic_energy(q, qd).unwrap();
    assert!((t - ke).abs() <= 1e-10 * (1.0 + ke.abs()), "{t} vs {ke}");
    // g = dV/dq by central differences (h = 1e-6, error O(h^2) + roundoff).
    let h = 1e-6;
    let fd_g = DVector::from_fn(n, |k, _| {
        (s.potential_energy(&bump(q, k, h)).unwrap() - s.potential_energy(&bump(q, k, -h)).unwrap())
            / (2.0 * h)
    });
    assert!(closev(&g, &fd_g, 1e-6), "g {g} vs FD {fd_g}");
    // Mdot = d/dt M along qd, central differences.
    let h = 1e-6;
    let fd_md = (mass(s, &along(q, qd, h)) - mass(s, &along(q, qd, -h))) / (2.0 * h);
    assert!(close(&md, &fd_md, 1e-6 * (1.0 + qdv.amax())), "Mdot vs FD");
    // Christoffel C from finite-difference dM/dq_k.
    let dms: Vec<DMatrix<f64>> = (0..n).map(|k| fd_dm(s, q, k, 1e-6)).collect();
    let cfd = DMatrix::from_fn(n, n, |i, j| {
        (0..n)
            .map(|k| 0.5 * (dms[k][(i, j)] + dms[j][(i, k)] - dms[i][(j, k)]) * qd[k])
            .sum::<f64>()
    });
    assert!(
        close(&c, &cfd, 1e-6 * (1.0 + qdv.amax())),
        "C vs FD Christoffel"
    );
    // terms() (one AD pass) agrees with the separate methods.
    let mut terms = Terms::new(n);
    s.terms(q, qd, &mut terms).unwrap();
    assert!(close(&terms.m, &m, 1e-14) && close(&terms.c, &c, 1e-14));
    assert!(close(&terms.mdot, &md, 1e-14) && closev(&terms.g, &g, 1e-14));
}

fn check_in_place(s: &SerialChain, q: &[f64], qd: &[f64]) {
    let n = s.nq();
    let mut data = s.workspace();
    let (mut m, mut c, mut g) = (
        DMatrix::zeros(n, n),
        DMatrix::zeros(n, n),
        DVector::zeros(n),
    );
    s.mcg_with(&mut data, q, qd, &mut m, &mut c, &mut g)
        .unwrap();
    assert!(close(&m, &mass(s, q), 1e-14));
    assert!(close(&c, &coriolis(s, q, qd), 1e-14));
    assert!(closev(&g, &grav(s, q), 1e-13));
    let h = 1e-6;
    for k in 0..n {
        let fd = fd_dm(s, q, k, h);
        for i in 0..n {
            for j in 0..n {
                let e = data.dm_dq(k, i, j).unwrap();
                assert!((e - fd[(i, j)]).abs() <= 1e-6 * (1.0 + fd.amax()));
            }
        }
    }
    assert_eq!(data.dm_dq(n, 0, 0), None);
}

/// `J` against central FD of `h`, `Jdot qd` against central FD of `J` along `qd`.
fn check_output_map(h: &dyn OutputMap, q: &[f64], qd: &[f64]) {
    let (ny, n) = (h.ny(), h.nq_out());
    let out = |q: &[f64]| {
        let mut y = DVector::zeros(ny);
        h.output(q, &mut y).unwrap();
        y
    };
    let jac = |q: &[f64]| {
        let mut j = DMatrix::zeros(ny, n);
        h.jacobian(q, &mut j).unwrap();
        j
    };
    let j = jac(q);
    let e = 1e-6;
    let fd = DMatrix::from_fn(ny, n, |r, k| {
        (out(&bump(q, k, e))[r] - out(&bump(q, k, -e))[r]) / (2.0 * e)
    });
    assert!(close(&j, &fd, 1e-7), "J {j} vs FD {fd}");
    let mut jd = DVector::zeros(ny);
    h.jacobian_dot_qd(q, qd, &mut jd).unwrap();
    let qdv = DVector::from_column_slice(qd);
    let fd_jd = (jac(&along(q, qd, e)) - jac(&along(q, qd, -e))) / (2.0 * e) * &qdv;
    assert!(
        closev(&jd, &fd_jd, 1e-6 * (1.0 + qdv.norm_squared())),
        "Jdot qd {jd} vs FD {fd_jd}"
    );
}

fn state(n: usize) -> impl Strategy<Value = (Vec<f64>, Vec<f64>, Vec<f64>)> {
    (
        prop::collection::vec(-3.2..3.2f64, n),
        prop::collection::vec(-3.0..3.0f64, n),
        prop::collection::vec(-5.0..5.0f64, n),
    )
}

/// A random chain: 1..=10 joints (beyond 8 exercises the chunked AD fallback),
/// random axes, placements, joint kinds, masses, COMs and physical inertias.
fn random_chain() -> impl Strategy<Value = SerialChain> {
    let joint = (
        any::<bool>(),
        prop::array::uniform3(-1.0..1.0f64),
        prop::array::uniform3(-0.5..0.5f64),
        prop::array::uniform3(-0.5..0.5f64),
        0.1..3.0f64,
        prop::array::uniform3(-0.3..0.3f64),
        (0.05..1.0f64, 0.05..1.0f64, 0.0..1.0f64),
        prop::array::uniform3(-1.0..1.0f64),
    );
    prop::collection::vec(joint, 1..=10).prop_filter_map("degenerate", |js| {
        let mut joints = Vec::new();
        let mut links = Vec::new();
        for (k, (prism, axis, rpy, t, m, com, (a, b, f), irot)) in js.into_iter().enumerate() {
            let axis = Vector3::from(axis);
            if axis.norm() < 0.1 {
                return None;
            }
            let rot = Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]);
            let name = format!("j{k}");
            let j = if prism {
                Joint::prismatic(&name, axis)
            } else {
                Joint::revolute(&name, axis)
            };
            joints.push(j.with_placement(rot, Vector3::from(t)));
            // Principal moments a, b, c with |a - b| <= c <= a + b.
            let c = (a - b).abs() + f * (a + b - (a - b).abs());
            let r = Rotation3::from_euler_angles(irot[0], irot[1], irot[2]);
            let i = r.matrix()
                * Matrix3::from_diagonal(&Vector3::new(a, b, c))
                * r.matrix().transpose();
            links.push(Link::new(
                &format!("l{k}"),
                m,
                Vector3::from(com),
                (i + i.transpose()) * 0.5 * 0.1,
            ));
        }
        SerialChain::with_gravity(joints, links, Vector3::new(0.3, -1.0, -9.8)).ok()
    })
}

fn cfg(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        ..ProptestConfig::default()
    }
}

// ---------------------------------------------------------------- property tests

proptest! {
    #![proptest_config(cfg(64))]

    #[test]
    fn ta81_identities((q, qd, qdd) in state(4)) {
        check_identities(&ta81_arm().unwrap(), &q, &qd, &qdd);
    }

    #[test]
    fn planar_2link_identities((q, qd, qdd) in state(2)) {
        check_identities(&planar_2link().unwrap(), &q, &qd, &qdd);
    }

    #[test]
    fn urdf_arm_identities((q, qd, qdd) in state(4)) {
        check_identities(&urdf_arm(), &q, &qd, &qdd);
    }

    #[test]
    fn random_chain_identities(chain in random_chain(), seed in prop::collection::vec(-3.0..3.0f64, 30)) {
        let n = chain.nq();
        let (q, qd, qdd) = (&seed[..n], &seed[10..10 + n], &seed[20..20 + n]);
        check_identities(&chain, q, qd, qdd);
        check_in_place(&chain, q, qd);
    }

    #[test]
    fn in_place_matches_trait_methods((q, qd, _qdd) in state(4)) {
        check_in_place(&ta81_arm().unwrap(), &q, &qd);
        check_in_place(&urdf_arm(), &q, &qd);
    }

    /// The URDF fixture describes the preset's arm: same M, C, g, Mdot, V, T.
    #[test]
    fn urdf_matches_ta81_preset((q, qd, _qdd) in state(4)) {
        let (a, b) = (ta81_arm().unwrap(), urdf_arm());
        prop_assert!(close(&mass(&a, &q), &mass(&b, &q), 1e-12));
        prop_assert!(close(&coriolis(&a, &q, &qd), &coriolis(&b, &q, &qd), 1e-12));
        prop_assert!(close(&mdot(&a, &q, &qd), &mdot(&b, &q, &qd), 1e-12));
        prop_assert!(closev(&grav(&a, &q), &grav(&b, &q), 1e-12));
        let dv = a.potential_energy(&q).unwrap() - b.potential_energy(&q).unwrap();
        prop_assert!(dv.abs() < 1e-12);
        let dt = a.kinetic_energy(&q, &qd).unwrap() - b.kinetic_energy(&q, &qd).unwrap();
        prop_assert!(dt.abs() < 1e-12);
    }

    #[test]
    fn ta81_task_map_derivatives((q, qd, _qdd) in state(4)) {
        check_output_map(&Ta81TaskMap::default(), &q, &qd);
    }

    #[test]
    fn frame_point_map_derivatives((q, qd, _qdd) in state(4), (q2, qd2, _x) in state(2)) {
        let arm = ta81_arm().unwrap();
        check_output_map(&FramePointMap::new(&arm, Vector3::new(0.0, 0.0, 0.3)).unwrap(), &q, &qd);
        check_output_map(&FramePointMap::new(&arm, Vector3::new(0.1, -0.2, 0.3)).unwrap(), &q, &qd);
        check_output_map(&planar_2link_with_tip().unwrap().output, &q2, &qd2);
    }

    #[test]
    fn random_chain_frame_point_derivatives(chain in random_chain(), seed in prop::collection::vec(-3.0..3.0f64, 20)) {
        let n = chain.nq();
        let map = FramePointMap::new(&chain, Vector3::new(0.2, 0.1, -0.3)).unwrap();
        check_output_map(&map, &seed[..n], &seed[10..10 + n]);
    }

    /// The task map's (x, y, z) is the tip of the chain: the pitch sign convention of
    /// the preset agrees with rho = sum l_k sin phi_k (docs/models.md 3).
    #[test]
    fn ta81_task_map_is_chain_tip((q, _qd, _qdd) in state(4)) {
        let p = ta81_arm_with_task_map().unwrap();
        let tip = FramePointMap::new(&p.chain, Vector3::new(0.0, 0.0, 0.3)).unwrap();
        let (mut a, mut b) = (DVector::zeros(3), DVector::zeros(4));
        tip.output(&q, &mut a).unwrap();
        p.output.output(&q, &mut b).unwrap();
        prop_assert!((a - b.rows(0, 3)).amax() < 1e-12);
        prop_assert!((b[3] - (q[1] + q[2] + q[3])).abs() < 1e-15);
    }
}

// ---------------------------------------------------------------- closed forms

/// Spong, Hutchinson, Vidyasagar, "Robot Modeling and Control", 2006, sec. 7.4.1
/// (two-link planar arm): M, C (Christoffel, h = -m2 l1 lc2 sin q2) and g.
#[test]
fn planar_2link_closed_form() {
    let arm = planar_2link().unwrap();
    let (m1, m2, l1, lc1, lc2, i1, i2, g0) = (1.0, 1.0, 1.0, 0.5, 0.5, 1.0 / 12.0, 1.0 / 12.0, 9.8);
    for &(q1, q2, qd1, qd2) in &[
        (0.0, 0.0, 0.0, 0.0),
        (0.3, -1.1, 0.7, -2.0),
        (2.5, 2.0, -1.5, 0.4),
    ] {
        let q = [q1, q2];
        let qd = [qd1, qd2];
        let c2 = f64::cos(q2);
        let m11 = m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2) + i1 + i2;
        let m12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + i2;
        let m22 = m2 * lc2 * lc2 + i2;
        let expect_m = DMatrix::from_row_slice(2, 2, &[m11, m12, m12, m22]);
        assert!((mass(&arm, &q) - &expect_m).amax() < 1e-12);
        let h = -m2 * l1 * lc2 * f64::sin(q2);
        let expect_c = DMatrix::from_row_slice(2, 2, &[h * qd2, h * (qd1 + qd2), -h * qd1, 0.0]);
        assert!((coriolis(&arm, &q, &qd) - &expect_c).amax() < 1e-12);
        let g2 = m2 * lc2 * g0 * f64::cos(q1 + q2);
        let g1 = (m1 * lc1 + m2 * l1) * g0 * f64::cos(q1) + g2;
        let g = grav(&arm, &q);
        assert!((g[0] - g1).abs() < 1e-12 && (g[1] - g2).abs() < 1e-12);
    }
}

/// [TA81] Table 1 arm upright (q = 0), hand-computed: all COMs on the vertical axis at
/// heights 0, 0.3, 0.85, 1.25 m. M11 = sum Iz = 0.04 + 0.008 + 0.0025 + 0.001;
/// pitch entries M_ij = sum_{b >= max(i,j)} (Iy_b + m_b d_bi d_bj), d_bi the distance
/// from joint i to COM b (joints at heights 0, 0, 0.6, 1.1); yaw/pitch coupling 0.
#[test]
fn ta81_upright_hand_values() {
    let arm = ta81_arm().unwrap();
    let m = mass(&arm, &[0.0; 4]);
    let m22 = (0.06 + 2.0 * 0.3 * 0.3) + (0.03 + 1.5 * 0.85 * 0.85) + (0.01 + 1.25 * 1.25);
    let m33 = (0.03 + 1.5 * 0.25 * 0.25) + (0.01 + 0.65 * 0.65);
    let m44 = 0.01 + 0.15 * 0.15;
    let m23 = (0.03 + 1.5 * 0.85 * 0.25) + (0.01 + 1.25 * 0.65);
    let m24 = 0.01 + 1.25 * 0.15;
    let m34 = 0.01 + 0.65 * 0.15;
    #[rustfmt::skip]
    let expect = DMatrix::from_row_slice(4, 4, &[
        0.0515, 0.0, 0.0, 0.0,
        0.0, m22, m23, m24,
        0.0, m23, m33, m34,
        0.0, m24, m34, m44,
    ]);
    assert!((&m - &expect).amax() < 1e-12, "{m}");
    // Numerically: M22 = 2.92625, M33 = 0.55625, M23 = 1.17125.
    assert!((m22 - 2.92625).abs() < 1e-12 && (m33 - 0.55625).abs() < 1e-12);
    // g(0) = 0 (upright); V(0) = 9.8 (2 * 0.3 + 1.5 * 0.85 + 1.25) = 30.625 J.
    assert!(grav(&arm, &[0.0; 4]).amax() < 1e-12);
    assert!((arm.potential_energy(&[0.0; 4]).unwrap() - 30.625).abs() < 1e-12);
    // Horizontal along +x (theta2 = pi/2): g_k = -9.8 sum_{b >= k} m_b d_bk, i.e.
    // g2 = -9.8 * 3.125, g3 = -9.8 * (1.5 * 0.25 + 0.65), g4 = -9.8 * 0.15.
    let g = grav(&arm, &[0.0, std::f64::consts::FRAC_PI_2, 0.0, 0.0]);
    let expect_g = DVector::from_column_slice(&[0.0, -30.625, -9.8 * 1.025, -1.47]);
    assert!((&g - &expect_g).amax() < 1e-12, "{g}");
}

/// docs/models.md 3: at q = 0 the tip is at (0, 0, 1.4); a small positive pitch moves it to +x.
#[test]
fn ta81_task_map_sign_convention() {
    let p = ta81_arm_with_task_map().unwrap();
    let mut y = DVector::zeros(4);
    p.output.output(&[0.0; 4], &mut y).unwrap();
    assert!((&y - DVector::from_column_slice(&[0.0, 0.0, 1.4, 0.0])).amax() < 1e-15);
    let tip = FramePointMap::new(&p.chain, Vector3::new(0.0, 0.0, 0.3)).unwrap();
    let mut t = DVector::zeros(3);
    tip.output(&[0.0, 0.01, 0.0, 0.0], &mut t).unwrap();
    assert!(t[0] > 0.0 && t[1].abs() < 1e-15);
    assert!((t[0] - 1.4 * 0.01f64.sin()).abs() < 1e-15);
}

#[test]
fn urdf_limits_stored_not_enforced() {
    let arm = urdf_arm();
    assert_eq!(arm.nq(), 4);
    assert!(arm.joints()[0].limits.is_none()); // continuous
    let l = arm.joints()[1].limits.unwrap();
    assert_eq!(
        (l.lower, l.upper, l.effort, l.velocity),
        (-2.0, 2.0, Some(50.0), Some(3.0))
    );
    assert!(arm.joints().iter().all(|j| j.kind == JointKind::Revolute));
    // Outside the limits is still a valid configuration.
    arm.check_configuration(&[0.0, 3.0, -3.0, 2.9]).unwrap();
    // The fixed-joint merge recombined link 3: 1.5 kg, COM 0.25, I = diag(0.03, 0.03, 0.0025).
    let l3 = &arm.links()[2];
    assert!((l3.mass - 1.5).abs() < 1e-15);
    assert!((l3.com - Vector3::new(0.0, 0.0, 0.25)).norm() < 1e-15);
    let expect = Matrix3::from_diagonal(&Vector3::new(0.03, 0.03, 0.0025));
    assert!((l3.inertia - expect).amax() < 1e-15);
}

#[test]
fn prismatic_point_mass_closed_form() {
    // A vertical prismatic joint carrying 2 kg: M = 2, C = 0, g = 2 * 9.8, V = 2 * 9.8 * q.
    let chain = SerialChain::new(
        vec![Joint::prismatic("lift", Vector3::new(0.0, 0.0, 3.0))],
        vec![Link::new("slider", 2.0, Vector3::zeros(), Matrix3::zeros())],
    )
    .unwrap();
    assert!((mass(&chain, &[0.7])[(0, 0)] - 2.0).abs() < 1e-15);
    assert!((grav(&chain, &[0.7])[0] - 19.6).abs() < 1e-12);
    assert!((chain.potential_energy(&[0.7]).unwrap() - 19.6 * 0.7).abs() < 1e-12);
    assert!(coriolis(&chain, &[0.7], &[1.0]).amax() == 0.0);
}

// ---------------------------------------------------------------- bad input

fn one_link(link: Link, axis: Vector3<f64>) -> agon_plant::Result<SerialChain> {
    SerialChain::new(vec![Joint::revolute("j", axis)], vec![link])
}

fn rod() -> Link {
    Link::new(
        "rod",
        1.0,
        Vector3::new(0.5, 0.0, 0.0),
        Matrix3::from_diagonal(&Vector3::new(0.01, 0.1, 0.1)),
    )
}

#[test]
fn rejects_negative_mass() {
    let l = Link {
        mass: -1.0,
        ..rod()
    };
    assert!(matches!(
        one_link(l, Vector3::z()),
        Err(PlantError::Negative { .. })
    ));
}

#[test]
fn rejects_non_pd_inertia() {
    let l = Link {
        inertia: Matrix3::from_diagonal(&Vector3::new(-0.1, 0.1, 0.1)),
        ..rod()
    };
    assert!(matches!(
        one_link(l, Vector3::z()),
        Err(PlantError::NotPositiveDefinite { .. })
    ));
}

#[test]
fn rejects_triangle_inequality() {
    let l = Link {
        inertia: Matrix3::from_diagonal(&Vector3::new(0.1, 0.1, 0.3)),
        ..rod()
    };
    assert!(matches!(
        one_link(l, Vector3::z()),
        Err(PlantError::TriangleInequality { .. })
    ));
    // The paper's literal link-1 inertia diag(0, 0, 0.04) is not a rigid body.
    let l = Link {
        inertia: Matrix3::from_diagonal(&Vector3::new(0.0, 0.0, 0.04)),
        ..rod()
    };
    assert!(matches!(
        one_link(l, Vector3::z()),
        Err(PlantError::TriangleInequality { .. })
    ));
}

#[test]
fn rejects_asymmetric_inertia() {
    let mut i = Matrix3::from_diagonal(&Vector3::new(0.1, 0.1, 0.1));
    i[(0, 1)] = 0.01;
    let l = Link {
        inertia: i,
        ..rod()
    };
    assert!(matches!(
        one_link(l, Vector3::z()),
        Err(PlantError::InvalidModel { .. })
    ));
}

#[test]
fn rejects_zero_axis() {
    assert!(matches!(
        one_link(rod(), Vector3::zeros()),
        Err(PlantError::InvalidModel { .. })
    ));
}

#[test]
fn rejects_nan_parameters() {
    let l = Link {
        com: Vector3::new(f64::NAN, 0.0, 0.0),
        ..rod()
    };
    assert!(matches!(
        one_link(l, Vector3::z()),
        Err(PlantError::NonFinite { .. })
    ));
    assert!(matches!(
        one_link(rod(), Vector3::new(0.0, f64::INFINITY, 1.0)),
        Err(PlantError::NonFinite { .. })
    ));
    let r = SerialChain::with_gravity(
        vec![Joint::revolute("j", Vector3::z())],
        vec![rod()],
        Vector3::new(0.0, 0.0, f64::NAN),
    );
    assert!(matches!(r, Err(PlantError::NonFinite { .. })));
}

#[test]
fn rejects_singular_total_mass_matrix() {
    // A point mass on the joint axis: M(0) = 0.
    let l = Link::new("point", 1.0, Vector3::zeros(), Matrix3::zeros());
    assert!(matches!(
        one_link(l, Vector3::z()),
        Err(PlantError::NotPositiveDefinite { .. })
    ));
    assert!(matches!(
        one_link(Link::massless("none"), Vector3::z()),
        Err(PlantError::NotPositiveDefinite { .. })
    ));
}

#[test]
fn rejects_bad_chain_shape() {
    let r = SerialChain::new(vec![], vec![]);
    assert!(matches!(r, Err(PlantError::InvalidModel { .. })));
    let r = SerialChain::new(vec![Joint::revolute("j", Vector3::z())], vec![rod(), rod()]);
    assert!(matches!(
        r,
        Err(PlantError::DimensionMismatch {
            expected: 1,
            got: 2,
            ..
        })
    ));
}

#[test]
fn rejects_bad_states_and_buffers() {
    let arm = ta81_arm().unwrap();
    let mut m = DMatrix::zeros(4, 4);
    assert!(matches!(
        arm.mass_matrix(&[0.0; 3], &mut m),
        Err(PlantError::DimensionMismatch {
            expected: 4,
            got: 3,
            ..
        })
    ));
    assert!(matches!(
        arm.mass_matrix(&[0.0, f64::NAN, 0.0, 0.0], &mut m),
        Err(PlantError::NonFinite { .. })
    ));
    let mut c = DMatrix::zeros(4, 4);
    assert!(matches!(
        arm.coriolis_matrix(&[0.0; 4], &[0.0; 5], &mut c),
        Err(PlantError::DimensionMismatch { .. })
    ));
    let mut tau = DVector::zeros(4);
    assert!(matches!(
        arm.inverse_dynamics(&[0.0; 4], &[0.0; 4], &[f64::INFINITY; 4], &mut tau),
        Err(PlantError::NonFinite { .. })
    ));
    let mut small = DMatrix::zeros(3, 3);
    assert!(matches!(
        arm.mass_matrix(&[0.0; 4], &mut small),
        Err(PlantError::DimensionMismatch { .. })
    ));
    assert!(matches!(
        arm.kinetic_energy(&[0.0; 4], &[0.0; 2]),
        Err(PlantError::DimensionMismatch { .. })
    ));
    assert!(matches!(
        arm.potential_energy(&[0.0; 5]),
        Err(PlantError::DimensionMismatch { .. })
    ));
    // A workspace of another chain.
    let mut data = planar_2link().unwrap().workspace();
    let mut g = DVector::zeros(4);
    assert!(matches!(
        arm.mcg_with(&mut data, &[0.0; 4], &[0.0; 4], &mut m, &mut c, &mut g),
        Err(PlantError::DimensionMismatch { .. })
    ));
    // Output maps.
    let mut y = DVector::zeros(4);
    assert!(matches!(
        Ta81TaskMap::default().output(&[0.0; 3], &mut y),
        Err(PlantError::DimensionMismatch { .. })
    ));
    assert!(matches!(
        Ta81TaskMap::new([0.6, -0.5, 0.3]),
        Err(PlantError::NonPositive { .. })
    ));
    assert!(matches!(
        FramePointMap::with_rows(&arm, Vector3::zeros(), &[0, 0]),
        Err(PlantError::InvalidModel { .. })
    ));
    assert!(matches!(
        FramePointMap::new(&arm, Vector3::new(f64::NAN, 0.0, 0.0)),
        Err(PlantError::NonFinite { .. })
    ));
}

// ---------------------------------------------------------------- malformed URDF

const GOOD_LINKS: &str = r#"
  <link name="base"/>
  <link name="a"><inertial><mass value="1"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="b"><inertial><origin xyz="1 0 0"/><mass value="1"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
"#;

fn urdf(body: &str) -> String {
    format!("<robot name=\"t\">{GOOD_LINKS}{body}</robot>")
}

const J1: &str = r#"<joint name="j1" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/></joint>"#;

fn invalid_mentioning(r: agon_plant::Result<SerialChain>, needle: &str) {
    match r {
        Err(e @ PlantError::Urdf { .. }) => {
            let msg = e.to_string();
            assert!(msg.contains(needle), "'{msg}' does not mention '{needle}'");
        }
        other => panic!("expected a URDF error mentioning '{needle}', got {other:?}"),
    }
}

#[test]
fn urdf_minimal_two_link_loads() {
    let text = urdf(&format!(
        r#"{J1}<joint name="j2" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="1 0 0"/></joint>"#
    ));
    let c = SerialChain::from_urdf_str(&text).unwrap();
    assert_eq!(c.nq(), 2);
    assert_eq!(c.joints()[1].kind, JointKind::Prismatic);
}

/// Issue 13: a tree loads; two leaves with as many moving joints are a tie without a tip.
#[test]
fn urdf_branches_tie_without_a_tip() {
    let text = urdf(&format!(
        r#"{J1}<joint name="j2" type="revolute"><parent link="base"/><child link="b"/></joint>"#
    ));
    match SerialChain::from_urdf_str(&text) {
        Err(PlantError::InvalidOptions { what, reason }) => {
            assert_eq!(what, "tip_link");
            assert!(reason.contains("\"a\", \"b\" tie"), "{reason}");
            assert!(reason.contains("--tip"), "{reason}");
        }
        other => panic!("expected a tie, got {other:?}"),
    }
}

#[test]
fn urdf_rejects_floating_and_planar() {
    for kind in ["floating", "planar", "ball"] {
        let text = urdf(&format!(
            r#"<joint name="j1" type="{kind}"><parent link="base"/><child link="a"/></joint>"#
        ));
        invalid_mentioning(SerialChain::from_urdf_str(&text), kind);
    }
}

#[test]
fn urdf_rejects_missing_attributes() {
    let text = urdf(r#"<joint name="j1"><parent link="base"/><child link="a"/></joint>"#);
    invalid_mentioning(SerialChain::from_urdf_str(&text), "'type'");
    let text = urdf(r#"<joint name="j1" type="revolute"><parent link="base"/></joint>"#);
    invalid_mentioning(SerialChain::from_urdf_str(&text), "<child>");
    let text = r#"<robot name="t"><link name="base"/><link name="a"><inertial><mass value="1"/>
        <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0"/></inertial></link>
        <joint name="j1" type="revolute"><parent link="base"/><child link="a"/></joint></robot>"#;
    invalid_mentioning(SerialChain::from_urdf_str(text), "'izz'");
}

#[test]
fn urdf_rejects_non_numeric_values() {
    let text = urdf(&format!(
        r#"{J1}<joint name="j2" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 abc 0"/></joint>"#
    ));
    invalid_mentioning(SerialChain::from_urdf_str(&text), "'xyz'");
    let text = urdf(&format!(
        r#"{J1}<joint name="j2" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 1"/></joint>"#
    ));
    invalid_mentioning(SerialChain::from_urdf_str(&text), "three numbers");
    let text = r#"<robot name="t"><link name="base"/><link name="a"><inertial><mass value="heavy"/>
        <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
        <joint name="j1" type="revolute"><parent link="base"/><child link="a"/></joint></robot>"#;
    invalid_mentioning(SerialChain::from_urdf_str(text), "heavy");
}

#[test]
fn urdf_rejects_bad_inertias_and_masses() {
    let bad = |mass: &str, izz: &str| {
        format!(
            r#"<robot name="t"><link name="base"/><link name="a"><inertial><mass value="{mass}"/>
            <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="{izz}"/></inertial></link>
            <joint name="j1" type="revolute"><parent link="base"/><child link="a"/></joint></robot>"#
        )
    };
    invalid_mentioning(SerialChain::from_urdf_str(&bad("1", "0.5")), "triangle");
    invalid_mentioning(
        SerialChain::from_urdf_str(&bad("1", "-0.1")),
        "positive definite",
    );
    invalid_mentioning(
        SerialChain::from_urdf_str(&bad("-1", "0.1")),
        "non-negative mass",
    );
}

#[test]
fn urdf_rejects_structural_errors() {
    invalid_mentioning(SerialChain::from_urdf_str("<robot"), "not XML");
    invalid_mentioning(SerialChain::from_urdf_str("<model/>"), "<robot>");
    let text = urdf(
        r#"<joint name="j1" type="revolute"><parent link="base"/><child link="nowhere"/></joint>"#,
    );
    invalid_mentioning(SerialChain::from_urdf_str(&text), "nowhere");
    // Only fixed joints.
    let text = urdf(
        r#"<joint name="j1" type="fixed"><parent link="base"/><child link="a"/></joint>
           <joint name="j2" type="fixed"><parent link="a"/><child link="b"/></joint>"#,
    );
    invalid_mentioning(SerialChain::from_urdf_str(&text), "no revolute");
    // Link b not connected: two roots.
    invalid_mentioning(SerialChain::from_urdf_str(&urdf(J1)), "root");
    // A link that is the child of two joints.
    let text = urdf(&format!(
        r#"{J1}<joint name="j2" type="revolute"><parent link="b"/><child link="a"/></joint>"#
    ));
    invalid_mentioning(SerialChain::from_urdf_str(&text), "more than one joint");
    invalid_mentioning(
        SerialChain::from_urdf_file(&fixture("missing.urdf")),
        "missing.urdf",
    );
}

/// Issue 7: an inverted `<limit>` and a `<mimic>` joint are refused, at their line.
#[test]
fn urdf_rejects_inverted_limits_and_mimic_joints_at_their_line() {
    let limited = "<robot name=\"t\">\n<link name=\"base\"/>\n<link name=\"a\"><inertial><mass value=\"1\"/><inertia ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"/></inertial></link>\n<joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"a\"/><axis xyz=\"0 0 1\"/>\n<limit lower=\"1\" upper=\"-1\" effort=\"1\" velocity=\"1\"/></joint>\n</robot>";
    let e = SerialChain::from_urdf_str(limited).unwrap_err().to_string();
    assert!(e.starts_with("<URDF text>:5: joint \"j1\" <limit>:"), "{e}");
    assert!(e.contains("lower = 1 is above upper = -1"), "{e}");
    let mimic = limited.replace(
        "<limit lower=\"1\" upper=\"-1\" effort=\"1\" velocity=\"1\"/>",
        "<mimic joint=\"j0\"/>",
    );
    let e = SerialChain::from_urdf_str(&mimic).unwrap_err().to_string();
    assert!(e.starts_with("<URDF text>:5: joint \"j1\" <mimic>:"), "{e}");
    assert!(e.contains("not supported"), "{e}");
}

/// Issue 7: a bad inertia is described once, at the `<inertia>` element's line.
#[test]
fn urdf_inertia_error_names_the_element_once() {
    let text = "<robot name=\"t\">\n<link name=\"base\"/>\n<link name=\"a\"><inertial><mass value=\"1\"/>\n<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"/></inertial></link>\n<joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"a\"/><axis xyz=\"0 0 1\"/></joint>\n</robot>";
    let e = SerialChain::from_urdf_str(text).unwrap_err().to_string();
    assert!(e.starts_with("<URDF text>:4: "), "{e}");
    assert_eq!(e.matches("<inertia>").count(), 1, "{e}");
}
