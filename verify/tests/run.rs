//! `run_closed_loop` against independent references: the closed-form error response
//! of computed torque through the exact 4-tendon allocation, PD+ converging through the
//! Clarabel allocation, and the refusal of a plant it cannot run. Setups are built
//! from typed values (no design file).

use agon_plant::tendon::TendonGeometry;
use agon_plant::{
    DcMotor, ElasticTendonPositioner, PlantModel, StiffTendonPositioner, TendonParams,
};
use agon_synth::{AllocationKind, ControllerDesign, LawKind, PdGains, Reference};
use agon_verify::{run_closed_loop, IntegratorKind, Setup, SimulationDesign};

/// `e(t)` of `e'' + kv e' + kp e = 0`: the closed form of [`PdGains::error_response`].
fn closed_form(kp: f64, kv: f64, e0: f64, v0: f64, t: f64) -> f64 {
    PdGains::from_kp_kv(kp, kv).error_response(e0, v0, t)
}

fn setup(law: &str, fast: bool, target: [f64; 2], q0: [f64; 2]) -> Setup {
    // The thesis rig's square (side 0.16 m) and parameters [Y97 5.1], kp = 2500,
    // kv = 50, the torque window [0.005, 1.13] N m about T_ref = 0.055 N m.
    let a = 0.08;
    let geometry = TendonGeometry::new(&[[-a, 0.0], [0.0, -a], [a, 0.0], [0.0, a]]).unwrap();
    let plant = StiffTendonPositioner::new(geometry, TendonParams::thesis()).unwrap();
    let gains = PdGains::from_kp_kv(2500.0, 50.0);
    Setup {
        plant: PlantModel::TendonStiff(plant),
        truth: None,
        motor: DcMotor::clifton_jdth_2250(),
        controller: ControllerDesign {
            law: LawKind::from_key(law).unwrap(),
            gains,
            allocation: AllocationKind::Qp {
                fast,
                torque_ref: Some(0.055),
            },
            torque_bounds: [0.005, 1.13],
            bias_torque: 0.055,
        },
        reference: Reference::SetPoint { q: target.to_vec() },
        q0: q0.to_vec(),
        qd0: vec![0.0; 2],
        simulation: SimulationDesign {
            duration: 0.3,
            output_step: 1e-3,
            integrator: IntegratorKind::Rk4 { step: 1e-4 },
            control: agon_plant::sim::ControlMode::Continuous,
        },
    }
}

#[test]
fn run_closed_loop_follows_the_closed_form_with_the_bounds_inactive() {
    // The whole design path: computed torque, the exact 4-tendon allocation (which
    // reproduces w to rounding while no bound is active) and the stiff rig. A 10 mm
    // by 5 mm set-point step, k_p = 2500, k_v = 50 (zeta = 0.5): every torque stays
    // strictly inside [T_min, T_max] = [0.005, 1.13] N m, so the error follows the
    // closed form of e'' + k_v e' + k_p e = 0 from e(0) = q0 - target, edot(0) = 0
    // (observed: 4.1e-14 m at worst; tolerance 1e-9 m).
    let run = run_closed_loop(&setup("computed-torque", true, [0.01, 0.005], [0.0, 0.0])).unwrap();
    assert!(run.end.completed, "{:?}", run.end);
    assert_eq!(run.allocation_violations, 0);
    assert_eq!(run.samples.len(), 301);
    let mut worst: f64 = 0.0;
    for s in &run.samples {
        assert!(s.torques.iter().all(|&t| t > 0.005 && t < 1.13), "{s:?}");
        for k in 0..2 {
            let exact = closed_form(2500.0, 50.0, [-0.01, -0.005][k], 0.0, s.t);
            worst = worst.max((s.q[k] - [0.01, 0.005][k] - exact).abs());
        }
        assert_eq!(s.q_ref, [0.01, 0.005]);
    }
    assert!(worst < 1e-9, "worst {worst:e} m");
}

#[test]
fn run_closed_loop_runs_pd_plus_and_refuses_an_elastic_rig() {
    // PD+ on the same step converges to the target (its linearization at q0 is
    // the computed-torque error dynamics, docs/models.md 4.3): at 0.3 s the linear
    // envelope e^(-zeta wn t) = e^(-7.5) ~ 5.5e-4 of the 11.2 mm step is 6 um;
    // PD+ is not exactly linear (observed 7.1 um), so the bound is 20 um.
    let run = run_closed_loop(&setup("pd-plus", false, [0.01, 0.005], [0.0, 0.0])).unwrap();
    assert!(run.end.completed, "{:?}", run.end);
    let last = run.samples.last().unwrap();
    assert!(last.tracking_error < 2e-5, "{last:?}");
    assert!(run.samples[0].tracking_error > 0.011);

    let mut elastic = setup("pd-plus", false, [0.01, 0.005], [0.0, 0.0]);
    elastic.plant = PlantModel::TendonElastic(ElasticTendonPositioner::thesis_rig());
    let e = run_closed_loop(&elastic).unwrap_err().to_string();
    assert!(
        e.contains("plant.kind") && e.contains("tendon-stiff"),
        "{e}"
    );
}

