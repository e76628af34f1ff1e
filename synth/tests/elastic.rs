//! The elastic rig's composite law, LPV model and observer against independent
//! references: the stiff model's own tensions (docs/models.md 2.1), the closed form of
//! the fast part, the analytic Lyapunov derivative against a central difference along
//! the reduced closed loop, and the observer converging on the plant.

use agon_plant::sim::Controller;
use agon_plant::{ElasticTendonPositioner, NaturalSystem};
use agon_synth::{
    rest_pretension, CompositeController, CompositeDesign, ElasticLpv, ElasticObserver, EtaRate,
    ObserverDesign, Reference,
};

fn circle() -> Reference {
    Reference::circle([0.0, 0.0], 0.04, 5.0, 0.0).unwrap()
}

/// `zbar` solves `A zbar = E qd + D T_s`; it must equal the stiff model's tension
/// `f = (T - J thetadd) / r` for the same torques and the stiff acceleration
/// (docs/models.md 2.1, 2.2), which that model computes by its own route.
#[test]
fn quasi_steady_tensions_are_the_stiff_models_tensions() {
    let model = ElasticTendonPositioner::thesis_rig();
    let stiff = model.stiff_limit();
    let reference = circle();
    let design = CompositeDesign::thesis(true).unwrap();
    let mut c = CompositeController::new(&model, &stiff, &design, &reference).unwrap();
    let (q, qd) = ([0.013, -0.021], [0.15, 0.08]);
    let z = [5.0, 4.0, 6.0, 5.5];
    let mut t = [0.0; 4];
    c.torques_at(0.3, q, qd, &z, &[0.0; 4], &mut t).unwrap();
    let ts = c.slow_torques().to_vec();
    let qdd = stiff.acceleration(&q, &qd, &ts).unwrap();
    let f = stiff.tensions(&q, &qd, qdd.as_slice(), &ts).unwrap();
    for (zb, fi) in c.quasi_steady_tensions().iter().zip(&f) {
        assert!((zb - fi).abs() < 1e-10 * fi.abs().max(1.0), "{zb} vs {fi}");
    }
}

/// `T_f = -D^-1 (K_1 eta + K_2 eps etad)` with `D = r / J = 1e4`, `eps = 1/sqrt(1000)`
/// ([Y97] 3.1.2; docs/models.md 4.4); at the quasi-steady tensions with no tension
/// rate the frozen-rate law is the slow law alone.
#[test]
fn fast_part_is_the_boundary_layer_feedback() {
    let model = ElasticTendonPositioner::thesis_rig();
    let stiff = model.stiff_limit();
    let reference = circle();
    let mut design = CompositeDesign::thesis(false).unwrap();
    design.eta_rate = EtaRate::Frozen;
    let mut c = CompositeController::new(&model, &stiff, &design, &reference).unwrap();
    let (q, qd) = ([0.02, 0.01], [-0.1, 0.2]);
    let mut t = [0.0; 4];
    c.torques_at(0.1, q, qd, &[5.0; 4], &[0.0; 4], &mut t)
        .unwrap();
    let zbar = c.quasi_steady_tensions().to_vec();
    let ts = c.slow_torques().to_vec();
    // At z = zbar, zd = 0: T = T_s.
    c.torques_at(0.1, q, qd, &zbar, &[0.0; 4], &mut t).unwrap();
    for (a, b) in t.iter().zip(&ts) {
        assert!((a - b).abs() < 1e-15, "{a} vs {b}");
    }
    // eta = (0.1, -0.2, 0, 0.3) N, zd = (10, 0, -5, 0) N/s.
    let eta = [0.1, -0.2, 0.0, 0.3];
    let zd = [10.0, 0.0, -5.0, 0.0];
    let z: Vec<f64> = zbar.iter().zip(&eta).map(|(a, b)| a + b).collect();
    c.torques_at(0.1, q, qd, &z, &zd, &mut t).unwrap();
    let eps = 1.0 / 1000f64.sqrt();
    for i in 0..4 {
        let tf = -1e-4 * (50.0 * eta[i] + 15.0 * eps * zd[i]);
        assert!((t[i] - ts[i] - tf).abs() < 1e-12, "motor {i}");
    }
}

