//! The control laws against independent references: a hand computation at one
//! state, the closed-form error response of computed torque, the Lyapunov function
//! of PD+ along a run. The closed loop with its allocation is tested in
//! `verify/tests/run.rs`.

use agon_plant::sim::{simulate, FnController, Method, NaturalSystemDynamics, SimOptions};
use agon_plant::{NaturalSystem, StiffTendonPositioner};
use agon_synth::{
    ComputedTorque, ControlLaw, LawInput, LawKind, PdGains, PdPlus, Reference, ReferencePoint,
    ScaledGains,
};
use nalgebra::{DMatrix, Matrix2, Vector2};

/// The law's input at `(q, qd)` and the reference point `r`.
fn at<'a>(
    sys: &'a dyn NaturalSystem,
    q: &'a [f64],
    qd: &'a [f64],
    r: &'a ReferencePoint,
) -> LawInput<'a> {
    LawInput { sys, q, qd, r }
}

fn rig() -> StiffTendonPositioner {
    StiffTendonPositioner::thesis_rig()
}

fn gains(kp: f64, kv: f64) -> PdGains {
    PdGains::from_kp_kv(kp, kv)
}

fn law(key: &str, sys: &dyn NaturalSystem, g: &PdGains, r: &Reference) -> Box<dyn ControlLaw> {
    LawKind::from_key(key)
        .expect("registered law")
        .build(sys, g, r)
        .expect("law builds")
}

/// `M` and `C` of the thesis rig from docs/models.md 2.1, written out here
/// independently of `plant`: `b_i = (P_i - q) / l_i`, `bdot_i = -(I - b_i b_i^T) qd / l_i`,
/// `M = m r^2 I + J W W^T`, `C = J W Wdot^T` (thesis values of docs/models.md 2.5).
fn hand_m_c(q: [f64; 2], qd: [f64; 2]) -> (Matrix2<f64>, Matrix2<f64>) {
    let (a, m, r, j) = (0.08, 0.01, 0.01, 1e-6);
    let q = Vector2::new(q[0], q[1]);
    let qd = Vector2::new(qd[0], qd[1]);
    let mut mm = Matrix2::identity() * (m * r * r);
    let mut cc = Matrix2::zeros();
    for p in [(-a, 0.0), (0.0, -a), (a, 0.0), (0.0, a)] {
        let d = Vector2::new(p.0, p.1) - q;
        let l = d.norm();
        let b = d / l;
        let bdot = -(Matrix2::identity() - b * b.transpose()) * qd / l;
        mm += b * b.transpose() * j;
        cc += b * bdot.transpose() * j;
    }
    (mm, cc)
}

#[test]
fn the_laws_match_a_hand_computation_at_the_origin() {
    // At q = 0, qd = 0: C = 0 and M = (m r^2 + 2 J) I = 3e-6 I (docs/models.md 2.5).
    // q_d = (0.01, -0.02), qd_d = (0.1, 0), qdd_d = (1, 2), k_p = 100, k_v = 20:
    // e = (-0.01, 0.02), edot = (-0.1, 0), qdd_d - k_p e - k_v edot = (4, 0), so
    // computed torque gives w = 3e-6 (4, 0) = (1.2e-5, 0) N m^2.
    // PD+ with K = M(0) k = (3e-4 I, 6e-5 I): w = M qdd_d - K_p e - K_v edot
    // = (3e-6, 6e-6) + (3e-6, -6e-6) + (6e-6, 0) = (1.2e-5, 0) N m^2.
    let sys = rig();
    let g = gains(100.0, 20.0);
    let r = ReferencePoint {
        q: vec![0.01, -0.02],
        qd: vec![0.1, 0.0],
        qdd: vec![1.0, 2.0],
    };
    let set_point = Reference::SetPoint { q: vec![0.0, 0.0] };
    for key in ["computed-torque", "pd-plus"] {
        let law = law(key, &sys, &g, &set_point);
        let mut ws = law.workspace();
        let mut w = [0.0; 2];
        law.wrench(&at(&sys, &[0.0, 0.0], &[0.0, 0.0], &r), &mut ws, &mut w)
            .unwrap();
        assert!((w[0] - 1.2e-5).abs() < 1e-18, "{key}: {w:?}");
        assert!(w[1].abs() < 1e-18, "{key}: {w:?}");
    }
}

