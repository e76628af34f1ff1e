//! The decentralized controller [Y97 3.2] and the velocity filter [Y97 (4.9)-(4.18)]
//! against closed forms: the per-motor error matrix's poles, the base torque's null
//! space, the command at a matched state, the filter's ramp response and the
//! Lyapunov function (4.17)-(4.18) along a simulated set-point loop.

use agon_plant::sim::{simulate, FnDynamics, Method, SimOptions, ZeroController};
use agon_plant::{NaturalSystem, StiffTendonPositioner};
use agon_synth::{
    motor_certificate, DecentralizedController, DecentralizedDesign, Reference, VelocityFilter,
    VelocitySource,
};
use nalgebra::DVector;

fn design(kp: f64, kv: f64, velocity: VelocitySource) -> DecentralizedDesign {
    DecentralizedDesign {
        kp,
        kv,
        bias_torque: 0.05,
        observer: [100.0, 3100.0, -3.0],
        velocity,
    }
}

fn sorted_re(c: &agon_synth::MotorCertificate) -> Vec<(f64, f64)> {
    let mut e = c.eigenvalues.clone();
    e.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    e
}

/// docs/experiments.md Y11: the thesis's k = (100, 3100, -3) on the rig (r/J = 1e4)
/// place the observer's poles at -20, -30, -50. The motor's error system is a
/// cascade (observer error drives the tracking error, not back), so its eigenvalues
/// are those poles and the roots of s^2 + k_v s + k_p: for Y8's k_v = 177.6,
/// k_p = 15775.36 (zeta = 0.707, wn = 125.6) -88.8 +- 88.82i. Tolerance 1e-9
/// relative (a 5 x 5 eigenvalue problem).
#[test]
fn y11_observer_poles_in_the_motor_error_system() {
    let c = motor_certificate(
        &design(15775.36, 177.6, VelocitySource::Measured),
        0.01,
        1e-6,
    )
    .unwrap();
    assert!(c.hurwitz);
    let wd = (15775.36f64 - 88.8 * 88.8).sqrt();
    let want = [
        (-88.8, -wd),
        (-88.8, wd),
        (-50.0, 0.0),
        (-30.0, 0.0),
        (-20.0, 0.0),
    ];
    for (got, want) in sorted_re(&c).iter().zip(want) {
        assert!(
            (got.0 - want.0).abs() < 1e-9 * 100.0 && (got.1 - want.1).abs() < 1e-9 * 100.0,
            "{got:?} vs {want:?}"
        );
    }
    // P solves F^T P + P F = -I and is positive definite.
    let p = c.p.clone().unwrap();
    let res = c.f.transpose() * &p + &p * &c.f + nalgebra::DMatrix::identity(5, 5);
    assert!(res.norm() < 1e-9 * p.norm(), "{}", res.norm());
    assert!(p.clone().cholesky().is_some());
    let v = c.value(&[1.0, 0.0, 0.0, 0.0, 0.0]).unwrap();
    assert!((v.v - p[(0, 0)]).abs() < 1e-15 && v.vdot == -1.0);
}

/// Y10's low gains with the observer's velocity (k_v = 15, k_p = 50): the error
/// system stays Hurwitz; with the filter (a = b = 1000) it has six states.
#[test]
fn y10_certificates_exist_for_both_estimated_velocities() {
    let obs = motor_certificate(&design(50.0, 15.0, VelocitySource::Observer), 0.01, 1e-6).unwrap();
    assert!(obs.hurwitz && obs.p.is_some());
    let f = VelocityFilter::unit_gain(1000.0).unwrap();
    let fil =
        motor_certificate(&design(50.0, 15.0, VelocitySource::Filter(f)), 0.01, 1e-6).unwrap();
    assert!(fil.hurwitz && fil.p.is_some());
    assert_eq!(fil.f.nrows(), 6);
    // An observer with the wrong sign of k_3 is not refused: the certificate says no.
    let mut bad = design(50.0, 15.0, VelocitySource::Measured);
    bad.observer[2] = 3.0;
    let c = motor_certificate(&bad, 0.01, 1e-6).unwrap();
    assert!(!c.hurwitz && c.p.is_none());
}

