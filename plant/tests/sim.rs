//! Tests of `agon_plant::sim`: convergence orders, global errors against closed-form
//! solutions, energy conservation, events, sampled control and bad input.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::cell::RefCell;
use std::f64::consts::PI;

use nalgebra::{DMatrix, DVector};

use agon_plant::sim::{
    simulate, total_energy, Controller, Direction, Dopri5Options, Dynamics, EventAction, EventSpec,
    FnController, FnDynamics, Method, NaturalSystemDynamics, SimOptions, SimStatus, StepControl,
    Tolerance, Trajectory, ZeroController, NON_FINITE_EVENT,
};
use agon_plant::{NaturalSystem, PlantError, Result};

// ---------------------------------------------------------------------------
// Problems with closed-form solutions.

/// `xd = -x + sin t`, `x(0) = 1`. Closed form (variation of constants):
/// `x(t) = 3/2 e^-t + (sin t - cos t) / 2`.
fn forced_decay() -> impl Dynamics {
    FnDynamics::new(1, 0, |t, x: &[f64], _u: &[f64], xd: &mut [f64]| {
        xd[0] = -x[0] + t.sin();
        Ok(())
    })
}
fn forced_decay_exact(t: f64) -> f64 {
    1.5 * (-t).exp() + 0.5 * (t.sin() - t.cos())
}

/// Harmonic oscillator `x0d = x1`, `x1d = -x0`, `x(0) = (1, 0)`:
/// `x(t) = (cos t, -sin t)`.
fn oscillator() -> impl Dynamics {
    FnDynamics::new(2, 0, |_t, x: &[f64], _u: &[f64], xd: &mut [f64]| {
        xd[0] = x[1];
        xd[1] = -x[0];
        Ok(())
    })
}

/// Logistic equation `xd = x (1 - x)`, `x(0) = 0.1`:
/// `x(t) = 1 / (1 + 9 e^-t)` (separation of variables).
fn logistic() -> impl Dynamics {
    FnDynamics::new(1, 0, |_t, x: &[f64], _u: &[f64], xd: &mut [f64]| {
        xd[0] = x[0] * (1.0 - x[0]);
        Ok(())
    })
}

fn dopri(tol: f64) -> Method {
    Method::dopri5(tol, tol)
}

fn run(dynamics: &dyn Dynamics, x0: &[f64], opts: &SimOptions) -> Trajectory {
    let mut ctrl = ZeroController::new(dynamics.nu());
    simulate(dynamics, &mut ctrl, x0, opts).unwrap()
}

/// Largest error over the output grid against `exact(t)` (all components).
fn max_error(traj: &Trajectory, exact: impl Fn(f64) -> Vec<f64>) -> f64 {
    let mut e: f64 = 0.0;
    for (i, &t) in traj.t.iter().enumerate() {
        let x = traj.x_at(i).unwrap();
        for (a, b) in x.iter().zip(exact(t)) {
            e = e.max((a - b).abs());
        }
    }
    e
}

// ---------------------------------------------------------------------------
// RK4

#[test]
fn rk4_is_fourth_order() {
    // Reference: forced_decay's closed form. Global error of RK4 is O(h^4)
    // [HNW93] II.3 Theorem 3.6, so halving h divides it by 2^4.
    let d = forced_decay();
    let hs = [0.1, 0.05, 0.025];
    let errs: Vec<f64> = hs
        .iter()
        .map(|&h| {
            let opts = SimOptions::new(0.0, 2.0, 0.2, Method::Rk4 { h });
            let traj = run(&d, &[1.0], &opts);
            assert_eq!(traj.status, SimStatus::Completed);
            assert_eq!(traj.len(), 11);
            assert!((traj.t[10] - 2.0).abs() == 0.0);
            max_error(&traj, |t| vec![forced_decay_exact(t)])
        })
        .collect();
    for w in errs.windows(2) {
        let order = (w[0] / w[1]).log2();
        println!("rk4 errors {errs:?}, observed order {order:.3}");
        assert!((order - 4.0).abs() < 0.3, "order {order}");
    }
}