#[test]
fn the_laws_match_the_model_document_off_centre_with_velocity() {
    // An asymmetric state where C != 0; the reference values are the laws'
    // equations (docs/models.md 4.3) evaluated with hand_m_c's M and C.
    let sys = rig();
    let (q, qd) = ([0.021, -0.013], [0.3, -0.7]);
    let r = ReferencePoint {
        q: vec![0.015, -0.01],
        qd: vec![0.2, 0.1],
        qdd: vec![-3.0, 5.0],
    };
    let (m, c) = hand_m_c(q, qd);
    assert!(c.norm() > 1e-3 * m.norm(), "C should matter here: {c}");
    let g = gains(2500.0, 70.0);
    let e = Vector2::new(q[0] - r.q[0], q[1] - r.q[1]);
    let ed = Vector2::new(qd[0] - r.qd[0], qd[1] - r.qd[1]);
    let qdd_d = Vector2::new(r.qdd[0], r.qdd[1]);
    let qd_d = Vector2::new(r.qd[0], r.qd[1]);
    let qdv = Vector2::new(qd[0], qd[1]);

    let ct_ref = m * (qdd_d - e * g.kp - ed * g.kv) + c * qdv;
    let ct = ComputedTorque::new(2, g);
    let mut ws = ct.workspace();
    let mut w = [0.0; 2];
    ct.wrench(&at(&sys, &q, &qd, &r), &mut ws, &mut w).unwrap();
    for i in 0..2 {
        assert!(
            (w[i] - ct_ref[i]).abs() < 1e-12 * ct_ref.norm(),
            "{w:?} vs {ct_ref}"
        );
    }

    // PD+ with arbitrary symmetric positive definite gains (not M-scaled).
    let kp = Matrix2::new(0.01, 0.002, 0.002, 0.02);
    let kv = Matrix2::new(3e-4, -1e-4, -1e-4, 5e-4);
    let pd_ref = m * qdd_d + c * qd_d - kp * e - kv * ed;
    let to_d = |k: Matrix2<f64>| DMatrix::from_column_slice(2, 2, k.as_slice());
    let pd = PdPlus::new(
        g,
        ScaledGains {
            kp: to_d(kp),
            kv: to_d(kv),
        },
    );
    pd.wrench(&at(&sys, &q, &qd, &r), &mut ws, &mut w).unwrap();
    for i in 0..2 {
        assert!(
            (w[i] - pd_ref[i]).abs() < 1e-12 * pd_ref.norm(),
            "{w:?} vs {pd_ref}"
        );
    }

    // The Lyapunov values at this state, by their formulas.
    let ly = ct.lyapunov(&at(&sys, &q, &qd, &r), &mut ws).unwrap();
    let v = 0.5 * ed.dot(&ed) + 0.5 * g.kp * e.dot(&e);
    assert!((ly.v - v).abs() < 1e-14 * v && (ly.vdot + g.kv * ed.dot(&ed)).abs() < 1e-12);
    let ly = pd.lyapunov(&at(&sys, &q, &qd, &r), &mut ws).unwrap();
    let v = 0.5 * ed.dot(&(m * ed)) + 0.5 * e.dot(&(kp * e));
    let vdot = -ed.dot(&(kv * ed));
    assert!((ly.v - v).abs() < 1e-12 * v, "{} vs {v}", ly.v);
    assert!(
        (ly.vdot - vdot).abs() < 1e-12 * vdot.abs(),
        "{} vs {vdot}",
        ly.vdot
    );
}

#[test]
fn a_wrong_workspace_or_reference_length_is_an_error_not_a_panic() {
    let sys = rig();
    let ct = ComputedTorque::new(2, gains(1.0, 1.0));
    let mut small = agon_synth::LawWorkspace::new(3);
    let r = ReferencePoint::zeros(2);
    let mut w = [0.0; 2];
    assert!(ct
        .wrench(&at(&sys, &[0.0; 2], &[0.0; 2], &r), &mut small, &mut w)
        .is_err());
    let mut ws = ct.workspace();
    assert!(ct
        .wrench(
            &at(&sys, &[0.0; 2], &[0.0; 2], &ReferencePoint::zeros(3)),
            &mut ws,
            &mut w
        )
        .is_err());
    assert!(ct
        .wrench(&at(&sys, &[0.0; 2], &[0.0; 2], &r), &mut ws, &mut [0.0; 3])
        .is_err());
}

#[test]
fn the_registry_names_each_law_once_and_the_report_labels_are_unchanged() {
    let sys = rig();
    let g = gains(15775.36, 177.5984);
    let r = Reference::SetPoint { q: vec![0.0, 0.0] };
    assert_eq!(
        LawKind::expected(),
        "\"computed-torque\", \"pd-plus\", \"joint-pd-gravity\", \"task-pd\", \"task-pd-joint-damping\", \"exact-linearization\" or \"exact-linearization-m-weighted\""
    );
    assert!(LawKind::from_key("sliding-mode").is_none());
    // The design table's rows before the trait existed (reports/src/design_report.rs).
    let gains_row =
        "kp = 15775.360000 1/s^2, kv = 177.598400 1/s (wn = 125.6000 rad/s, zeta = 0.7070)";
    for (key, label) in [
        ("computed-torque", "computed torque [Y97 (3.3)]"),
        ("pd-plus", "PD+ with K = M(q0) k [Y97 (3.14), (3.17)]"),
    ] {
        let l = law(key, &sys, &g, &r);
        assert_eq!(l.label(), label);
        assert_eq!(
            l.gain_rows(),
            vec![("gains".to_string(), gains_row.to_string())]
        );
        assert_eq!(LawKind::from_key(key).unwrap().key(), key);
    }
}