/// At rest on a set point with every estimate zero: `theta = theta_d = 0`, so the
/// correction is `J thetadd_d = 0` and the torque is the base torque, which lies in
/// the null space of `B = r W(q)` ([Y97 (3.31)]; at q = (0.01, -0.02) checked to
/// 1e-15 N m^2) and equals `N` on every motor at the origin (`W W^T = 2 I`, the
/// projection of `(N, N, N, N)` onto null(W) is itself).
#[test]
fn the_base_torque_lies_in_the_null_space() {
    let rig = StiffTendonPositioner::thesis_rig();
    for q0 in [[0.0, 0.0], [0.01, -0.02]] {
        let reference = Reference::SetPoint { q: q0.to_vec() };
        let mut c = DecentralizedController::new(
            &rig,
            design(2500.0, 50.0, VelocitySource::Measured),
            &reference,
            &q0,
        )
        .unwrap();
        let xc = c.initial_states();
        c.command_into(0.0, &q0, &[0.0, 0.0], &xc).unwrap();
        let cmd = c.command();
        assert!(cmd.correction.iter().all(|d| d.abs() < 1e-18), "{cmd:?}");
        assert_eq!(cmd.torques, cmd.base);
        let w = rig
            .generalized_force(&q0, &[0.0, 0.0], &cmd.torques)
            .unwrap();
        assert!(w.norm() < 1e-15, "{w}");
        if q0 == [0.0, 0.0] {
            assert!(cmd.base.iter().all(|t| (t - 0.05).abs() < 1e-15));
        }
        // The observer rests too: zero innovation, zero input.
        let mut rates = vec![1.0; xc.len()];
        c.state_rates_into(&q0, &xc, &cmd.correction, &mut rates)
            .unwrap();
        assert!(rates.iter().all(|r| *r == 0.0));
    }
}

/// The motors' reference through the tendon lengths: on the circle of radius 0.03 at
/// 5 rad/s, tendon 3 (P_3 = (a, 0)) at t = 0 (q_d = (0.03, 0), qd_d = (0, 0.15))
/// has `thetad_d = b_3^T qd_d / r = 0` and
/// `thetadd_d = (b_3^T qdd_d + bdot_3^T qd_d) / r = (-0.75 - 0.15^2 / 0.05) / 0.01 = -120`
/// rad/s^2 (`qdd_d = (-0.75, 0)`, `b_3 = (1, 0)`, `l_3 = 0.05`,
/// `bdot_3 = -(qd_d - b_3 b_3^T qd_d) / l_3 = (0, -3)`): the tendon pays out faster.
#[test]
fn the_motor_reference_follows_the_tendon_lengths() {
    let rig = StiffTendonPositioner::thesis_rig();
    let reference = Reference::circle([0.0, 0.0], 0.03, 5.0, 0.0).unwrap();
    let mut c = DecentralizedController::new(
        &rig,
        design(2500.0, 50.0, VelocitySource::Measured),
        &reference,
        &[0.03, 0.0],
    )
    .unwrap();
    let xc = c.initial_states();
    c.command_into(0.0, &[0.03, 0.0], &[0.0, 0.15], &xc)
        .unwrap();
    let cmd = c.command();
    assert!(cmd.theta_d[2].abs() < 1e-15 && cmd.thetad_d[2].abs() < 1e-12);
    assert!(
        (cmd.thetadd_d[2] + 120.0).abs() < 1e-9,
        "{}",
        cmd.thetadd_d[2]
    );
    // Started on the reference with its velocity: the correction is J thetadd_d.
    assert!((cmd.correction[2] + 1e-6 * 120.0).abs() < 1e-15);
}

/// The filter's response to a ramp `y = v t` from rest with `a = b`: `xi' = a (b v t - xi)`
/// gives `vhat = v (1 - e^(-a t))`. RK4 with h = 1e-5 against the closed form, to 1e-9.
#[test]
fn the_velocity_filter_differentiates_a_ramp() {
    let f = VelocityFilter::unit_gain(200.0).unwrap();
    let v = 0.3;
    let dyn_ = FnDynamics::new(1, 0, |t: f64, x: &[f64], _u: &[f64], xd: &mut [f64]| {
        xd[0] = f.rate(v * t, x[0]);
        Ok(())
    });
    let opts = SimOptions::new(0.0, 0.05, 0.01, Method::Rk4 { h: 1e-5 });
    let traj = simulate(&dyn_, &mut ZeroController::new(0), &[0.0], &opts).unwrap();
    for (i, &t) in traj.t.iter().enumerate() {
        let xi = traj.x_at(i).unwrap()[0];
        let exact = v * (1.0 - (-200.0 * t).exp());
        assert!((f.estimate(v * t, xi) - exact).abs() < 1e-9, "t = {t}");
    }
    assert!(VelocityFilter::new(0.0, 1.0).is_err());
    assert!(VelocityFilter::new(1.0, f64::NAN).is_err());
}