#[test]
fn rk4_counts_four_evaluations_per_step() {
    // 1 (initial) + 4 per step with f(t1, x1) reused as the next k1.
    let d = forced_decay();
    let opts = SimOptions::new(0.0, 1.0, 0.1, Method::Rk4 { h: 0.01 });
    let traj = run(&d, &[1.0], &opts);
    assert_eq!(traj.stats.steps_accepted, 100);
    assert_eq!(traj.stats.rhs_evals, 1 + 4 * 100);
    assert_eq!(traj.stats.steps_rejected, 0);
}

#[test]
fn output_grid_ends_at_tf_with_a_short_last_interval() {
    // Grid t0 + k dt_out, then tf (0, 0.4, 0.8, 1.0) for the adaptive method.
    let d = oscillator();
    let opts = SimOptions::new(0.0, 1.0, 0.4, dopri(1e-8));
    let traj = run(&d, &[1.0, 0.0], &opts);
    assert_eq!(traj.t, vec![0.0, 0.4, 0.8, 1.0]);
    let e = max_error(&traj, |t| vec![t.cos(), -t.sin()]);
    assert!(e < 1e-7, "{e}");
}

// ---------------------------------------------------------------------------
// DOPRI5

fn dopri_error_sweep(
    d: &dyn Dynamics,
    x0: &[f64],
    tf: f64,
    exact: impl Fn(f64) -> Vec<f64>,
) -> Vec<(f64, f64, usize)> {
    [1e-6, 1e-8, 1e-10]
        .iter()
        .map(|&tol| {
            let opts = SimOptions::new(0.0, tf, 0.25, dopri(tol));
            let traj = run(d, x0, &opts);
            assert_eq!(traj.status, SimStatus::Completed);
            (tol, max_error(&traj, &exact), traj.stats.rhs_evals)
        })
        .collect()
}

#[test]
fn dopri5_global_error_on_the_oscillator() {
    // Reference: x(t) = (cos t, -sin t); error on the output grid, which comes from
    // the dense output, over about three periods.
    let r = dopri_error_sweep(&oscillator(), &[1.0, 0.0], 20.0, |t| {
        vec![t.cos(), -t.sin()]
    });
    println!("oscillator (tol, max error, rhs evals): {r:?}");
    for &(tol, e, _) in &r {
        assert!(e < 100.0 * tol, "tol {tol}: error {e}");
    }
    for w in r.windows(2) {
        assert!(w[1].1 < w[0].1, "error does not decrease: {r:?}");
        assert!(w[1].2 > w[0].2);
    }
}

#[test]
fn dopri5_global_error_on_the_logistic_equation() {
    // Reference: x(t) = 1 / (1 + 9 e^-t).
    let r = dopri_error_sweep(&logistic(), &[0.1], 10.0, |t| {
        vec![1.0 / (1.0 + 9.0 * (-t).exp())]
    });
    println!("logistic (tol, max error, rhs evals): {r:?}");
    for &(tol, e, _) in &r {
        assert!(e < 100.0 * tol, "tol {tol}: error {e}");
    }
    for w in r.windows(2) {
        assert!(w[1].1 < w[0].1, "error does not decrease: {r:?}");
    }
}

#[test]
fn dopri5_standard_controller_and_per_component_tolerances() {
    // Same reference as above; the standard (beta = 0) controller and per-component
    // tolerances must also meet the tolerance.
    let mut o = Dopri5Options::new(Tolerance::PerComponent(vec![1e-9, 1e-9]), 1e-9);
    o.step_control = StepControl::Standard;
    let opts = SimOptions::new(0.0, 10.0, 0.5, Method::Dopri5(o));
    let traj = run(&oscillator(), &[1.0, 0.0], &opts);
    assert_eq!(traj.status, SimStatus::Completed);
    let e = max_error(&traj, |t| vec![t.cos(), -t.sin()]);
    assert!(e < 1e-7, "{e}");
    assert!(traj.stats.steps_rejected < traj.stats.steps_accepted);
}

#[test]
fn dopri5_fsal_costs_six_evaluations_per_step() {
    // 1 (f0) + 1 (starting-step Euler probe) + 6 per attempted step.
    let opts = SimOptions::new(0.0, 5.0, 0.5, dopri(1e-8));
    let traj = run(&logistic(), &[0.1], &opts);
    let s = traj.stats;
    assert_eq!(
        s.rhs_evals,
        2 + 6 * (s.steps_accepted + s.steps_rejected),
        "{s:?}"
    );
}