/// The literal rate `d zbar / dt` of [`EtaRate::Total`] against a central difference of
/// `zbar` along a short stretch of the same motion computed by the test (with
/// `qdd = W z / m`): the two differ only by the difference steps.
#[test]
fn total_rate_is_the_derivative_along_the_motion() {
    let model = ElasticTendonPositioner::thesis_rig();
    let stiff = model.stiff_limit();
    let reference = circle();
    let design = CompositeDesign::thesis(false).unwrap();
    let mut c = CompositeController::new(&model, &stiff, &design, &reference).unwrap();
    let (q, qd) = ([0.03, 0.01], [-0.05, 0.18]);
    let z = [4.0, 5.0, 6.0, 4.5];
    let w = stiff.geometry.structure_matrix(&q).unwrap();
    let qdd = [
        (0..4).map(|i| w[(0, i)] * z[i]).sum::<f64>() / 0.01,
        (0..4).map(|i| w[(1, i)] * z[i]).sum::<f64>() / 0.01,
    ];
    let zbar_at = |h: f64| {
        let qh = [q[0] + h * qd[0], q[1] + h * qd[1]];
        let qdh = [qd[0] + h * qdd[0], qd[1] + h * qdd[1]];
        let mut t = [0.0; 4];
        let mut frozen = design.clone();
        frozen.eta_rate = EtaRate::Frozen;
        let mut c2 = CompositeController::new(&model, &stiff, &frozen, &reference).unwrap();
        c2.torques_at(0.2 + h, qh, qdh, &z, &[0.0; 4], &mut t)
            .unwrap();
        c2.quasi_steady_tensions().to_vec()
    };
    let h = 1e-5;
    let (a, b) = (zbar_at(h), zbar_at(-h));
    // Total: T = T_s - D^-1 (K1 eta + K2 eps (zd - zbard)); with zd = 0 the rate is
    // recovered from T - T_s.
    let mut t = [0.0; 4];
    c.torques_at(0.2, q, qd, &z, &[0.0; 4], &mut t).unwrap();
    let (ts, zbar) = (
        c.slow_torques().to_vec(),
        c.quasi_steady_tensions().to_vec(),
    );
    let eps = 1.0 / 1000f64.sqrt();
    for i in 0..4 {
        let reference_rate = (a[i] - b[i]) / (2.0 * h);
        // t_i - ts_i = -1e-4 (50 eta_i - 15 eps zbard_i)
        let rate = ((t[i] - ts[i]) / -1e-4 - 50.0 * (z[i] - zbar[i])) / (-15.0 * eps);
        assert!(
            (rate - reference_rate).abs() < 1e-4 * reference_rate.abs().max(1.0),
            "tendon {i}: {rate} vs {reference_rate}"
        );
    }
}

/// `Vdot_s` of [`CompositeController::lyapunov`] against a central difference of `V_s`
/// along the reduced closed loop `edd = -k_p e - k_v edot - alpha sat(s / delta)`
/// (docs/models.md 4.4), inside and outside the sliding term's boundary layer; inside,
/// it is the certified `-(k_v + alpha / delta) |edot|^2`.
#[test]
fn slow_lyapunov_derivative_matches_the_reduced_loop() {
    let model = ElasticTendonPositioner::thesis_rig();
    let stiff = model.stiff_limit();
    let reference = circle();
    let design = CompositeDesign::thesis(true).unwrap();
    let (kp, kv) = (design.slow.gains.kp, design.slow.gains.kv);
    let (lambda, alpha, delta) = (8.0, 10.0, 0.05);
    let mut c = CompositeController::new(&model, &stiff, &design, &reference).unwrap();
    let sat = |s: f64| (s / delta).clamp(-1.0, 1.0);
    for (e0, ed0, inside) in [
        ([1e-4, -2e-4], [1e-3, 2e-3], true),
        ([2e-3, 1e-3], [0.1, -0.2], false),
    ] {
        let t0 = 0.4;
        let edd0: Vec<f64> = (0..2)
            .map(|i| -kp * e0[i] - kv * ed0[i] - alpha * sat(ed0[i] + lambda * e0[i]))
            .collect();
        let mut v_at = |h: f64| {
            let r = reference.at(t0 + h);
            let mut x = vec![0.0; 12];
            for i in 0..2 {
                x[i] = r.q[i] + e0[i] + h * ed0[i] + 0.5 * h * h * edd0[i];
                x[6 + i] = r.qd[i] + ed0[i] + h * edd0[i];
            }
            c.lyapunov(t0 + h, &x).unwrap()
        };
        let l = v_at(0.0);
        let h = 1e-7;
        let fd = (v_at(h).v_slow - v_at(-h).v_slow) / (2.0 * h);
        assert!(
            (l.vdot_slow - fd).abs() < 1e-5 * fd.abs().max(1e-6),
            "{} vs {fd}",
            l.vdot_slow
        );
        assert_eq!(l.slow_certified, inside);
        if inside {
            let ed2 = ed0[0] * ed0[0] + ed0[1] * ed0[1];
            let want = -(kv + alpha / delta) * ed2;
            assert!((l.vdot_slow - want).abs() < 1e-9 * want.abs());
        }
        assert!(l.v_fast >= 0.0 && l.vdot_fast <= 0.0);
        assert!((l.v - l.v_slow - l.v_fast).abs() < 1e-15 * l.v.abs().max(1.0));
    }
}

