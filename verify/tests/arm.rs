//! Closed-loop runs of the [TA81] arm under the laws of [TA81] and [K87]:
//! docs/experiments.md T1 (reachability verdict, and convergence on a reachable
//! target), T2 (a path from start to target), T3 (the crank), and the Lyapunov
//! function of every arm law along a continuous run.

use std::sync::Arc;

use agon_plant::chain::{ta81_arm, FramePointMap, Joint, Link, Ta81TaskMap};
use agon_plant::{ChainOutput, OutputMap, SerialChain};
use agon_synth::{
    ControlLaw, CrankFeedback, ExactLinearization, JointPdGravity, Resolution, SynthError,
    TaskDamping, TaskPd,
};
use agon_verify::setup::IntegratorKind;
use agon_verify::{
    run_arm, ArmControl, ArmOutput, ArmReference, ArmRun, ArmSetup, PathProfile, ReachVerdict,
    VerifyError,
};
use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, Vector3};

fn diag(v: &[f64]) -> DMatrix<f64> {
    DMatrix::from_diagonal(&DVector::from_column_slice(v))
}

/// The T1 start: [TA81]'s absolute angles (theta_1, phi_2, phi_3, phi_4) =
/// (0, -0.3, 1.2, 1.57) as relative joint angles theta_k = phi_k - phi_{k-1}
/// (docs/models.md 3): (0, -0.3, 1.5, 0.37).
const T1_Q0: [f64; 4] = [0.0, -0.3, 1.5, 0.37];
/// T1's offset of the target from y(0) ([TA81] sec. 4, docs/experiments.md T1).
const T1_OFFSET: [f64; 4] = [0.4, 0.3, 0.2, 0.0];
/// [TA81]'s W (the feedback spring, our K_p) and Q (the damping, our K_d).
const W: [f64; 4] = [30.0, 30.0, 30.0, 5.0];
const Q: [f64; 4] = [15.0, 20.0, 15.0, 5.0];

fn map() -> Ta81TaskMap {
    Ta81TaskMap::default()
}

fn y_of(q: &[f64]) -> Vec<f64> {
    let mut y = DVector::zeros(4);
    map().output(q, &mut y).unwrap();
    y.as_slice().to_vec()
}

fn offset_target(scale: f64) -> Vec<f64> {
    let y0 = y_of(&T1_Q0);
    (0..4).map(|i| y0[i] + scale * T1_OFFSET[i]).collect()
}

fn task_pd() -> Arc<dyn ControlLaw> {
    Arc::new(TaskPd::new(Arc::new(map()), diag(&W), TaskDamping::Task(diag(&Q))).unwrap())
}

fn t1_setup(law: Arc<dyn ControlLaw>, reference: ArmReference, q0: &[f64]) -> ArmSetup {
    ArmSetup::new(
        ta81_arm().unwrap(),
        ArmOutput::Chain(ChainOutput::Ta81(map())),
        law,
        reference,
        q0.to_vec(),
    )
}

fn continuous(mut s: ArmSetup, duration: f64) -> ArmSetup {
    s.control = ArmControl::Continuous;
    s.integrator = IntegratorKind::Dopri5 {
        rtol: 1e-10,
        atol: 1e-12,
    };
    s.duration = duration;
    s.output_step = 2.5e-4;
    s
}