/// A frictionless 1-DOF pendulum: `M = m l^2`, `C = 0`, `g(q) = m g0 l sin q`,
/// `V = m g0 l (1 - cos q)`, `T = 1/2 m l^2 qd^2`.
#[derive(Debug)]
struct Pendulum {
    m: f64,
    l: f64,
    g0: f64,
}

impl Pendulum {
    fn check(&self, v: &[f64], what: &str) -> Result<()> {
        if v.len() != 1 {
            return Err(PlantError::DimensionMismatch {
                what: what.into(),
                expected: 1,
                got: v.len(),
            });
        }
        if !v[0].is_finite() {
            return Err(PlantError::NonFinite {
                what: what.into(),
                value: v[0],
            });
        }
        Ok(())
    }
}

impl NaturalSystem for Pendulum {
    fn nq(&self) -> usize {
        1
    }
    fn check_configuration(&self, q: &[f64]) -> Result<()> {
        self.check(q, "q")
    }
    fn mass_matrix(&self, q: &[f64], m: &mut DMatrix<f64>) -> Result<()> {
        self.check(q, "q")?;
        m[(0, 0)] = self.m * self.l * self.l;
        Ok(())
    }
    fn coriolis_matrix(&self, q: &[f64], qd: &[f64], c: &mut DMatrix<f64>) -> Result<()> {
        self.check_state(q, qd)?;
        c[(0, 0)] = 0.0;
        Ok(())
    }
    fn gravity(&self, q: &[f64], g: &mut DVector<f64>) -> Result<()> {
        self.check(q, "q")?;
        g[0] = self.m * self.g0 * self.l * q[0].sin();
        Ok(())
    }
    fn mass_matrix_dot(&self, q: &[f64], qd: &[f64], mdot: &mut DMatrix<f64>) -> Result<()> {
        self.check_state(q, qd)?;
        mdot[(0, 0)] = 0.0;
        Ok(())
    }
    fn inverse_dynamics(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        tau: &mut DVector<f64>,
    ) -> Result<()> {
        self.check_state(q, qd)?;
        tau[0] = self.m * self.l * self.l * qdd[0] + self.m * self.g0 * self.l * q[0].sin();
        Ok(())
    }
    fn potential_energy(&self, q: &[f64]) -> Result<f64> {
        self.check(q, "q")?;
        Ok(self.m * self.g0 * self.l * (1.0 - q[0].cos()))
    }
    fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> Result<f64> {
        self.check_state(q, qd)?;
        Ok(0.5 * self.m * self.l * self.l * qd[0] * qd[0])
    }
}

const PENDULUM: Pendulum = Pendulum {
    m: 0.5,
    l: 0.8,
    g0: 9.81,
};

#[test]
fn pendulum_energy_drift_is_a_small_multiple_of_the_tolerance() {
    // Reference: E = T + V is conserved by the exact flow (tau = 0, no friction).
    // Small-amplitude period 2 pi sqrt(l / g0) = 1.79 s (about 1.9 s at 1 rad): 100 s
    // is about 53 swings. DOPRI5 is not symplectic, so the drift grows about linearly
    // in time and in proportion to the tolerance; the bound is per swing.
    let d = NaturalSystemDynamics::new(&PENDULUM);
    assert_eq!((d.nx(), d.nu()), (2, 1));
    let e0 = total_energy(&PENDULUM, &[1.0], &[0.0]).unwrap();
    // E0 = m g0 l (1 - cos 1).
    assert!((e0 - 0.5 * 9.81 * 0.8 * (1.0 - 1.0f64.cos())).abs() < 1e-15);
    let tf = 100.0;
    let swings = tf / 1.9;
    let mut drifts = Vec::new();
    for tol in [1e-8, 1e-10] {
        let opts = SimOptions::new(0.0, tf, 0.5, dopri(tol));
        let traj = run(&d, &[1.0, 0.0], &opts);
        assert_eq!(traj.status, SimStatus::Completed);
        let mut drift: f64 = 0.0;
        for i in 0..traj.len() {
            let x = traj.x_at(i).unwrap();
            let e = total_energy(&PENDULUM, &x[..1], &x[1..]).unwrap();
            drift = drift.max(((e - e0) / e0).abs());
        }
        println!(
            "pendulum tol {tol:e}: relative energy drift {drift:.3e} over {tf} s \
             ({:.2} tol per swing), {:?}",
            drift / tol / swings,
            traj.stats
        );
        assert!(drift < 10.0 * tol * swings, "tol {tol}: drift {drift}");
        drifts.push(drift);
    }
    // Drift proportional to the tolerance (within a factor 3 of 100x).
    let ratio = drifts[0] / drifts[1];
    assert!(ratio > 30.0 && ratio < 300.0, "{drifts:?}");
}