/// The bias allocation's rest tensions at the origin are `N / r = 5` N in each tendon,
/// the elastic thesis preset's pretension (docs/models.md 2.2).
#[test]
fn rest_pretension_of_the_bias_allocation() {
    let model = ElasticTendonPositioner::thesis_rig();
    let stiff = model.stiff_limit();
    let design = CompositeDesign::thesis(false).unwrap();
    let f = rest_pretension(&stiff, &design.slow, &[0.0, 0.0]).unwrap();
    for fi in f {
        assert!((fi - 5.0).abs() < 1e-12);
    }
    // Off centre they balance: W(q0) f = 0.
    let q0 = [0.04, 0.0];
    let f = rest_pretension(&stiff, &design.slow, &q0).unwrap();
    let w = stiff.geometry.structure_matrix(&q0).unwrap();
    let net = &w * nalgebra::DVector::from_column_slice(&f);
    assert!(net.norm() < 1e-12 * 5.0, "{net}");
}

/// A design that breaks the rules is refused with the gain's name.
#[test]
fn bad_designs_are_refused() {
    let model = ElasticTendonPositioner::thesis_rig();
    let stiff = model.stiff_limit();
    let reference = circle();
    let mut design = CompositeDesign::thesis(true).unwrap();
    design.fast.k2 = 0.0;
    let e = CompositeController::new(&model, &stiff, &design, &reference).unwrap_err();
    assert!(e.to_string().contains("k2"), "{e}");
    let mut design = CompositeDesign::thesis(true).unwrap();
    design.slow.law = agon_synth::LawKind::from_key("pd-plus").unwrap();
    let e = CompositeController::new(&model, &stiff, &design, &reference).unwrap_err();
    assert!(e.to_string().contains("computed-torque"), "{e}");
    // A stiff model that is not the rig's stiff limit.
    let mut other = stiff.clone();
    other.params.mass *= 2.0;
    let design = CompositeDesign::thesis(true).unwrap();
    assert!(CompositeController::new(&model, &other, &design, &reference).is_err());
}

/// The nominal LQE gain gives a stable estimator at `q = 0`, and the digital observer
/// started 1 mm and 0.1 m/s off converges on the rig held at rest by its pretension.
#[test]
fn observer_converges_at_rest() {
    let model = ElasticTendonPositioner::thesis_rig();
    let lpv = ElasticLpv::new(&model);
    let x_plant = vec![0.0; 12];
    let mut x_true = vec![0.0; lpv.nx()];
    lpv.state_of(&model, &x_plant, &mut x_true).unwrap();
    let mut xhat0 = x_true.clone();
    xhat0[0] += 1e-3;
    xhat0[3] += 0.1;
    let mut obs = ElasticObserver::design(&model, &ObserverDesign::thesis(4), &xhat0).unwrap();
    assert!(obs.poles().iter().all(|p| p.0 < -1.0), "{:?}", obs.poles());
    // At rest with T = r f_0 = 0.05 N m the rig stays put; y = (0, 0, 5, 5, 5, 5).
    let torques = [0.05; 4];
    let y = [0.0, 0.0, 5.0, 5.0, 5.0, 5.0];
    let ts = 1e-4;
    for k in 0..2000 {
        let t = k as f64 * ts;
        obs.advance_to(t).unwrap();
        obs.hold(t, &y, [0.0, 0.0], &torques).unwrap();
    }
    obs.advance_to(0.2).unwrap();
    let xh = obs.estimate();
    for (i, (a, b)) in xh.iter().zip(&x_true).enumerate() {
        let scale = if i < 2 { 1e-9 } else { 1e-6 };
        assert!(
            (a - b).abs() < scale * b.abs().max(1.0),
            "state {i}: {a} vs {b}"
        );
    }
    assert_eq!(obs.velocity(), [xh[2], xh[3]]);
    assert_eq!(obs.tensions(), &xh[8..12]);
}

