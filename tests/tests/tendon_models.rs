//! Tendon positioner models (docs/models.md 2.1, 2.2): identities, closed forms, bad input.

use agon_plant::tendon::{TendonGeometry, TendonParams};
use agon_plant::{ElasticTendonPositioner, NaturalSystem, PlantError, StiffTendonPositioner};
use agon_verify::{identity_residuals, IdentityWorkspace};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;

fn thesis() -> StiffTendonPositioner {
    StiffTendonPositioner::thesis_rig()
}

/// A point inside the thesis rig's diamond |x| + |y| < 0.08, at least 1 cm from its edge.
fn inside_diamond() -> impl Strategy<Value = [f64; 2]> {
    (-1.0f64..1.0, -1.0f64..1.0).prop_map(|(u, v)| {
        // Map the square onto the diamond shrunk to |x| + |y| < 0.08 - 0.01 * sqrt(2).
        let s = 0.08 - 0.01 * 2f64.sqrt();
        [(u + v) * s / 2.0, (u - v) * s / 2.0]
    })
}

fn vel() -> impl Strategy<Value = [f64; 2]> {
    (-1.0f64..1.0, -1.0f64..1.0).prop_map(|(a, b)| [a, b])
}

/// A random rig: 3 to 6 passage points on a perturbed circle, random parameters.
fn random_rig() -> impl Strategy<Value = StiffTendonPositioner> {
    (
        3usize..=6,
        prop::collection::vec((0.05f64..0.2, -0.3f64..0.3), 6),
        0.001f64..1.0,
        0.002f64..0.05,
        1e-7f64..1e-4,
    )
        .prop_map(|(n, pts, m, r, j)| {
            let points: Vec<[f64; 2]> = (0..n)
                .map(|i| {
                    let (rad, jitter) = pts[i];
                    let ang = 2.0 * std::f64::consts::PI * (i as f64 + jitter) / n as f64;
                    [rad * ang.cos(), rad * ang.sin()]
                })
                .collect();
            let params = TendonParams {
                mass: m,
                pulley_radius: r,
                rotor_inertia: j,
                coulomb_friction: 0.0,
            };
            StiffTendonPositioner::new(TendonGeometry::new(&points).unwrap(), params).unwrap()
        })
}

fn fd_mass(sys: &dyn NaturalSystem, q: &[f64], k: usize, h: f64) -> DMatrix<f64> {
    let n = sys.nq();
    let mut qp = q.to_vec();
    let mut qm = q.to_vec();
    qp[k] += h;
    qm[k] -= h;
    let mut mp = DMatrix::zeros(n, n);
    let mut mm = DMatrix::zeros(n, n);
    sys.mass_matrix(&qp, &mut mp).unwrap();
    sys.mass_matrix(&qm, &mut mm).unwrap();
    (mp - mm) / (2.0 * h)
}