#[test]
fn natural_system_dynamics_matches_forward_dynamics() {
    // xd = (qd, (tau - m g0 l sin q) / (m l^2)) at one state, by hand.
    let p = &PENDULUM;
    let d = NaturalSystemDynamics::new(p);
    let mut xd = [0.0; 2];
    d.rhs(0.0, &[0.3, -0.7], &[0.2], &mut xd).unwrap();
    let qdd = (0.2 - p.m * p.g0 * p.l * 0.3f64.sin()) / (p.m * p.l * p.l);
    assert_eq!(xd[0], -0.7);
    assert!((xd[1] - qdd).abs() < 1e-14);
    let err = d.rhs(0.0, &[0.3], &[0.2], &mut xd).unwrap_err();
    assert!(matches!(err, PlantError::DimensionMismatch { .. }));
}

// ---------------------------------------------------------------------------
// Events

/// `x0d = cos t` (so `x0 = sin t`) and a falling mass `x1d = x2`, `x2d = -g0`.
/// Events given as `(name, direction, action, which)`:
/// which 0: `sin t - 1/2`, 1: height `x1`, 2: `x1 - 5`, 3: `x1 + 1`.
struct Evented {
    events: Vec<(EventSpec, usize)>,
}

const G0: f64 = 9.81;

impl Evented {
    fn new(list: &[(&str, Direction, EventAction, usize)]) -> Self {
        Self {
            events: list
                .iter()
                .map(|&(n, direction, action, w)| {
                    (
                        EventSpec {
                            name: n.into(),
                            direction,
                            action,
                        },
                        w,
                    )
                })
                .collect(),
        }
    }
}

impl Dynamics for Evented {
    fn nx(&self) -> usize {
        3
    }
    fn nu(&self) -> usize {
        0
    }
    fn rhs(&self, t: f64, x: &[f64], _u: &[f64], xd: &mut [f64]) -> Result<()> {
        xd[0] = t.cos();
        xd[1] = x[2];
        xd[2] = -G0;
        Ok(())
    }
    fn n_events(&self) -> usize {
        self.events.len()
    }
    fn event_values(&self, _t: f64, x: &[f64], out: &mut [f64]) -> Result<()> {
        for (o, (_, w)) in out.iter_mut().zip(&self.events) {
            *o = match w {
                0 => x[0] - 0.5,
                1 => x[1],
                2 => x[1] - 5.0,
                _ => x[1] + 1.0,
            };
        }
        Ok(())
    }
    fn event_info(&self, k: usize) -> EventSpec {
        self.events[k].0.clone()
    }
}

// Analytic crossings of sin t = 1/2 on [0, 10]: rising at pi/6 and 13 pi/6,
// falling at 5 pi/6 and 17 pi/6.
const RISING: [f64; 2] = [PI / 6.0, 13.0 * PI / 6.0];
const FALLING: [f64; 2] = [5.0 * PI / 6.0, 17.0 * PI / 6.0];

fn event_times(traj: &Trajectory) -> Vec<f64> {
    traj.events.iter().map(|e| e.t).collect()
}

#[test]
fn flag_events_are_located_and_filtered_by_direction() {
    let x0 = [0.0, 1e6, 0.0]; // the mass starts very high: no ground events here
    for method in [dopri(1e-10), Method::Rk4 { h: 0.01 }] {
        for (dir, expected) in [
            (Direction::Rising, RISING.to_vec()),
            (Direction::Falling, FALLING.to_vec()),
            (
                Direction::Either,
                vec![RISING[0], FALLING[0], RISING[1], FALLING[1]],
            ),
        ] {
            let d = Evented::new(&[("half", dir, EventAction::Flag, 0)]);
            let opts = SimOptions::new(0.0, 10.0, 0.5, method.clone());
            let traj = run(&d, &x0, &opts);
            assert_eq!(traj.status, SimStatus::Completed);
            let got = event_times(&traj);
            assert_eq!(got.len(), expected.len(), "{dir:?}: {got:?}");
            for (g, e) in got.iter().zip(&expected) {
                assert!((g - e).abs() < 1e-8, "{method:?} {dir:?}: {g} vs {e}");
            }
            assert!(traj
                .events
                .iter()
                .all(|e| e.name == "half" && e.index == 0 && e.action == EventAction::Flag));
            assert_eq!(traj.len(), 21); // the flags do not alter the grid
        }
    }
}

