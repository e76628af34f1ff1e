//! docs/experiments.md Y8-Y10 (decentralized control [Y97 3.2]) and Y3 (computed torque
//! with pulley friction, with and without the velocity filter [Y97 (4.9)-(4.13)]) on
//! the stiff thesis rig, from typed setups. Each band is the observed figure with a
//! margin and says where the claim comes from.

use agon_plant::sim::ControlMode;
use agon_plant::tendon::TendonGeometry;
use agon_plant::{DcMotor, PlantModel, StiffTendonPositioner, TendonParams};
use agon_synth::{
    AllocationKind, ControllerDesign, DecentralizedDesign, LawKind, PdGains, Reference,
    VelocityFilter, VelocitySource,
};
use agon_verify::{
    run_closed_loop, run_closed_loop_filtered, run_decentralized, ClosedLoopRun, DecentralizedRun,
    DecentralizedSetup, IntegratorKind, Setup, SimulationDesign,
};

/// The thesis's decentralized gains with its observer k = (100, 3100, -3) (Y11) and
/// N = 0.05 N m.
fn design(kp: f64, kv: f64, velocity: VelocitySource) -> DecentralizedDesign {
    DecentralizedDesign {
        kp,
        kv,
        bias_torque: 0.05,
        observer: [100.0, 3100.0, -3.0],
        velocity,
    }
}

/// Y8's gains (wn = 125.6 rad/s, zeta = 0.707) with measured pulley rates.
fn y8_design() -> DecentralizedDesign {
    design(15775.36, 177.6, VelocitySource::Measured)
}

/// The circle of `radius` at 5 rad/s from (0.01, 0.01) m at rest, 3 s, sampled at 1e-4 s.
fn run(radius: f64, d: DecentralizedDesign) -> DecentralizedRun {
    let setup = DecentralizedSetup::thesis_circle(radius, [0.01, 0.01], d).unwrap();
    let run = run_decentralized(&setup).unwrap();
    assert!(run.summary.completed, "{:?}", run.summary.end);
    run
}

/// docs/experiments.md Y8: decentralized control tracks the 3 cm circle from
/// (0.01, 0.01) m and every tension stays positive. Observed (1e-4 s ZOH): orbit error
/// after 1 s 1.05e-5 m (band 5e-5 m, 0.17 % of the radius: "good tracking"), smallest
/// tension 3.04 N at 0.16 s (band > 1 N), largest voltage 7.4 V (< 24 V), the
/// second revolution's orbit error below the first's.
#[test]
fn y8_decentralized_control_tracks_the_3_cm_circle_with_positive_tensions() {
    let r = run(0.03, y8_design());
    let s = &r.summary;
    assert!(s.orbit_error < 5e-5, "{s:?}");
    assert!(s.min_tension.0 > 1.0, "{s:?}");
    assert!(
        s.max_abs_voltage < 24.0 && s.voltage_violations == 0,
        "{s:?}"
    );
    assert!(s.orbit_growth < 1.0, "{s:?}");
    assert_eq!(s.lost_at, None);
    assert_eq!(r.samples.len(), 3001);
    // The per-motor certificate: every V_i falls by more than 1e4 from the start
    // (observed 1e-6 to 1e-8 of V_i(0) at 3 s), but not monotonically: after 1 s it
    // still rises between samples (observed up to 18 % of its value), the coupling
    // through the tensions the decoupled certificate leaves out.
    let (first, last) = (&r.samples[0], r.samples.last().unwrap());
    for (v0, v1) in first.lyapunov.iter().zip(&last.lyapunov) {
        assert!(*v1 < 1e-4 * v0, "{v0} -> {v1}");
    }
    assert!(s.lyapunov_max_rise > 0.0, "{s:?}");
    // The observer follows the true tension variation (docs/models.md 4.5): after
    // 1 s within 5 mN (observed 3 mN) of Delta f = f - T_base / r.
    for smp in r.samples.iter().filter(|x| x.t >= 1.0) {
        for (h, t) in smp.disturbance.iter().zip(&smp.disturbance_true) {
            assert!((h - t).abs() < 5e-3, "t = {}: {h} vs {t}", smp.t);
        }
    }
}