/// [Y97 (4.17)-(4.18)] along a simulated loop: the stiff rig under the set-point law
/// `w = -k_p (q - q_d) - k_v vhat` (g = 0) with the filtered velocity (a = 300,
/// b = 200), from 1 cm off the target at rest. `V` never rises between samples
/// (beyond 1e-9 of V(0): RK4 rounding), it falls by more than 99 % in 1 s, and its
/// analytic `Vdot` matches the finite difference of `V` to 1 % of max |Vdot|.
#[test]
fn the_filter_lyapunov_function_decreases_along_a_set_point_loop() {
    let rig = StiffTendonPositioner::thesis_rig();
    let f = VelocityFilter::new(300.0, 200.0).unwrap();
    // M(0) = 3e-6 kg m^2 (docs/models.md 2.5): k_p / M = 2500 1/s^2, k_v / M = 50 1/s.
    let (kp, kv) = (7.5e-3, 1.5e-4);
    let q_d = [0.01, -0.005];
    let dyn_ = FnDynamics::new(6, 0, |_t: f64, x: &[f64], _u: &[f64], xd: &mut [f64]| {
        let (q, qd, xi) = (&x[..2], &x[2..4], &x[4..]);
        let w: Vec<f64> = (0..2)
            .map(|k| -kp * (q[k] - q_d[k]) - kv * f.estimate(q[k], xi[k]))
            .collect();
        let mut qdd = DVector::zeros(2);
        rig.forward_dynamics(q, qd, &w, &mut qdd)?;
        xd[..2].copy_from_slice(qd);
        xd[2..4].copy_from_slice(qdd.as_slice());
        for k in 0..2 {
            xd[4 + k] = f.rate(q[k], xi[k]);
        }
        Ok(())
    });
    let x0 = [
        0.0,
        0.0,
        0.0,
        0.0,
        f.initial_state(0.0, 0.0),
        f.initial_state(0.0, 0.0),
    ];
    let dt = 1e-3;
    let opts = SimOptions::new(0.0, 1.0, dt, Method::Rk4 { h: 1e-5 });
    let traj = simulate(&dyn_, &mut ZeroController::new(0), &x0, &opts).unwrap();
    let vals: Vec<_> = (0..traj.len())
        .map(|i| {
            let x = traj.x_at(i).unwrap();
            f.pd_lyapunov(&rig, (kp, kv), (&x[..2], &x[2..4]), &q_d, &x[4..])
                .unwrap()
        })
        .collect();
    let v0 = vals[0].v;
    let max_vdot = vals.iter().map(|v| v.vdot.abs()).fold(0.0, f64::max);
    for k in 1..vals.len() - 1 {
        assert!(vals[k].v <= vals[k - 1].v + 1e-9 * v0, "rise at {k}");
        let fd = (vals[k + 1].v - vals[k - 1].v) / (2.0 * dt);
        assert!(
            (fd - vals[k].vdot).abs() < 1e-2 * max_vdot,
            "{k}: {fd} vs {}",
            vals[k].vdot
        );
    }
    assert!(vals.last().unwrap().v < 1e-2 * v0);
}

/// The measured-angle entry points (an elastic rig's own pulley coordinates) give the
/// stiff rig's command and rates when fed the stiff angles
/// `theta_i = (l_i(q0) - l_i(q)) / r`, `thetad_i = b_i^T qd / r`: equal to 1e-15
/// relative (the same arithmetic on equal inputs, up to the angles' rounding).
#[test]
fn the_measured_angle_entry_points_agree_with_the_stiff_angles() {
    let rig = StiffTendonPositioner::thesis_rig();
    let reference = Reference::circle([0.0, 0.0], 0.03, 5.0, 0.4).unwrap();
    let f = VelocityFilter::unit_gain(500.0).unwrap();
    let q0 = [0.01, 0.01];
    let mut c = DecentralizedController::new(
        &rig,
        design(15775.36, 177.6, VelocitySource::Filter(f)),
        &reference,
        &q0,
    )
    .unwrap();
    let xc: Vec<f64> = (0..c.n_states()).map(|i| 1e-3 * (i as f64).sin()).collect();
    let (q, qd) = ([0.012, 0.004], [0.05, -0.1]);
    c.command_into(0.3, &q, &qd, &xc).unwrap();
    let stiff = c.command().clone();
    let mut r1 = vec![0.0; xc.len()];
    c.state_rates_into(&q, &xc, &stiff.correction, &mut r1)
        .unwrap();
    c.command_with_angles_into(0.3, &q, &stiff.theta, &stiff.thetad, &xc)
        .unwrap();
    let meas = c.command().clone();
    let mut r2 = vec![0.0; xc.len()];
    c.state_rates_with_angles_into(&stiff.theta, &xc, &stiff.correction, &mut r2)
        .unwrap();
    for (a, b) in stiff.torques.iter().zip(&meas.torques) {
        assert!((a - b).abs() <= 1e-15 * a.abs().max(1e-3), "{a} vs {b}");
    }
    for (a, b) in r1.iter().zip(&r2) {
        assert!((a - b).abs() <= 1e-12 * a.abs().max(1.0), "{a} vs {b}");
    }
    assert!(c
        .command_with_angles_into(0.3, &q, &[0.0; 3], &stiff.thetad, &xc)
        .is_err());
}