#[test]
fn stop_event_ends_the_run_at_the_located_time() {
    // A mass dropped from 10 m hits the ground at t* = sqrt(2 * 10 / g0) = 1.4278 s;
    // it passes 5 m at sqrt(2 * 5 / g0) (a Flag recorded first). A rising flag on the
    // height never fires, nor does a flag at -1 m that lies after the stop (in the
    // same step for the adaptive method, whose steps are long on this quadratic).
    let d = Evented::new(&[
        ("rises", Direction::Rising, EventAction::Flag, 1),
        ("ground", Direction::Falling, EventAction::Stop, 1),
        ("half height", Direction::Falling, EventAction::Flag, 2),
        ("below ground", Direction::Falling, EventAction::Flag, 3),
    ]);
    let t_hit = (2.0 * 10.0 / G0).sqrt();
    let t_half = (2.0 * 5.0 / G0).sqrt();
    for method in [dopri(1e-8), Method::Rk4 { h: 0.01 }] {
        let opts = SimOptions::new(0.0, 5.0, 0.1, method.clone());
        let traj = run(&d, &[0.0, 10.0, 0.0], &opts);
        let SimStatus::StoppedByEvent { name, index, t } = &traj.status else {
            panic!("{:?}", traj.status)
        };
        assert_eq!((name.as_str(), *index), ("ground", 1));
        assert!((t - t_hit).abs() < 1e-8, "{method:?}: {t} vs {t_hit}");
        assert_eq!(traj.t_final(), Some(*t));
        assert!(traj.x_final().unwrap()[1].abs() < 1e-7);
        // Grid 0, 0.1, ..., 1.4, then the stop time.
        assert_eq!(traj.len(), 16);
        let names: Vec<&str> = traj.events.iter().map(|e| e.name.as_str()).collect();
        assert_eq!(names, ["half height", "ground"]);
        assert!((traj.events[0].t - t_half).abs() < 1e-8);
        assert_eq!(traj.events[1].action, EventAction::Stop);
        println!("{method:?}: {:?}", traj.stats);
    }
}

#[test]
fn non_finite_state_stops_fixed_step_run() {
    // xd = x^2, x(0) = 1 blows up at t = 1 (x = 1 / (1 - t)); RK4 overflows shortly
    // after.
    let d = FnDynamics::new(1, 0, |_t, x: &[f64], _u: &[f64], xd: &mut [f64]| {
        xd[0] = x[0] * x[0];
        Ok(())
    });
    let opts = SimOptions::new(0.0, 3.0, 0.01, Method::Rk4 { h: 0.01 });
    let traj = run(&d, &[1.0], &opts);
    let SimStatus::NonFinite { t } = traj.status else {
        panic!("{:?}", traj.status)
    };
    assert!(t > 0.9 && t < 1.5, "{t}");
    assert_eq!(traj.t_final(), Some(t));
    assert!(traj.x_final().unwrap()[0].is_finite());
    assert_eq!(traj.events.len(), 1);
    assert_eq!(traj.events[0].name, NON_FINITE_EVENT);
    assert_eq!(traj.events[0].index, 0);
    assert_eq!(traj.events[0].action, EventAction::Stop);

    // The adaptive method follows the blow-up until the step underflows at t = 1.
    let traj = run(&d, &[1.0], &SimOptions::new(0.0, 3.0, 0.1, dopri(1e-8)));
    let SimStatus::StepSizeUnderflow { t } = traj.status else {
        panic!("{:?}", traj.status)
    };
    assert!((t - 1.0).abs() < 1e-6, "{t}");
}