/// docs/experiments.md Y9 claims the loop "works at first, then goes unstable" at 4 cm.
/// Our stiff model does not reproduce the loss of stability (docs/experiments.md says
/// why): over 10 s the orbit error after 1 s stays at 1.9e-5 m and shrinks revolution
/// by revolution. What the larger circle does change, and what the test asserts: the
/// smallest tension falls from Y8's 3.04 N to 1.94 N (band 1.5-2.5 N), the orbit error
/// is larger than Y8's (1.9e-5 vs 1.05e-5 m), and the first-instant torque of motor 1
/// is negative (-3.7e-3 N m: the base torque no longer covers the correction).
#[test]
fn y9_at_4_cm_keeps_tracking_with_a_smaller_tension_margin() {
    let mut setup = DecentralizedSetup::thesis_circle(0.04, [0.01, 0.01], y8_design()).unwrap();
    setup.duration = 10.0;
    let r9 = run_decentralized(&setup).unwrap();
    let s9 = &r9.summary;
    assert!(s9.completed, "{s9:?}");
    assert_eq!(s9.lost_at, None);
    assert!(s9.orbit_error < 5e-5, "{s9:?}");
    assert!(s9.orbit_growth < 1.0, "{s9:?}");
    assert!(s9.min_tension.0 > 1.5 && s9.min_tension.0 < 2.5, "{s9:?}");
    assert!(s9.torque_range[0] < 0.0, "{s9:?}");
    let s8 = run(0.03, y8_design()).summary;
    assert!(s9.orbit_error > s8.orbit_error, "{s9:?} vs {s8:?}");
    assert!(s9.min_tension.0 < s8.min_tension.0 - 0.5);
    // Where the model does break: the smallest tension falls with the radius (in the
    // pull-in transient from (0.01, 0.01), at about 0.13 s) and crosses zero between
    // 5.5 cm (observed 0.086 N) and 5.6 cm (-0.022 N at 0.129 s): a real tendon would
    // go slack there, which the stiff model cannot show.
    let at = |radius: f64| run(radius, y8_design()).summary.min_tension;
    let (f55, f56) = (at(0.055), at(0.056));
    assert!(f55.0 > 0.0 && f56.0 < 0.0, "{f55:?} {f56:?}");
    assert!(f56.1 > 0.1 && f56.1 < 0.2, "{f56:?}");
}