fn err(s: &agon_verify::ArmSample) -> f64 {
    s.y.iter()
        .zip(&s.y_d)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// docs/experiments.md T1 as stated: the target y(0) + (0.4, 0.3, 0.2, 0) is out of
/// reach. Its distance from the shoulder is |(0.98871, 0.3, 0.95462)| = 1.40671 m
/// against the reach l_2 + l_3 + l_4 = 1.4 m (6.71 mm out); with the hand's last link
/// held at phi_4 = 1.57 the wrist would have to be 1.20352 m from the shoulder against
/// l_2 + l_3 = 1.1 m (0.1035 m out). Both by hand from docs/models.md 3 (band 1e-4 m:
/// the 5-digit hand arithmetic). The run shows where the loop settles: the arm
/// stretches towards the target, V decreases but stays above the spring energy of
/// the position distance, 1/2 * 30 * 0.00671^2 (no reachable y is closer).
#[test]
fn t1_target_is_unreachable_and_the_loop_settles_short_of_it() {
    let target = offset_target(1.0);
    let mut s = t1_setup(task_pd(), ArmReference::SetPoint { y: target }, &T1_Q0);
    s.duration = 6.0;
    s.settle_band = 0.01;
    let run = run_arm(&s).unwrap();
    let sm = &run.summary;
    let reach = sm.reach.as_ref().unwrap();
    assert!(!reach.is_reachable());
    assert!(
        (reach.distance_from_shoulder - 1.40671).abs() < 1e-4,
        "{reach:?}"
    );
    match reach.position {
        ReachVerdict::Unreachable { distance } => assert!((distance - 0.00671).abs() < 1e-4),
        other => panic!("{other:?}"),
    }
    match reach.pose {
        Some(ReachVerdict::Unreachable { distance }) => assert!((distance - 0.1035).abs() < 1e-4),
        other => panic!("{other:?}"),
    }
    assert!(sm.end.completed);
    let floor = 0.5 * 30.0 * 0.00671f64.powi(2);
    assert!(
        sm.v_range[0] >= floor,
        "V fell to {} below the unreachable floor {floor}",
        sm.v_range[0]
    );
    assert!(sm.v_non_increasing, "V rose by {}", sm.v_max_increase);
    assert!(
        sm.settling_time.is_none(),
        "settled at {:?}",
        sm.settling_time
    );
    let f = &sm.final_y;
    let dist = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
    println!(
        "T1 unreachable: final y {:?}, |p| = {dist:.4} m, final error {:?} (|e| = {:.4}), V in {:?}",
        sm.final_y, sm.final_error, sm.final_task_error, sm.v_range
    );
    // The hand ends stretched out towards the target, within 0.1 m of full reach
    // (it is still swinging about the stretched pose at 6 s: the elbow passes the
    // singular straight pose, where J^T W e loses its restoring direction).
    assert!(dist > 1.3 && dist <= 1.4 + 1e-9, "|p| = {dist}");
}

/// docs/experiments.md T1 on a reachable target: the same start, gains and law with
/// half the offset, y(0) + (0.2, 0.15, 0.1, 0) (inside the reach with phi_4 = 1.57
/// by 0.109 m). "Converges smoothly in about 2 s": it enters the 1 cm band (about 4 %
/// of the 0.32 m move) between 1.5 and 2.5 s and never leaves it (that is what the
/// settling time measures; "about 2 s" read as +-25 %); the error norm never grows by
/// more than 1 mm between samples after 0.1 s (no oscillation), and is below 5 mm at
/// 3 s; the feedback torque |tau - g| jumps at t = 0 to at least half of its largest
/// value over the run ("large initial u": a step, not a ramp; T2 compares it).
#[test]
fn t1_on_a_reachable_target_converges_in_about_two_seconds() {
    let mut s = t1_setup(
        task_pd(),
        ArmReference::SetPoint {
            y: offset_target(0.5),
        },
        &T1_Q0,
    );
    s.settle_band = 0.01;
    let run = run_arm(&s).unwrap();
    let sm = &run.summary;
    assert!(sm.reach.as_ref().unwrap().is_reachable());
    let ts = sm.settling_time.unwrap();
    println!(
        "T1 reachable: settling {ts} s, final error {:?}, u_start {} u_max {} tau_max {}",
        sm.final_error, sm.u_start, sm.u_max, sm.tau_max
    );
    assert!((1.5..=2.5).contains(&ts), "settled at {ts} s");
    let mut worst_rise = 0.0f64;
    for w in run.samples.windows(2).filter(|w| w[0].t > 0.1) {
        worst_rise = worst_rise.max(err(&w[1]) - err(&w[0]));
    }
    assert!(worst_rise < 1e-3, "the error rose by {worst_rise}");
    assert!(sm.final_task_error < 5e-3, "{}", sm.final_task_error);
    assert!((max_feedback(&run, 0.0, 0.0) - sm.u_start).abs() < 1e-12);
    assert!(
        sm.u_start >= 0.5 * sm.u_max,
        "u(0) = {} vs max {}",
        sm.u_start,
        sm.u_max
    );
}

/// `max_i |tau_i - g_i|` over `t0 <= t <= t1`.
fn max_feedback(run: &ArmRun, t0: f64, t1: f64) -> f64 {
    let arm = ta81_arm().unwrap();
    let mut g = DVector::zeros(4);
    let mut m = 0.0f64;
    for s in run.samples.iter().filter(|s| s.t >= t0 && s.t <= t1) {
        agon_plant::NaturalSystem::gravity(&arm, &s.q, &mut g).unwrap();
        for i in 0..4 {
            m = m.max((s.tau[i] - g[i]).abs());
        }
    }
    m
}

/// Overshoot past the target along the direction of the move, after `t0`, as a
/// fraction of the move's length (positions only).
fn overshoot(run: &ArmRun, start: &[f64], target: &[f64], t0: f64) -> f64 {
    let d: Vec<f64> = (0..3).map(|i| target[i] - start[i]).collect();
    let len = d.iter().map(|v| v * v).sum::<f64>().sqrt();
    run.samples
        .iter()
        .filter(|s| s.t >= t0)
        .map(|s| (0..3).map(|i| (s.y[i] - target[i]) * d[i]).sum::<f64>() / (len * len))
        .fold(0.0, f64::max)
}

/// docs/experiments.md T2: T1's law and gains tracking a path y_d(t) from y(0) to the
/// reachable T1 target in T = 2 s (the time T1 takes). With the constant-velocity path
/// (velocity jumps at 0 and T, the straight line of [TA81] sec. 5) the initial
/// feedback torque is less than half of T1's (e(0) = 0: only the damping of the
/// velocity jump acts), and the hand overshoots the target after t = T, where y_d
/// stops at once (the PD without feedforward lags the moving y_d and, when y_d halts,
/// runs past it). A minimum-jerk path (no jump) starts with u = 0; it overshoots too,
/// by its own lag (recorded, not asserted either way). The halving band: T1's initial |u| is |J^T W e(0)| with |e(0)| =
/// 0.32 m, T2's is |J^T Q v| with |v| = 0.16 m/s and Q ~ W / 2: about a quarter.
#[test]
fn t2_a_path_avoids_the_large_initial_u_and_overshoots_where_its_velocity_jumps() {
    let start = y_of(&T1_Q0);
    let target = offset_target(0.5);
    let t1 = run_arm(&t1_setup(
        task_pd(),
        ArmReference::SetPoint { y: target.clone() },
        &T1_Q0,
    ))
    .unwrap();
    let path = |profile| ArmReference::Path {
        start: start.clone(),
        target: target.clone(),
        duration: 2.0,
        profile,
    };
    let ramp = run_arm(&t1_setup(task_pd(), path(PathProfile::Ramp), &T1_Q0)).unwrap();
    let smooth = run_arm(&t1_setup(task_pd(), path(PathProfile::Quintic), &T1_Q0)).unwrap();
    let (u1, u2) = (t1.summary.u_start, ramp.summary.u_start);
    let (o_ramp, o_smooth) = (
        overshoot(&ramp, &start, &target, 2.0),
        overshoot(&smooth, &start, &target, 2.0),
    );
    let o_t1 = overshoot(&t1, &start, &target, 0.0);
    println!(
        "T2: u_start T1 {u1:.4} ramp {u2:.4} quintic {:.4}; overshoot after T: ramp {o_ramp:.4} quintic {o_smooth:.4} (T1 set point {o_t1:.4}); final errors ramp {:.2e} quintic {:.2e}",
        smooth.summary.u_start, ramp.summary.final_task_error, smooth.summary.final_task_error
    );
    assert!(u2 < 0.5 * u1, "T2 initial |u| {u2} vs T1 {u1}");
    assert!(
        smooth.summary.u_start < 1e-9,
        "a minimum-jerk path starts at rest: {}",
        smooth.summary.u_start
    );
    assert!(
        o_ramp > 1e-3,
        "no overshoot after the velocity jump: {o_ramp}"
    );
}

/// The T3 setup: [TA81]'s absolute angles (0, -0.7, 1.5, 1.57) as relative angles
/// (0, -0.7, 2.2, 0.07); a crank on the shoulder's vertical axis whose radius and
/// height are the hand's at the start (so the start satisfies the constraint); one
/// turn in 10 s; W = Q = diag(200, 5, 15, 3).
fn t3_setup(feedback: CrankFeedback, duration: f64) -> ArmSetup {
    // The same closed loop `agon reproduce` runs for T3.
    agon_verify::reproduce::t3_setup(feedback, duration).unwrap()
}

/// docs/experiments.md T3: over one turn (10 s) the hand stays on the crank circle
/// (the constraint drift below 1e-6 m: Baumgarte's alpha = beta = 20/s against RK4's
/// 1e-4 s local error, which leaves ~1e-9 m; the band is the "almost exactly" of the
/// paper with margin), the crank angle tracks phi_d(t) to within 0.1 rad when all
/// coordinates are fed back, and feeding back phi alone leaves the wrist phi_4
/// without spring or damper: its error is larger than with the free pair (phi, phi_4).
#[test]
fn t3_the_hand_traces_the_crank_and_feeding_back_phi_alone_is_worse() {
    let mut rows = Vec::new();
    for fb in [
        CrankFeedback::All,
        CrankFeedback::Free,
        CrankFeedback::CrankAngleOnly,
    ] {
        let run = run_arm(&t3_setup(fb, 10.0)).unwrap();
        let sm = &run.summary;
        assert!(sm.end.completed, "{fb:?}: {:?}", sm.end);
        let drift = sm.constraint_drift.unwrap();
        let phi_err = run
            .samples
            .iter()
            .map(|s| (s.y[1] - s.y_d[1]).abs())
            .fold(0.0, f64::max);
        let phi4_err = run
            .samples
            .iter()
            .map(|s| (s.y[3] - s.y_d[3]).abs())
            .fold(0.0, f64::max);
        println!(
            "T3 {fb:?}: drift {drift:.3e} m, rate drift {:.3e} m/s, max |phi - phi_d| {phi_err:.4} rad, max |phi4 - phi4_d| {phi4_err:.4} rad, tau_max {:.3}",
            sm.constraint_rate_drift.unwrap(), sm.tau_max
        );
        assert!(drift < 1e-6, "{fb:?}: drift {drift}");
        rows.push((fb, phi_err, phi4_err));
    }
    assert!(rows[0].1 < 0.1, "all coordinates: phi error {}", rows[0].1);
    assert!(
        rows[2].2 > rows[1].2,
        "phi alone: wrist error {} vs free pair {}",
        rows[2].2,
        rows[1].2
    );
}

/// A planar 3-link arm with its tip (x, y): a redundant map for the M-weighted law.
fn planar_3link() -> (SerialChain, FramePointMap) {
    let ls = [0.5, 0.4, 0.3];
    let (mut joints, mut links) = (Vec::new(), Vec::new());
    for (k, &l) in ls.iter().enumerate() {
        let place = if k == 0 { 0.0 } else { ls[k - 1] };
        joints.push(
            Joint::revolute(&format!("q{}", k + 1), Vector3::z())
                .with_placement(Rotation3::identity(), Vector3::new(place, 0.0, 0.0)),
        );
        let izz = l * l / 12.0;
        links.push(Link::new(
            &format!("link{}", k + 1),
            1.0,
            Vector3::new(l / 2.0, 0.0, 0.0),
            Matrix3::from_diagonal(&Vector3::new(0.0, izz, izz)),
        ));
    }
    let chain = SerialChain::with_gravity(joints, links, Vector3::new(0.0, -9.8, 0.0)).unwrap();
    let map = FramePointMap::with_rows(&chain, Vector3::new(0.3, 0.0, 0.0), &[0, 1]).unwrap();
    (chain, map)
}

/// Checks a continuous run's Lyapunov record: V non-increasing (the summary's test,
/// increases below 1e-9 max(V(0), 1): DOPRI5 at rtol 1e-10 puts V's own error near
/// 1e-10 V), and the analytic Vdot against the central difference of V on the 0.25 ms
/// grid (band 1e-3 of max |Vdot|: the difference's truncation error dt^2/6 |V'''| is
/// ~1e-5 of it for closed-loop rates up to ~50 rad/s).
fn check_lyapunov(name: &str, run: &ArmRun) {
    let sm = &run.summary;
    assert!(sm.end.completed, "{name}: {:?}", sm.end);
    assert!(
        sm.v_non_increasing,
        "{name}: V rose by {}",
        sm.v_max_increase
    );
    let s = &run.samples;
    let vmax = s.iter().map(|x| x.vdot.abs()).fold(0.0, f64::max);
    assert!(vmax > 0.0, "{name}: V never moved");
    let mut worst = 0.0f64;
    for k in 1..s.len() - 1 {
        let fd = (s[k + 1].v - s[k - 1].v) / (s[k + 1].t - s[k - 1].t);
        worst = worst.max((fd - s[k].vdot).abs());
        assert!(
            s[k].vdot <= 1e-12 * vmax,
            "{name}: Vdot = {} > 0 at t = {}",
            s[k].vdot,
            s[k].t
        );
    }
    println!("{name}: V from {:.4e} to {:.4e}, worst |dV/dt - Vdot| = {worst:.2e} of max |Vdot| {vmax:.3e}", s[0].v, s[s.len() - 1].v);
    assert!(
        worst <= 1e-3 * vmax,
        "{name}: finite difference off by {worst} (max |Vdot| {vmax})"
    );
}

/// Every arm law's Lyapunov function along a continuous run (docs/models.md 4.1, 4.2):
/// joint PD + gravity [TA81 (22)] to a joint set point, task PD [TA81 (32)] and its
/// joint-damping form (38) to the reachable T1 target, exact linearization [K87 (23)]
/// to it, and the M-weighted exact linearization on a redundant planar arm.
#[test]
fn every_arm_law_has_a_decreasing_lyapunov_function_that_matches_its_derivative() {
    let y = ArmReference::SetPoint {
        y: offset_target(0.5),
    };
    let joint =
        JointPdGravity::new(diag(&[20.0, 20.0, 10.0, 5.0]), diag(&[5.0, 5.0, 2.0, 1.0])).unwrap();
    let joint_ref = ArmReference::SetPoint {
        y: vec![0.3, 0.2, 1.0, 0.6],
    };
    let el = ExactLinearization::new(
        Arc::new(map()),
        diag(&[25.0; 4]),
        diag(&[10.0; 4]),
        Resolution::MinimumNorm,
    )
    .unwrap();
    let task_joint = TaskPd::new(
        Arc::new(map()),
        diag(&W),
        TaskDamping::Joint(diag(&[3.0, 3.0, 2.0, 1.0])),
    )
    .unwrap();
    let cases: Vec<(&str, Arc<dyn ControlLaw>, ArmReference)> = vec![
        ("joint PD + gravity", Arc::new(joint), joint_ref),
        ("task PD", task_pd(), y.clone()),
        ("task PD, joint damping", Arc::new(task_joint), y.clone()),
        ("exact linearization", Arc::new(el), y),
    ];
    for (name, law, r) in cases {
        let run = run_arm(&continuous(t1_setup(law, r, &T1_Q0), 1.0)).unwrap();
        check_lyapunov(name, &run);
    }
    let (chain, tip) = planar_3link();
    let out = ChainOutput::Point(tip.clone());
    let law = ExactLinearization::new(
        Arc::new(tip),
        diag(&[25.0; 2]),
        diag(&[10.0; 2]),
        Resolution::MassWeighted,
    )
    .unwrap();
    let q0 = vec![0.3, 0.8, 0.6];
    let s = ArmSetup::new(
        chain,
        ArmOutput::Chain(out),
        Arc::new(law),
        ArmReference::SetPoint { y: vec![0.4, 0.6] },
        q0,
    );
    check_lyapunov(
        "exact linearization, M-weighted, redundant",
        &run_arm(&continuous(s, 1.0)).unwrap(),
    );
}

/// K2 in a run: exact linearization started at the upright arm refuses with the
/// configuration and the smallest singular value, as an error of the run (no torques).
#[test]
fn a_run_started_at_a_singular_configuration_is_refused() {
    let el = ExactLinearization::new(
        Arc::new(map()),
        diag(&[25.0; 4]),
        diag(&[10.0; 4]),
        Resolution::MinimumNorm,
    )
    .unwrap();
    let s = t1_setup(
        Arc::new(el),
        ArmReference::SetPoint {
            y: offset_target(0.5),
        },
        &[0.0; 4],
    );
    match run_arm(&s) {
        Err(VerifyError::Synth(SynthError::SingularJacobian { q, sigma_min, .. })) => {
            assert_eq!(q, vec![0.0; 4]);
            assert!(sigma_min < 1e-12);
        }
        other => panic!("expected the refusal, got {:?}", other.map(|r| r.summary)),
    }
}

/// The time series `agon simulate` writes: t, q1..q4, qd1..qd4, y1..y4, yd1..yd4,
/// tau1..tau4, one row per output sample.
#[test]
fn the_arm_time_series_has_the_documented_columns() {
    let mut s = t1_setup(
        task_pd(),
        ArmReference::SetPoint {
            y: offset_target(0.5),
        },
        &T1_Q0,
    );
    s.duration = 0.01;
    let run = run_arm(&s).unwrap();
    let h = run.csv_header().join(",");
    assert_eq!(
        h,
        "t,q1,q2,q3,q4,qd1,qd2,qd3,qd4,y1,y2,y3,y4,yd1,yd2,yd3,yd4,tau1,tau2,tau3,tau4"
    );
    let csv = run.to_csv();
    assert_eq!(csv.lines().count(), 1 + run.samples.len());
    assert_eq!(run.samples.len(), 11);
    assert_eq!(run.csv_row(0).unwrap().len(), 21);
}

/// A reference of the wrong dimension for the law's space is refused before simulating.
#[test]
fn a_reference_of_the_wrong_dimension_is_refused() {
    let s = t1_setup(
        task_pd(),
        ArmReference::SetPoint { y: vec![0.5, 0.1] },
        &T1_Q0,
    );
    let e = run_arm(&s).unwrap_err();
    assert!(e.to_string().contains("reference"), "{e}");
}

/// The crank law's Lyapunov function along the constrained run (continuous, DOPRI5):
/// the constraint force `A^T lambda` does no work on the crank (`A qd = 0`), so the
/// analytic `Hdot = -ydot^T K_d edot - e^T K_p yd_d` of [`TaskPd`] holds along it and
/// matches the central difference of `H` (band as in `check_lyapunov`). `H` is not
/// monotone here: `phi_d` moves, and the `-e^T K_p yd_d` term is positive while `phi`
/// lags.
#[test]
fn the_crank_laws_lyapunov_derivative_holds_under_the_constraint() {
    let s = continuous(t3_setup(CrankFeedback::All, 2.0), 2.0);
    let run = run_arm(&s).unwrap();
    assert!(run.summary.end.completed);
    assert!(run.summary.constraint_drift.unwrap() < 1e-6);
    let x = &run.samples;
    let vmax = x.iter().map(|p| p.vdot.abs()).fold(0.0, f64::max);
    let mut worst = 0.0f64;
    for k in 1..x.len() - 1 {
        let fd = (x[k + 1].v - x[k - 1].v) / (x[k + 1].t - x[k - 1].t);
        worst = worst.max((fd - x[k].vdot).abs());
    }
    println!("crank: worst |dH/dt - Hdot| = {worst:.2e} of max |Hdot| {vmax:.3e}");
    assert!(vmax > 0.0);
    assert!(
        worst <= 1e-3 * vmax,
        "finite difference off by {worst} (max |Hdot| {vmax})"
    );
}