#[test]
fn non_finite_derivative_stops_adaptive_run() {
    // The RHS is NaN from t = 0.5 on: every step across 0.5 fails, whatever its size.
    let d = FnDynamics::new(1, 0, |t, _x: &[f64], _u: &[f64], xd: &mut [f64]| {
        xd[0] = if t < 0.5 { 1.0 } else { f64::NAN };
        Ok(())
    });
    let traj = run(&d, &[0.0], &SimOptions::new(0.0, 1.0, 0.1, dopri(1e-8)));
    let SimStatus::NonFinite { t } = traj.status else {
        panic!("{:?}", traj.status)
    };
    assert!((t - 0.5).abs() < 1e-9, "{t}");
    assert!((traj.x_final().unwrap()[0] - t).abs() < 1e-9);
    assert_eq!(traj.events.last().unwrap().name, NON_FINITE_EVENT);
}

#[test]
fn step_budget_and_minimum_step_are_outcomes() {
    let mut o = Dopri5Options::new(1e-10, 1e-10);
    o.max_steps = 10;
    let traj = run(
        &oscillator(),
        &[1.0, 0.0],
        &SimOptions::new(0.0, 100.0, 1.0, Method::Dopri5(o)),
    );
    let SimStatus::MaxStepsReached { t } = traj.status else {
        panic!("{:?}", traj.status)
    };
    assert!(t > 0.0 && t < 100.0);
    assert_eq!(traj.t_final(), Some(t));
    assert_eq!(traj.stats.steps_accepted + traj.stats.steps_rejected, 10);

    let mut o = Dopri5Options::new(1e-12, 1e-12);
    o.h_min = 0.5;
    let traj = run(
        &oscillator(),
        &[1.0, 0.0],
        &SimOptions::new(0.0, 10.0, 1.0, Method::Dopri5(o)),
    );
    assert!(
        matches!(traj.status, SimStatus::StepSizeUnderflow { .. }),
        "{:?}",
        traj.status
    );
}

// ---------------------------------------------------------------------------
// Control

/// `xd = u` (one integrator), recording every `(t, u)` the RHS sees.
struct Recording {
    seen: RefCell<Vec<(f64, f64)>>,
}

impl Dynamics for Recording {
    fn nx(&self) -> usize {
        1
    }
    fn nu(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, _x: &[f64], u: &[f64], xd: &mut [f64]) -> Result<()> {
        self.seen.borrow_mut().push((t, u[0]));
        xd[0] = u[0];
        Ok(())
    }
}

#[test]
fn sampled_control_is_held_between_samples() {
    // The controller returns its sample time: u(t) = Ts floor(t / Ts). So
    // x(1) = sum_j Ts * (Ts j) over the hold intervals, integrated exactly by both
    // methods since no step crosses a sample instant:
    //   Ts = 0.1:  0.01 * (0 + 1 + ... + 9) = 0.45,           11 samples (0..=1);
    //   Ts = 0.03: 0.0009 * (0 + ... + 32) + 0.01 * 0.99 = 0.4851, 34 samples.
    for (ts, x1, n_samples) in [(0.1, 0.45, 11), (0.03, 0.4851, 34)] {
        for method in [Method::Rk4 { h: 0.01 }, dopri(1e-8)] {
            let d = Recording {
                seen: RefCell::new(Vec::new()),
            };
            let mut calls = 0usize;
            let mut ctrl = FnController::new(1, |t, _x: &[f64], u: &mut [f64]| {
                calls += 1;
                u[0] = t;
                Ok(())
            });
            let opts = SimOptions::new(0.0, 1.0, 0.05, method.clone()).sampled(ts);
            let traj = simulate(&d, &mut ctrl, &[0.0], &opts).unwrap();
            assert_eq!(traj.status, SimStatus::Completed);
            assert_eq!(calls, n_samples, "{method:?} Ts {ts}");
            assert_eq!(traj.stats.control_calls, n_samples);
            let xf = traj.x_final().unwrap()[0];
            assert!((xf - x1).abs() < 1e-12, "{method:?} Ts {ts}: {xf} vs {x1}");
            // Strictly inside a hold interval the RHS sees the last sample's value;
            // at a sample instant it sees the old one (end of a step) or the new one.
            for &(t, u) in d.seen.borrow().iter() {
                let j = (t / ts + 1e-9).floor();
                let on_sample = (t - j * ts).abs() < 1e-12;
                let held = j * ts;
                let ok =
                    (u - held).abs() < 1e-12 || (on_sample && (u - (j - 1.0) * ts).abs() < 1e-12);
                assert!(ok, "{method:?} Ts {ts}: u = {u} at t = {t}");
            }
            // Reported commands: the one in effect from the sample instant on.
            for (i, &t) in traj.t.iter().enumerate() {
                let held = ts * (t / ts + 1e-9).floor();
                assert!((traj.u_at(i).unwrap()[0] - held).abs() < 1e-12, "t = {t}");
            }
        }
    }
}