/// docs/experiments.md Y10: with estimated velocities and the thesis's low gains
/// k_v = 15, k_p = 50 the loop has a lower bandwidth and a larger orbit error. The
/// velocities are the filter's, `b s / (s + a) theta` with a = b = 1000 rad/s.
/// Bandwidth: the slowest pole of a motor's error system moves from the observer's -20
/// (Y8) to about -5 (a root of s^2 + 15 s + 50; -4.93 with the filter's lag, band 0.1).
/// Orbit error after 1 s: observed 2.2e-3 m,
/// 210 times Y8's (band: above 1e-3 m and 20 times Y8's), tensions still positive
/// (observed >= 2.6 N).
#[test]
fn y10_estimated_velocities_and_low_gains_lower_the_bandwidth() {
    let f = VelocityFilter::unit_gain(1000.0).unwrap();
    let r10 = run(0.03, design(50.0, 15.0, VelocitySource::Filter(f)));
    let r8 = run(0.03, y8_design());
    let slowest = |r: &DecentralizedRun| {
        r.certificate
            .eigenvalues
            .iter()
            .map(|e| e.0)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    assert!((slowest(&r8) + 20.0).abs() < 1e-6, "{}", slowest(&r8));
    assert!((slowest(&r10) + 5.0).abs() < 0.1, "{}", slowest(&r10));
    let (s10, s8) = (&r10.summary, &r8.summary);
    assert!(s10.orbit_error > 1e-3, "{s10:?}");
    assert!(s10.orbit_error > 20.0 * s8.orbit_error, "{s10:?} vs {s8:?}");
    assert!(s10.min_tension.0 > 1.0, "{s10:?}");
    // The observer's own velocity estimate gives the same picture (observed 3.6e-3 m).
    let ro = run(0.03, design(50.0, 15.0, VelocitySource::Observer));
    assert!(ro.summary.orbit_error > 20.0 * s8.orbit_error);
}

/// The control period matters, the observer states are integrated with the plant in
/// both modes: Y8 continuous (observed orbit error 1.0e-5 m) and sampled at 1e-4 s
/// (1.05e-5 m) agree within a factor 2; a 1 ms period (observed 3.3e-5 m) tracks worse
/// than 1e-4 s.
#[test]
fn y8_sampled_continuous_and_slow_controllers() {
    let base = DecentralizedSetup::thesis_circle(0.03, [0.01, 0.01], y8_design()).unwrap();
    let orbit = |control: ControlMode, step: f64| {
        let mut s = base.clone();
        s.control = control;
        s.integrator = IntegratorKind::Rk4 { step };
        let r = run_decentralized(&s).unwrap();
        assert!(r.summary.completed);
        r.summary.orbit_error
    };
    let sampled = orbit(ControlMode::Sampled { period: 1e-4 }, 1e-4);
    let continuous = orbit(ControlMode::Continuous, 1e-4);
    let slow = orbit(ControlMode::Sampled { period: 1e-3 }, 1e-3);
    assert!(continuous < 2.0 * sampled && sampled < 2.0 * continuous);
    assert!(slow > 2.0 * sampled, "{slow} vs {sampled}");
}

/// Y1/Y3's stiff-rig setup: computed torque through the bias allocation with the bias
/// `n`, pulley friction `alpha`, on the 4 cm circle at 5 rad/s from its start point
/// (0.04, 0) with the reference's velocity (no transient to settle), 3 s, RK4 1e-4 s.
fn ct_setup(alpha: f64, kp: f64, kv: f64, n: f64) -> Setup {
    let a = 0.08;
    let geometry = TendonGeometry::new(&[[-a, 0.0], [0.0, -a], [a, 0.0], [0.0, a]]).unwrap();
    let mut params = TendonParams::thesis();
    params.coulomb_friction = alpha;
    Setup {
        plant: PlantModel::TendonStiff(StiffTendonPositioner::new(geometry, params).unwrap()),
        truth: None,
        motor: DcMotor::clifton_jdth_2250(),
        controller: ControllerDesign {
            law: LawKind::from_key("computed-torque").unwrap(),
            gains: PdGains::from_kp_kv(kp, kv),
            allocation: AllocationKind::Bias { bias_torque: n },
            torque_bounds: [0.0, 1.13],
            bias_torque: n,
        },
        reference: Reference::circle([0.0, 0.0], 0.04, 5.0, 0.0).unwrap(),
        q0: vec![0.04, 0.0],
        qd0: vec![0.0, 0.2],
        simulation: SimulationDesign {
            duration: 3.0,
            output_step: 1e-3,
            integrator: IntegratorKind::Rk4 { step: 1e-4 },
            // The figures of docs/experiments.md Y3 are of the continuous law.
            control: agon_plant::sim::ControlMode::Continuous,
        },
    }
}

/// Largest |radial error| after 0.5 s.
fn orbit(r: &ClosedLoopRun) -> f64 {
    assert!(r.end.completed, "{:?}", r.end);
    r.samples
        .iter()
        .filter(|s| s.t >= 0.5)
        .map(|s| s.radial_error.abs())
        .fold(0.0, f64::max)
}

/// docs/experiments.md Y3: Coulomb friction alpha = 0.2 N at the pulley rims opens an
/// orbit discrepancy that Y1 (no friction) does not have, and the velocity filter makes
/// it worse. Observed: Y1 1.7e-14 m (band 1e-9 m: computed torque is exact without
/// friction); Y3 (kv = 222, kp = 24649, N = 0.05) 4.7e-4 m (band above 1e-4 m);
/// Y3 with the filter a = b = 1000 rad/s 4.81e-4 m, 1.9 % more (band: above 1.005
/// times Y3's); and the filter alone, without friction, already costs 9e-6 m.
#[test]
fn y3_friction_opens_an_orbit_error_and_the_filter_widens_it() {
    let y1 = orbit(&run_closed_loop(&ct_setup(0.0, 15775.36, 177.6, 0.055)).unwrap());
    let y3 = orbit(&run_closed_loop(&ct_setup(0.2, 24649.0, 222.0, 0.05)).unwrap());
    let f = VelocityFilter::unit_gain(1000.0).unwrap();
    let y3f = orbit(&run_closed_loop_filtered(&ct_setup(0.2, 24649.0, 222.0, 0.05), &f).unwrap());
    let nof = orbit(&run_closed_loop_filtered(&ct_setup(0.0, 24649.0, 222.0, 0.05), &f).unwrap());
    assert!(y1 < 1e-9, "{y1}");
    assert!(y3 > 1e-4 && y3 < 1e-3, "{y3}");
    assert!(y3f > 1.005 * y3, "{y3f} vs {y3}");
    assert!(nof > 1e-6 && nof < y3, "{nof}");
}

/// Malformed input is an error, a run that cannot go on is an outcome with its time:
/// a start outside the workspace (|x| + |y| < 0.08 m) and k_p = 0 are refused; the
/// 6 cm circle reaches |x| + |y| = 0.085 m, and the run stops where the reference
/// leaves the workspace (observed t = 0.0881 s, band 0.08-0.1 s), which the summary
/// reports as the time the loop was lost.
#[test]
fn bad_setups_are_errors_and_a_lost_run_says_when() {
    let mut bad = DecentralizedSetup::thesis_circle(0.03, [0.07, 0.02], y8_design()).unwrap();
    assert!(matches!(
        run_decentralized(&bad),
        Err(agon_verify::VerifyError::Synth(_))
    ));
    bad.q0 = [0.01, 0.01];
    bad.design.kp = 0.0;
    assert!(run_decentralized(&bad).is_err());
    let wide = DecentralizedSetup::thesis_circle(0.06, [0.01, 0.01], y8_design()).unwrap();
    let r = run_decentralized(&wide).unwrap();
    let s = &r.summary;
    assert!(!s.completed, "{s:?}");
    let t = s.stopped_at.unwrap();
    assert!(t > 0.08 && t < 0.1, "{s:?}");
    assert_eq!(s.lost_at, Some(t));
    assert!(r.samples.last().unwrap().t <= t);
}