/// `e(t)` of `e'' + kv e' + kp e = 0`: the closed form of [`PdGains::error_response`].
fn closed_form(kp: f64, kv: f64, e0: f64, v0: f64, t: f64) -> f64 {
    PdGains::from_kp_kv(kp, kv).error_response(e0, v0, t)
}

/// Simulates `M qdd + C qd = w` on the thesis rig with `law`'s `w` applied directly
/// (no allocation, so no torque bound can act), RK4 with continuous control.
fn run_law(
    law: &dyn ControlLaw,
    reference: &Reference,
    x0: [f64; 4],
    duration: f64,
    h: f64,
    dt_out: f64,
) -> agon_plant::sim::Trajectory {
    let sys = rig();
    let dynamics = NaturalSystemDynamics::new(&sys);
    let mut ws = law.workspace();
    let mut point = ReferencePoint::zeros(2);
    let mut ctrl = FnController::new(2, |t: f64, x: &[f64], u: &mut [f64]| {
        reference.at_into(t, &mut point);
        law.wrench(&at(&sys, &x[..2], &x[2..], &point), &mut ws, u)
            .map_err(|e| agon_plant::PlantError::Numerical {
                what: "law".into(),
                reason: e.to_string(),
            })
    });
    let opts = SimOptions::new(0.0, duration, dt_out, Method::Rk4 { h });
    let traj = simulate(&dynamics, &mut ctrl, &x0, &opts).unwrap();
    assert!(traj.status.is_completed(), "{:?}", traj.status);
    traj
}

#[test]
fn computed_torque_follows_the_closed_form_error_response() {
    // wn = 50 rad/s (k_p = 2500) and zeta = 0.5, 1, 2 (k_v = 50, 100, 200;
    // k_v^2 = 4 k_p exactly for zeta = 1). From e(0) = (10, -5) mm and
    // edot(0) = (0.2, 0.3) m/s, for a set point and for the thesis's circle
    // (whose error obeys the same equation). RK4 with h = 1e-4 s: h |s| <= 0.04,
    // so the integrator's error is far below the 1e-9 m tolerance (observed:
    // at most 7.3e-13 m, for zeta = 2).
    let sys = rig();
    let circle = Reference::circle([0.0, 0.0], 0.04, 5.0, 0.0).unwrap();
    let set_point = Reference::SetPoint {
        q: vec![0.01, 0.005],
    };
    for reference in [&set_point, &circle] {
        for kv in [50.0, 100.0, 200.0] {
            let g = gains(2500.0, kv);
            let law = law("computed-torque", &sys, &g, reference);
            let r0 = reference.at(0.0);
            let (e0, v0) = ([0.01, -0.005], [0.2, 0.3]);
            let x0 = [
                r0.q[0] + e0[0],
                r0.q[1] + e0[1],
                r0.qd[0] + v0[0],
                r0.qd[1] + v0[1],
            ];
            let traj = run_law(law.as_ref(), reference, x0, 0.3, 1e-4, 1e-3);
            let mut worst: f64 = 0.0;
            for i in 0..traj.len() {
                let (t, x) = (traj.t[i], traj.x_at(i).unwrap());
                let r = reference.at(t);
                for k in 0..2 {
                    let exact = closed_form(g.kp, g.kv, e0[k], v0[k], t);
                    worst = worst.max((x[k] - r.q[k] - exact).abs());
                }
            }
            assert!(worst < 1e-9, "kv = {kv}, {reference:?}: worst {worst:e} m");
        }
    }
}