#[test]
fn continuous_feedback_matches_closed_loop_solution() {
    // xd = u, u = -2 x: x(t) = exp(-2 t). The controller is called at every stage.
    let d = Recording {
        seen: RefCell::new(Vec::new()),
    };
    let mut ctrl = FnController::new(1, |_t, x: &[f64], u: &mut [f64]| {
        u[0] = -2.0 * x[0];
        Ok(())
    });
    let opts = SimOptions::new(0.0, 2.0, 0.1, dopri(1e-10));
    let traj = simulate(&d, &mut ctrl, &[1.0], &opts).unwrap();
    let e = max_error(&traj, |t| vec![(-2.0 * t).exp()]);
    assert!(e < 1e-9, "{e}");
    // One control call per RHS evaluation plus one per output sample.
    assert_eq!(traj.stats.control_calls, traj.stats.rhs_evals + traj.len());
    for i in 0..traj.len() {
        assert!((traj.u_at(i).unwrap()[0] + 2.0 * traj.x_at(i).unwrap()[0]).abs() < 1e-15);
    }
}

#[test]
fn state_matrix_and_degenerate_interval() {
    let opts = SimOptions::new(1.0, 1.0, 0.1, dopri(1e-8));
    let traj = run(&oscillator(), &[1.0, 0.0], &opts);
    assert_eq!(traj.status, SimStatus::Completed);
    assert_eq!(traj.t, vec![1.0]);
    let mut m = DMatrix::zeros(1, 2);
    traj.state_matrix(&mut m).unwrap();
    assert_eq!(m[(0, 0)], 1.0);
    let mut wrong = DMatrix::zeros(2, 2);
    assert!(matches!(
        traj.state_matrix(&mut wrong),
        Err(PlantError::DimensionMismatch { .. })
    ));
}

// ---------------------------------------------------------------------------
// Bad input

fn err_of(
    d: &dyn Dynamics,
    ctrl: &mut dyn Controller,
    x0: &[f64],
    opts: &SimOptions,
) -> PlantError {
    simulate(d, ctrl, x0, opts).unwrap_err()
}