/// `with_gain` builds the same observer as `design` when handed the design's own gain
/// (one construction path): the same poles (those of `lqe` against the eigenvalues of
/// `F(0) - L H`, to 1e-6 relative) and, from the same start and the same held inputs,
/// the same estimate to rounding. A gain of the wrong shape or with a NaN is an error.
#[test]
fn observer_with_a_given_gain() {
    let model = ElasticTendonPositioner::thesis_rig();
    let mut xhat0 = vec![0.0; 12];
    xhat0[3] = 0.1;
    xhat0[8..].copy_from_slice(&[5.0; 4]);
    let mut lqe = ElasticObserver::design(&model, &ObserverDesign::thesis(4), &xhat0).unwrap();
    let mut given = ElasticObserver::with_gain(&model, lqe.gain(), &xhat0).unwrap();
    assert_eq!(given.gain(), lqe.gain());
    let key = |p: &[(f64, f64)]| {
        let mut v = p.to_vec();
        v.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        v
    };
    for (a, b) in key(lqe.poles()).iter().zip(key(given.poles())) {
        let scale = a.0.hypot(a.1);
        assert!(
            (a.0 - b.0).hypot(a.1 - b.1) < 1e-6 * scale,
            "{a:?} vs {b:?}"
        );
    }
    let y = [0.0, 0.0, 5.0, 5.0, 5.0, 5.0];
    for obs in [&mut lqe, &mut given] {
        for k in 0..100 {
            let t = k as f64 * 1e-4;
            obs.advance_to(t).unwrap();
            obs.hold(t, &y, [0.0, 0.0], &[0.05; 4]).unwrap();
        }
        obs.advance_to(0.01).unwrap();
    }
    for (a, b) in lqe.estimate().iter().zip(given.estimate()) {
        assert!((a - b).abs() <= 1e-12 * a.abs().max(1.0), "{a} vs {b}");
    }
    let wrong = nalgebra::DMatrix::<f64>::zeros(12, 5);
    assert!(matches!(
        ElasticObserver::with_gain(&model, &wrong, &xhat0),
        Err(agon_synth::SynthError::DimensionMismatch { .. })
    ));
    let mut bad = lqe.gain().clone();
    bad[(3, 1)] = f64::NAN;
    assert!(matches!(
        ElasticObserver::with_gain(&model, &bad, &xhat0),
        Err(agon_synth::SynthError::NonFinite { .. })
    ));
    assert!(ElasticObserver::with_gain(&model, lqe.gain(), &xhat0[..11]).is_err());
}

/// The controller is a [`Controller`] for the elastic rig's state and writes
/// finite torques (the thesis preset at rest at the origin, reference at the centre).
#[test]
fn controller_runs_on_the_plant_state() {
    let model = ElasticTendonPositioner::thesis_rig();
    let stiff = model.stiff_limit();
    let reference = Reference::SetPoint { q: vec![0.0, 0.0] };
    let design = CompositeDesign::thesis(true).unwrap();
    let mut c = CompositeController::new(&model, &stiff, &design, &reference).unwrap();
    let mut u = [0.0; 4];
    c.control(0.0, &[0.0; 12], &mut u).unwrap();
    // At rest in equilibrium on the set point: T = T_s = N and eta = 0.
    for ui in u {
        assert!((ui - 0.05).abs() < 1e-12, "{ui}");
    }
    assert!(c.fast_variable().iter().all(|e| e.abs() < 1e-9));
    assert_eq!(c.nu(), model.n_tendons());
    assert_eq!(model.nq(), 6);
}