/// `V` along a run and the analytic `Vdot`, against `dV/dt` of the run: Simpson's
/// rule on the output grid turns the analytic `Vdot` into increments of `V`.
fn lyapunov_along(law: &dyn ControlLaw, reference: &Reference, x0: [f64; 4]) -> (f64, f64, f64) {
    let sys = rig();
    let dt = 1e-4;
    let traj = run_law(law, reference, x0, 0.2, 1e-5, dt);
    let mut ws = law.workspace();
    let vals: Vec<_> = (0..traj.len())
        .map(|i| {
            let x = traj.x_at(i).unwrap();
            law.lyapunov(
                &at(&sys, &x[..2], &x[2..], &reference.at(traj.t[i])),
                &mut ws,
            )
            .unwrap()
        })
        .collect();
    let v0 = vals[0].v;
    // Largest increase of V between samples (relative to V(0)).
    let rise = vals
        .windows(2)
        .map(|p| (p[1].v - p[0].v) / v0)
        .fold(f64::NEG_INFINITY, f64::max);
    // Largest mismatch of V(t_{k+2}) - V(t_k) against Simpson's integral of Vdot.
    let mismatch = vals
        .windows(3)
        .step_by(2)
        .map(|p| {
            let simpson = dt / 3.0 * (p[0].vdot + 4.0 * p[1].vdot + p[2].vdot);
            ((p[2].v - p[0].v) - simpson).abs() / v0
        })
        .fold(0.0, f64::max);
    assert!(vals.iter().all(|l| l.vdot <= 0.0), "Vdot > 0 somewhere");
    (rise, mismatch, vals[vals.len() - 1].v / v0)
}

#[test]
fn pd_plus_lyapunov_function_decreases_as_its_analytic_derivative_says() {
    // PD+ with K = M(q_d(0)) k (wn = 50 rad/s, zeta = 0.7) tracking the thesis's
    // circle from 12 mm off it with a velocity error: M(q) varies along the path
    // and C(q, qd) != 0, so V = 1/2 edot^T M edot + 1/2 e^T K_p e [PP88] differs
    // from the computed-torque energy. RK4, h = 1e-5 s; V sampled every 1e-4 s.
    // Simpson's rule (error ~ (wn dt)^4 / 180, about 1e-12 of V here) and RK4's
    // global error bound the mismatch; observed: 1.6e-12 of V(0) for PD+ and
    // 2.1e-12 for computed torque, and V falls between every pair of samples.
    let sys = rig();
    let circle = Reference::circle([0.0, 0.0], 0.04, 5.0, 0.0).unwrap();
    let g = gains(2500.0, 70.0);
    let pd = law("pd-plus", &sys, &g, &circle);
    let (rise, mismatch, end) = lyapunov_along(pd.as_ref(), &circle, [0.052, 0.0, 0.1, 0.0]);
    assert!(rise <= 1e-12, "V rose by {rise:e} of V(0)");
    assert!(
        mismatch < 1e-8,
        "dV/dt vs -edot^T K_v edot: {mismatch:e} of V(0)"
    );
    assert!(end < 1e-3, "V(0.2 s) / V(0) = {end:e}");
    // The same check of the computed-torque energy (its Vdot = -k_v |edot|^2).
    let ct = law("computed-torque", &sys, &g, &circle);
    let (rise, mismatch, _) = lyapunov_along(ct.as_ref(), &circle, [0.052, 0.0, 0.1, 0.0]);
    assert!(rise <= 1e-12, "V rose by {rise:e} of V(0)");
    assert!(
        mismatch < 1e-8,
        "dV/dt vs -k_v |edot|^2: {mismatch:e} of V(0)"
    );
}

#[test]
fn the_closed_form_error_response_solves_its_equation_in_every_damping_case() {
    // The reference itself, checked against its definition: e(0) = e0, e'(0) = v0 and
    // e'' + kv e' + kp e = 0 by central differences, for zeta = 0.5, 1 and 2. Step
    // h = 1e-5 s: with the fastest pole |s| = 187 /s (zeta = 2), the truncation errors
    // h^2 |e'''| / 6 and h^2 |e''''| / 12 are below ~2e-6 m/s and ~2e-4 m/s^2, and the
    // rounding of the second difference ~eps |e| / h^2 ~ 1e-8: hence the tolerances
    // 1e-5 m/s and 1e-4 kp |e0| = 2.5e-3 m/s^2; a wrong formula is off by O(kp |e0|).
    for (kp, kv) in [(2500.0, 50.0), (2500.0, 100.0), (2500.0, 200.0)] {
        let g = PdGains::from_kp_kv(kp, kv);
        let (e0, v0, h) = (0.01, -0.3, 1e-5);
        let e = |t: f64| g.error_response(e0, v0, t);
        assert!((e(0.0) - e0).abs() < 1e-15);
        assert!(((e(h) - e(-h)) / (2.0 * h) - v0).abs() < 1e-5);
        for t in [0.01, 0.05, 0.2] {
            let d1 = (e(t + h) - e(t - h)) / (2.0 * h);
            let d2 = (e(t + h) - 2.0 * e(t) + e(t - h)) / (h * h);
            let residual = d2 + kv * d1 + kp * e(t);
            assert!(
                residual.abs() < 1e-4 * kp * e0,
                "kv {kv}, t {t}: {residual:e}"
            );
        }
    }
}