#[test]
fn a_review_adds_the_start_at_the_centre_only_for_a_circle_started_elsewhere() {
    // The scenarios of docs/experiments.md Y1-Y7: the thesis does not say where the
    // workpiece starts, so a circle started on the circle is also run from rest at
    // its centre; a circle started at its centre, or a set point, is run once.
    let mut s = setup("computed-torque", true, [0.0, 0.0], [0.04, 0.0]);
    s.reference = Reference::circle([0.0, 0.0], 0.04, 5.0, 0.0).unwrap();
    s.simulation.duration = 0.02;
    let r = agon_verify::review(&s).unwrap();
    assert_eq!(r.extra.len(), 1);
    let step = &r.extra[0];
    assert_eq!(step.slug, "step-start");
    assert_eq!(step.run.samples[0].q, [0.0, 0.0]);
    assert_eq!(step.run.samples[0].qd, [0.0, 0.0]);
    assert_eq!(r.main.run.samples[0].q, [0.04, 0.0]);
    // The Y1 rows read settling from the step and torques from both runs.
    assert!(
        r.comparisons.iter().all(|c| c.id == "Y1"),
        "{:?}",
        r.comparisons
    );
    assert!(!r.comparisons.is_empty());

    s.q0 = vec![0.0, 0.0];
    assert!(agon_verify::review(&s).unwrap().extra.is_empty());
    let mut set_point = setup("computed-torque", true, [0.01, 0.0], [0.0, 0.0]);
    set_point.simulation.duration = 0.02;
    assert!(agon_verify::review(&set_point).unwrap().extra.is_empty());
}

#[test]
fn a_reference_of_the_wrong_dimension_is_refused_before_simulating() {
    // The laws here track the rig's configuration (agon_synth::Space::Configuration,
    // two coordinates): a 3-D set point is an error, not a run.
    let mut s = setup("computed-torque", true, [0.01, 0.0], [0.0, 0.0]);
    s.reference = Reference::SetPoint {
        q: vec![0.01, 0.0, 0.0],
    };
    let e = run_closed_loop(&s).unwrap_err().to_string();
    assert!(
        e.contains("expected length 2, got 3") || e.contains("reference"),
        "{e}"
    );
    assert_eq!(agon_synth::Space::Task.dim(2, 3), 3);
}

#[test]
fn a_sampled_controller_runs_once_per_period_and_converges_to_the_continuous_law() {
    // The step above with the law run as a digital controller (zero-order hold on the
    // torques) at Ts, the RK4 step equal to Ts. Held torques are not a held
    // acceleration: W(q) and M(q) move within a period, and the 5.5 N pretension per
    // tendon then pushes a little (a stiffness of the hold), so no closed form of the
    // sampled loop is exact. What must hold: one law evaluation per control instant,
    // and first-order convergence to the continuous closed form as Ts -> 0 (the error
    // of a zero-order hold is O(Ts)): halving Ts halves the deviation.
    let deviation = |ts: f64| {
        let mut s = setup("computed-torque", true, [0.01, 0.005], [0.0, 0.0]);
        s.simulation.integrator = IntegratorKind::Rk4 { step: ts };
        s.simulation.control = agon_plant::sim::ControlMode::Sampled { period: ts };
        let run = run_closed_loop(&s).unwrap();
        assert!(run.end.completed, "{:?}", run.end);
        // One allocation per control instant t = 0, Ts, ..., 0.3 s.
        assert_eq!(run.allocation_calls, (0.3 / ts).round() as usize + 1);
        let mut worst: f64 = 0.0;
        for smp in &run.samples {
            for k in 0..2 {
                let exact = closed_form(2500.0, 50.0, [-0.01, -0.005][k], 0.0, smp.t);
                worst = worst.max((smp.q[k] - [0.01, 0.005][k] - exact).abs());
            }
        }
        worst
    };
    let (d1, d2) = (deviation(1e-4), deviation(5e-5));
    // Observed 1.31e-5 m and 6.55e-6 m: 0.13 % of the 10 mm step at 10 kHz.
    assert!(d1 > 1e-7 && d1 < 1e-4, "{d1:e}");
    let ratio = d1 / d2;
    assert!((ratio - 2.0).abs() < 0.1, "{d1:e} / {d2:e} = {ratio}");
}