/// Christoffel C built from central differences of M (docs/models.md 1), an
/// independent check on the model's analytic C.
fn fd_christoffel(sys: &dyn NaturalSystem, q: &[f64], qd: &[f64]) -> DMatrix<f64> {
    let n = sys.nq();
    let dm: Vec<DMatrix<f64>> = (0..n).map(|k| fd_mass(sys, q, k, 1e-6)).collect();
    DMatrix::from_fn(n, n, |i, j| {
        (0..n)
            .map(|k| 0.5 * (dm[k][(i, j)] + dm[j][(i, k)] - dm[i][(j, k)]) * qd[k])
            .sum()
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    #[test]
    fn stiff_identities_hold(q in inside_diamond(), qd in vel(), x in vel()) {
        let sys = thesis();
        let mut ws = IdentityWorkspace::new(2);
        let r = identity_residuals(&sys, &q, &qd, &x, &mut ws).unwrap();
        prop_assert!(r.mass_min_eig_ratio > 0.0, "M not PD: {r:?}");
        prop_assert!(r.worst() < 1e-12, "{r:?}");
    }

    #[test]
    fn stiff_identities_hold_on_random_rigs(rig in random_rig(), u in 0.0f64..1.0, v in 0.0f64..1.0, qd in vel(), x in vel()) {
        // A random point of the workspace: a convex combination of hull corners, pulled inwards.
        let poly = rig.geometry.workspace_polygon().to_vec();
        let c: nalgebra::Vector2<f64> = poly.iter().sum::<nalgebra::Vector2<f64>>() / poly.len() as f64;
        let k = ((u * poly.len() as f64) as usize).min(poly.len() - 1);
        let p = c + (poly[k] - c) * (0.9 * v);
        let q = [p.x, p.y];
        prop_assume!(rig.geometry.workspace_margin(&q).unwrap() > 1e-4);
        let mut ws = IdentityWorkspace::new(2);
        let r = identity_residuals(&rig, &q, &qd, &x, &mut ws).unwrap();
        prop_assert!(r.mass_min_eig_ratio > 0.0, "M not PD: {r:?}");
        prop_assert!(r.worst() < 1e-11, "{r:?}");
    }

    #[test]
    fn stiff_coriolis_is_christoffel(q in inside_diamond(), qd in vel()) {
        let sys = thesis();
        let t = sys.eval(&q, &qd).unwrap();
        let c_fd = fd_christoffel(&sys, &q, &qd);
        // Central differences with h = 1e-6 m on entries of size J/l ~ 1e-5: error ~ 1e-12 relative.
        let err = (&t.c - &c_fd).norm() / t.c.norm().max(1e-12);
        prop_assert!(err < 1e-6, "C vs finite-difference Christoffel: {err:e}");
        // Mdot equals dM/dq qd.
        let mdot_fd = fd_mass(&sys, &q, 0, 1e-6) * qd[0] + fd_mass(&sys, &q, 1, 1e-6) * qd[1];
        let err = (&t.mdot - mdot_fd).norm() / t.mdot.norm().max(1e-12);
        prop_assert!(err < 1e-6, "Mdot vs finite difference: {err:e}");
    }

    #[test]
    fn elastic_identities_hold(q in inside_diamond(), qd in vel(), th in prop::collection::vec(-0.5f64..0.5, 4), thd in prop::collection::vec(-50.0f64..50.0, 4), x in prop::collection::vec(-1.0f64..1.0, 6)) {
        let sys = ElasticTendonPositioner::thesis_rig();
        let qf: Vec<f64> = q.iter().copied().chain(th).collect();
        let qdf: Vec<f64> = qd.iter().copied().chain(thd).collect();
        let mut ws = IdentityWorkspace::new(6);
        let r = identity_residuals(&sys, &qf, &qdf, &x, &mut ws).unwrap();
        prop_assert!(r.mass_min_eig_ratio > 0.0);
        prop_assert!(r.worst() < 1e-12, "{r:?}");
        // g = dV/dq by central differences of the tendon energy.
        let mut g = DVector::zeros(6);
        sys.gravity(&qf, &mut g).unwrap();
        for k in 0..6 {
            let h = 1e-7;
            let mut qp = qf.clone();
            let mut qm = qf.clone();
            qp[k] += h;
            qm[k] -= h;
            let fd = (sys.potential_energy(&qp).unwrap() - sys.potential_energy(&qm).unwrap()) / (2.0 * h);
            // max(e, 0)^2 is C^1 only; away from e = 0 the FD error is ~ k h^2.
            prop_assert!((fd - g[k]).abs() < 1e-5 * (1.0 + g[k].abs()), "g[{k}] = {} vs FD {fd}", g[k]);
        }
    }
}

#[test]
fn stiff_mass_matrix_at_origin_matches_closed_form() {
    // At q = 0 the thesis rig has b = (-1,0), (0,-1), (1,0), (0,1), so
    // W W^T = 2 I and M = (m r^2 + 2 J) I = (0.01 * 1e-4 + 2e-6) I = 3e-6 I  (docs/models.md 2.1).
    let sys = thesis();
    let t = sys.eval(&[0.0, 0.0], &[0.0, 0.0]).unwrap();
    assert!((&t.m - DMatrix::identity(2, 2) * 3e-6).norm() < 1e-20);
}

#[test]
fn stiff_terms_at_a_chosen_state_match_hand_computation() {
    // q = (0.02, 0), qd = (0, 0.1). Tendons: P1 = (-0.08, 0): d = (-0.1, 0), l = 0.1, b = (-1, 0);
    // P3 = (0.08, 0): l = 0.06, b = (1, 0); P2 = (0, -0.08): d = (-0.02, -0.08), l = sqrt(0.0068);
    // P4 = (0, 0.08): d = (-0.02, 0.08). bdot_i = -(I - b b^T) qd / l.
    let sys = thesis();
    let q = [0.02, 0.0];
    let qd = [0.0, 0.1];
    let t = sys.eval(&q, &qd).unwrap();
    let l2 = 0.0068f64.sqrt();
    let b = [
        [-1.0, 0.0],
        [-0.02 / l2, -0.08 / l2],
        [1.0, 0.0],
        [-0.02 / l2, 0.08 / l2],
    ];
    let l = [0.1, l2, 0.06, l2];
    let (j, m, r) = (1e-6, 0.01, 0.01);
    let mut mm = DMatrix::identity(2, 2) * (m * r * r);
    let mut cc = DMatrix::zeros(2, 2);
    for i in 0..4 {
        let bi = nalgebra::Vector2::new(b[i][0], b[i][1]);
        let v = nalgebra::Vector2::new(qd[0], qd[1]);
        let bd = -(v - bi * bi.dot(&v)) / l[i];
        let bb = bi * bi.transpose();
        let bbd = bi * bd.transpose();
        mm += DMatrix::from_column_slice(2, 2, bb.as_slice()) * j;
        cc += DMatrix::from_column_slice(2, 2, bbd.as_slice()) * j;
    }
    assert!((&t.m - mm).norm() < 1e-18);
    assert!((&t.c - cc).norm() < 1e-18);
}

#[test]
fn stiff_tensions_recover_the_pretension_at_rest() {
    // At rest (qd = qdd = 0) the motor equation gives f = T / r: 0.055 N m -> 5.5 N [Y97 (3.6)].
    let sys = thesis();
    let f = sys
        .tensions(&[0.0, 0.0], &[0.0, 0.0], &[0.0, 0.0], &[0.055; 4])
        .unwrap();
    for fi in f {
        assert!((fi - 5.5).abs() < 1e-12);
    }
}

#[test]
fn stiff_forward_dynamics_inverts_inverse_dynamics() {
    let sys = thesis();
    let (q, qd, qdd) = ([0.01, -0.02], [0.3, -0.1], [2.0, 5.0]);
    let mut w = DVector::zeros(2);
    sys.inverse_dynamics(&q, &qd, &qdd, &mut w).unwrap();
    let mut back = DVector::zeros(2);
    sys.forward_dynamics(&q, &qd, w.as_slice(), &mut back)
        .unwrap();
    assert!((back - DVector::from_column_slice(&qdd)).norm() < 1e-9);
}

#[test]
fn elastic_rig_rests_in_equilibrium_with_its_pretension() {
    // docs/models.md 2.2: free lengths make e_i = f_i / k at the initial state; with T = r f
    // every acceleration vanishes.
    let sys = ElasticTendonPositioner::thesis_rig();
    let q = [0.0; 6];
    let f = sys.tensions(&q, &[0.0; 6]).unwrap();
    for fi in &f {
        assert!((fi - 5.0).abs() < 1e-9, "tension {fi}");
    }
    let acc = sys.acceleration(&q, &[0.0; 6], &[0.05; 4]).unwrap();
    assert!(acc.norm() < 1e-9, "{acc}");
}

#[test]
fn elastic_slack_tendon_carries_nothing() {
    let sys = ElasticTendonPositioner::thesis_rig();
    // Unwind pulley 1 by 1 rad: e_1 = 0.005 - 0.01 < 0, slack.
    let q = [0.0, 0.0, -1.0, 0.0, 0.0, 0.0];
    let e = sys.extensions(&q).unwrap();
    assert!(e[0] < 0.0);
    let f = sys.tensions(&q, &[0.0; 6]).unwrap();
    assert_eq!(f[0], 0.0);
    assert!(f[1] > 0.0);
}

#[test]
fn bad_input_returns_its_variant() {
    assert!(matches!(
        TendonGeometry::new(&[[0.0, 1.0], [1.0, 0.0]]),
        Err(PlantError::TooFewTendons { got: 2 })
    ));
    assert!(matches!(
        TendonGeometry::new(&[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]),
        Err(PlantError::NoWorkspace { .. })
    ));
    assert!(matches!(
        TendonGeometry::new(&[[0.0, 0.0], [0.0, 0.0], [2.0, 1.0]]),
        Err(PlantError::NoWorkspace { .. })
    ));
    assert!(matches!(
        TendonGeometry::new(&[[f64::NAN, 0.0], [1.0, 0.0], [2.0, 1.0]]),
        Err(PlantError::NonFinite { .. })
    ));
    let g = TendonGeometry::square(0.08).unwrap();
    let mut p = TendonParams::thesis();
    p.mass = -0.01;
    assert!(matches!(
        StiffTendonPositioner::new(g.clone(), p),
        Err(PlantError::NonPositive { .. })
    ));
    let mut p = TendonParams::thesis();
    p.rotor_inertia = 0.0;
    assert!(matches!(
        StiffTendonPositioner::new(g.clone(), p),
        Err(PlantError::NonPositive { .. })
    ));
    let mut p = TendonParams::thesis();
    p.coulomb_friction = -1.0;
    assert!(matches!(
        StiffTendonPositioner::new(g.clone(), p),
        Err(PlantError::Negative { .. })
    ));
    let sys = thesis();
    let mut m = DMatrix::zeros(2, 2);
    assert!(matches!(
        sys.mass_matrix(&[0.05, 0.05], &mut m),
        Err(PlantError::OutsideWorkspace { .. })
    ));
    assert!(matches!(
        sys.mass_matrix(&[0.0], &mut m),
        Err(PlantError::DimensionMismatch { .. })
    ));
    assert!(matches!(
        sys.mass_matrix(&[f64::INFINITY, 0.0], &mut m),
        Err(PlantError::NonFinite { .. })
    ));
    // On a passage point (here an interior one of a 5-point rig).
    let g5 = TendonGeometry::new(&[[-1.0, 0.0], [0.0, -1.0], [1.0, 0.0], [0.0, 1.0], [0.1, 0.1]])
        .unwrap();
    let s5 = StiffTendonPositioner::new(g5, TendonParams::thesis()).unwrap();
    assert!(matches!(
        s5.mass_matrix(&[0.1, 0.1], &mut m),
        Err(PlantError::OutsideWorkspace { .. })
    ));
    let mut c = DMatrix::zeros(2, 2);
    assert!(matches!(
        sys.coriolis_matrix(&[0.0, 0.0], &[1.0], &mut c),
        Err(PlantError::DimensionMismatch { .. })
    ));
    // Elastic: unbalanced pretension, non-positive stiffness.
    assert!(matches!(
        ElasticTendonPositioner::with_pretension(
            g.clone(),
            TendonParams::thesis(),
            1000.0,
            0.0,
            &[0.0, 0.0],
            &[5.0, 5.0, 6.0, 5.0]
        ),
        Err(PlantError::InvalidModel { .. })
    ));
    assert!(matches!(
        ElasticTendonPositioner::with_pretension(
            g,
            TendonParams::thesis(),
            0.0,
            0.0,
            &[0.0, 0.0],
            &[5.0; 4]
        ),
        Err(PlantError::NonPositive { .. })
    ));
}