#[test]
fn bad_input_is_an_error_with_its_variant() {
    let d = oscillator();
    let z = &mut ZeroController::new(0);
    let ok = SimOptions::new(0.0, 1.0, 0.1, dopri(1e-8));
    let with = |f: &dyn Fn(&mut SimOptions)| {
        let mut o = ok.clone();
        f(&mut o);
        o
    };
    let with_dopri = |f: &dyn Fn(&mut Dopri5Options)| {
        let mut o = Dopri5Options::new(1e-8, 1e-8);
        f(&mut o);
        SimOptions::new(0.0, 1.0, 0.1, Method::Dopri5(o))
    };
    use PlantError as E;
    let cases: Vec<(&str, PlantError)> = vec![
        ("x0 length", err_of(&d, z, &[1.0], &ok)),
        ("x0 NaN", err_of(&d, z, &[f64::NAN, 0.0], &ok)),
        (
            "controller nu",
            err_of(&d, &mut ZeroController::new(1), &[1.0, 0.0], &ok),
        ),
        (
            "tf < t0",
            err_of(&d, z, &[1.0, 0.0], &with(&|o| o.tf = -1.0)),
        ),
        (
            "t0 inf",
            err_of(&d, z, &[1.0, 0.0], &with(&|o| o.t0 = f64::INFINITY)),
        ),
        (
            "dt_out 0",
            err_of(&d, z, &[1.0, 0.0], &with(&|o| o.dt_out = 0.0)),
        ),
        (
            "event_tol",
            err_of(&d, z, &[1.0, 0.0], &with(&|o| o.event_tol = -1.0)),
        ),
        ("Ts 0", err_of(&d, z, &[1.0, 0.0], &ok.clone().sampled(0.0))),
        (
            "rk4 h 0",
            err_of(
                &d,
                z,
                &[1.0, 0.0],
                &with(&|o| o.method = Method::Rk4 { h: 0.0 }),
            ),
        ),
        (
            "rk4 h not dividing",
            err_of(
                &d,
                z,
                &[1.0, 0.0],
                &with(&|o| o.method = Method::Rk4 { h: 0.03 }),
            ),
        ),
        (
            "rk4 h > dt_out",
            err_of(
                &d,
                z,
                &[1.0, 0.0],
                &with(&|o| o.method = Method::Rk4 { h: 0.2 }),
            ),
        ),
        (
            "rtol 0",
            err_of(&d, z, &[1.0, 0.0], &with_dopri(&|o| o.rtol = 0.0.into())),
        ),
        (
            "atol < 0",
            err_of(
                &d,
                z,
                &[1.0, 0.0],
                &with_dopri(&|o| o.atol = (-1e-9).into()),
            ),
        ),
        (
            "atol length",
            err_of(
                &d,
                z,
                &[1.0, 0.0],
                &with_dopri(&|o| o.atol = vec![1e-9].into()),
            ),
        ),
        (
            "rtol NaN",
            err_of(
                &d,
                z,
                &[1.0, 0.0],
                &with_dopri(&|o| o.rtol = f64::NAN.into()),
            ),
        ),
        (
            "h_min > h_max",
            err_of(
                &d,
                z,
                &[1.0, 0.0],
                &with_dopri(&|o| {
                    o.h_min = 1.0;
                    o.h_max = Some(0.1);
                }),
            ),
        ),
        (
            "max_steps 0",
            err_of(&d, z, &[1.0, 0.0], &with_dopri(&|o| o.max_steps = 0)),
        ),
        (
            "h_init < 0",
            err_of(&d, z, &[1.0, 0.0], &with_dopri(&|o| o.h_init = Some(-1.0))),
        ),
    ];
    for (what, e) in &cases {
        let ok = match *what {
            "x0 length" | "controller nu" | "atol length" => {
                matches!(e, E::DimensionMismatch { .. })
            }
            "x0 NaN" | "t0 inf" | "rtol NaN" => matches!(e, E::NonFinite { .. }),
            "tf < t0" | "atol < 0" => matches!(e, E::Negative { .. }),
            "dt_out 0" | "event_tol" | "Ts 0" | "rk4 h 0" | "rtol 0" | "h_init < 0" => {
                matches!(e, E::NonPositive { .. })
            }
            "rk4 h not dividing" | "rk4 h > dt_out" | "h_min > h_max" | "max_steps 0" => {
                matches!(e, E::InvalidOptions { .. })
            }
            _ => false,
        };
        assert!(ok, "{what}: {e:?}");
    }
}

#[test]
fn model_and_controller_errors_propagate() {
    let d = FnDynamics::new(1, 1, |t, x: &[f64], _u: &[f64], xd: &mut [f64]| {
        if t > 0.3 {
            return Err(PlantError::OutsideWorkspace {
                q: x.to_vec(),
                reason: "test".into(),
            });
        }
        xd[0] = 1.0;
        Ok(())
    });
    let opts = SimOptions::new(0.0, 1.0, 0.1, Method::Rk4 { h: 0.01 });
    let e = simulate(&d, &mut ZeroController::new(1), &[0.0], &opts).unwrap_err();
    assert!(matches!(e, PlantError::OutsideWorkspace { .. }), "{e:?}");

    let ok = FnDynamics::new(1, 1, |_t, _x: &[f64], _u: &[f64], xd: &mut [f64]| {
        xd[0] = 0.0;
        Ok(())
    });
    let mut failing = FnController::new(1, |_t, _x: &[f64], _u: &mut [f64]| {
        Err(PlantError::Numerical {
            what: "controller".into(),
            reason: "test".into(),
        })
    });
    let e = simulate(&ok, &mut failing, &[0.0], &opts.sampled(0.1)).unwrap_err();
    assert!(matches!(e, PlantError::Numerical { .. }), "{e:?}");
}
