//! The closed loop's per-sample path allocates nothing: the law, the allocation
//! and the plant's right-hand side of the thesis rig (EXPERIMENTS.md Y1, the
//! shipped design), counted by `allocation-counter`'s global allocator over many
//! calls after a warm-up, for the fast 4-tendon QP and the bias method. The
//! Clarabel path allocates inside the `clarabel` crate only; its count is
//! measured and pinned per call. A whole RK4 simulation allocates the same
//! with four times the steps, so the integrator's step adds nothing either.
//!
//! (The allocator is installed by the `allocation-counter` crate itself, so the
//! workspace's `unsafe_code = "forbid"` holds in this file.)

use agon_design::Design;
use agon_plant::chain::ta81_arm;
use agon_plant::sim::{simulate, Controller, Dynamics, Method, SimOptions};
use agon_plant::tendon::{ElasticTendonDynamics, StiffTendonDynamics};
use agon_plant::{ElasticTendonPositioner, NaturalSystem, PlantModel, StiffTendonPositioner};
use agon_synth::{
    AllocationKind, ControllerDesign, LawInput, LawKind, LawWorkspace, Reference, ReferencePoint,
    StiffTendonController,
};
use allocation_counter::measure;
use nalgebra::{DMatrix, DVector};

/// The shipped thesis design (4 tendons, computed torque, the 4 cm circle at
/// 5 rad/s) with the given allocation.
fn thesis(allocation: AllocationKind) -> (StiffTendonPositioner, ControllerDesign, Reference) {
    let design = Design::thesis_rig().expect("the built-in design");
    let PlantModel::TendonStiff(model) = design.setup.plant else {
        panic!("the thesis rig is a stiff tendon rig");
    };
    let mut controller = design.setup.controller.clone();
    controller.allocation = allocation;
    (model, controller, design.setup.reference.clone())
}

const FAST: AllocationKind = AllocationKind::Qp {
    fast: true,
    torque_ref: Some(0.055),
};
const CLARABEL: AllocationKind = AllocationKind::Qp {
    fast: false,
    torque_ref: Some(0.055),
};
const BIAS: AllocationKind = AllocationKind::Bias { bias_torque: 0.055 };

/// A state near the reference circle at sample `k` (time `k * 1e-4` s), off it
/// by a few millimetres and moving, so that the law asks for a real wrench.
fn state(k: usize) -> (f64, [f64; 4]) {
    let t = k as f64 * 1e-4;
    let (s, c) = (5.0 * t).sin_cos();
    let wobble = 0.003 * (37.0 * t).sin();
    (
        t,
        [
            (0.04 + wobble) * c,
            (0.04 - wobble) * s,
            -0.2 * s + 0.01,
            0.2 * c - 0.02,
        ],
    )
}

/// Heap allocations of `n` calls of the per-stage path `controller.control` and
/// `dynamics.rhs` at the states `offset..offset + n`.
fn per_stage(
    ctrl: &mut StiffTendonController<'_>,
    dynamics: &StiffTendonDynamics<'_>,
    offset: usize,
    n: usize,
) -> u64 {
    let mut u = [0.0; 4];
    let mut xd = [0.0; 4];
    let info = measure(|| {
        for k in offset..offset + n {
            let (t, x) = state(k);
            ctrl.control(t, &x, &mut u).expect("control");
            dynamics.rhs(t, &x, &u, &mut xd).expect("rhs");
            assert!(xd.iter().all(|v| v.is_finite()));
        }
    });
    info.count_total
}

fn loop_for(allocation: AllocationKind) -> (u64, u64, usize) {
    let (model, controller, reference) = thesis(allocation);
    let mut ctrl = StiffTendonController::new(&model, &controller, &reference).expect("controller");
    let dynamics = StiffTendonDynamics { model: &model };
    // Warm-up: the first calls size the reused buffers.
    per_stage(&mut ctrl, &dynamics, 0, 100);
    let once = per_stage(&mut ctrl, &dynamics, 100, 1000);
    let twice = per_stage(&mut ctrl, &dynamics, 1100, 2000);
    (once, twice, ctrl.calls)
}

#[test]
fn the_fast_allocation_loop_allocates_nothing_per_stage() {
    let (once, twice, calls) = loop_for(FAST);
    assert_eq!(calls, 3100);
    assert_eq!((once, twice), (0, 0));
}

#[test]
fn the_bias_allocation_loop_allocates_nothing_per_stage() {
    let (once, twice, calls) = loop_for(BIAS);
    assert_eq!(calls, 3100);
    assert_eq!((once, twice), (0, 0));
}

/// Clarabel's `solve` allocates inside the `clarabel` crate, once per call
/// ([`clarabel_allocations_per_solve`]), and the rest of the Clarabel path (the
/// law, `W(q)`, the in-place data updates, the KKT polish, the dynamics) adds
/// nothing: 1000 stages cost exactly 1000 solver allocations.
#[test]
fn the_clarabel_loop_allocates_only_inside_the_solver_a_constant_per_call() {
    let per_solve = clarabel_allocations_per_solve();
    let (once, twice, _) = loop_for(CLARABEL);
    eprintln!("Clarabel path: {once} allocations / 1000 stages, {twice} / 2000; a bare solve: {per_solve}");
    assert_eq!(
        per_solve, 1,
        "clarabel's own count changed: update the report"
    );
    assert_eq!((once, twice), (1000 * per_solve, 2000 * per_solve));
}

/// Allocations of one `DefaultSolver::solve` on a small QP updated in place as
/// the allocator does (`update_A`, `update_b`, presolve off), after a warm-up.
/// In clarabel 0.11 it is one: `solve` resets its `solve` timer, whose
/// `clear()` drops the nested `IP iteration` timer with its own sub-timer map;
/// re-creating that map on the next insert allocates its table.
fn clarabel_allocations_per_solve() -> u64 {
    use clarabel::algebra::CscMatrix;
    use clarabel::solver::{
        DefaultSettings, DefaultSolver, IPSolver, SupportedConeT::NonnegativeConeT,
        SupportedConeT::ZeroConeT,
    };
    // minimize 1/2 |x|^2 s.t. x_1 + x_2 = b_0, x >= 0.
    let p = CscMatrix::new(2, 2, vec![0, 1, 2], vec![0, 1], vec![1.0, 1.0]);
    let a_nz = vec![1.0, -1.0, 1.0, -1.0];
    let a = CscMatrix::new(3, 2, vec![0, 2, 4], vec![0, 1, 0, 2], a_nz.clone());
    let mut b = vec![1.0, 0.0, 0.0];
    let cones = [ZeroConeT(1), NonnegativeConeT(2)];
    let settings = DefaultSettings {
        verbose: false,
        presolve_enable: false,
        ..DefaultSettings::default()
    };
    let mut solver = DefaultSolver::new(&p, &[0.0, 0.0], &a, &b, &cones, settings).expect("QP");
    solver.solve();
    let n = 100;
    let info = measure(|| {
        for k in 0..n {
            b[0] = 1.0 + k as f64 * 1e-3;
            solver.update_A(&a_nz).expect("A");
            solver.update_b(&b).expect("b");
            solver.solve();
        }
    });
    assert!((solver.solution.x[0] - b[0] / 2.0).abs() < 1e-6);
    assert_eq!(info.count_total % n, 0, "not a constant per solve");
    info.count_total / n
}

/// Allocations of a whole simulation of the fast loop over 0.02 s with RK4 step `h`
/// (20 output samples at 1e-3 s).
fn simulation(h: f64) -> u64 {
    let (model, controller, reference) = thesis(FAST);
    let mut ctrl = StiffTendonController::new(&model, &controller, &reference).expect("controller");
    let dynamics = StiffTendonDynamics { model: &model };
    let x0 = [0.04, 0.0, 0.0, 0.0];
    let opts = SimOptions::new(0.0, 0.02, 1e-3, Method::Rk4 { h });
    // Warm-up run, then the counted one with a fresh controller.
    simulate(&dynamics, &mut ctrl, &x0, &opts).expect("simulate");
    let mut ctrl = StiffTendonController::new(&model, &controller, &reference).expect("controller");
    let mut len = 0;
    let info = measure(|| {
        let traj = simulate(&dynamics, &mut ctrl, &x0, &opts).expect("simulate");
        len = traj.len();
    });
    assert_eq!(len, 21);
    info.count_total
}

/// The recording allocates per output sample (the trajectory's vectors, the bias
/// baseline's copy); the steps between samples allocate nothing, so four times
/// the RK4 steps (and right-hand sides and control calls) cost no allocation.
#[test]
fn rk4_steps_between_outputs_allocate_nothing() {
    let coarse = simulation(1e-4);
    let fine = simulation(2.5e-5);
    eprintln!("simulate 0.02 s: {coarse} allocations with h = 1e-4, {fine} with h = 2.5e-5");
    assert_eq!(coarse, fine);
}

/// A serial chain's per-sample calls with its `Data`: `M`, `C`, `g`, `Mdot` and
/// the forward dynamics of the [TA81] arm, and computed torque on it through a
/// `LawWorkspace` built for the model.
#[test]
fn chain_calls_with_data_allocate_nothing() {
    let arm = ta81_arm().expect("arm");
    let mut data = arm.data();
    let (q, qd, tau) = (
        [0.3, -0.7, 1.1, 0.4],
        [0.5, -1.2, 0.8, 2.0],
        [1.0, 0.5, -0.3, 0.2],
    );
    let mut m = DMatrix::zeros(4, 4);
    let mut c = DMatrix::zeros(4, 4);
    let mut md = DMatrix::zeros(4, 4);
    let mut g = DVector::zeros(4);
    let mut qdd = DVector::zeros(4);
    let law = LawKind::from_key("computed-torque")
        .expect("registered")
        .build(
            &arm,
            &thesis(FAST).1.gains,
            &Reference::SetPoint { q: vec![0.0; 4] },
        )
        .expect("law");
    let mut ws = LawWorkspace::for_system(&arm);
    let r = ReferencePoint::zeros(4);
    let mut w = [0.0; 4];
    let mut run = || {
        arm.mass_matrix_with(&mut data, &q, &mut m).expect("M");
        arm.coriolis_matrix_with(&mut data, &q, &qd, &mut c)
            .expect("C");
        arm.gravity_with(&mut data, &q, &mut g).expect("g");
        arm.mass_matrix_dot_with(&mut data, &q, &qd, &mut md)
            .expect("Mdot");
        arm.forward_dynamics_with(&mut data, &q, &qd, &tau, &mut qdd)
            .expect("qdd");
        let at = LawInput {
            sys: &arm,
            q: &q,
            qd: &qd,
            r: &r,
        };
        law.wrench(&at, &mut ws, &mut w).expect("law");
    };
    run();
    let info = measure(|| {
        for _ in 0..100 {
            run();
        }
    });
    assert_eq!(info.count_total, 0);
    // The same numbers as the allocating calls.
    let mut qdd_plain = DVector::zeros(4);
    arm.forward_dynamics(&q, &qd, &tau, &mut qdd_plain)
        .expect("qdd");
    assert_eq!(qdd, qdd_plain);
}

/// The elastic rig's right-hand side and event functions (slack, taut, workspace)
/// at states around its rest point [Y97 2.2], with the thesis pretension.
#[test]
fn elastic_rig_rhs_and_events_allocate_nothing() {
    let rig = ElasticTendonPositioner::thesis_rig();
    let dynamics = ElasticTendonDynamics { model: &rig };
    let (nx, ne) = (dynamics.nx(), dynamics.n_events());
    assert_eq!((nx, ne), (12, 9));
    let mut x = vec![0.0; nx];
    let mut xd = vec![0.0; nx];
    let mut g = vec![0.0; ne];
    let u = [0.05, 0.06, 0.04, 0.05];
    let info = measure(|| {
        for k in 0..1000 {
            let s = (k as f64 * 1e-2).sin();
            x[0] = 0.01 * s;
            x[1] = -0.005 * s;
            x[2] = 1e-3 * s;
            x[6] = 0.1 * s;
            dynamics.rhs(0.0, &x, &u, &mut xd).expect("rhs");
            dynamics.event_values(0.0, &x, &mut g).expect("events");
            assert!(xd.iter().chain(&g).all(|v| v.is_finite()));
        }
    });
    assert_eq!(info.count_total, 0);
}

/// The decentralized controller's per-sample path (docs/models.md 4.5): the command
/// (motor references through the tendon lengths, the base torque by the bias
/// allocation of `w = 0`, the corrections) and the observers' rates allocate nothing
/// on the thesis rig, over 1000 states near the Y8 circle after a warm-up.
#[test]
fn the_decentralized_command_and_observer_rates_allocate_nothing() {
    use agon_synth::{
        DecentralizedController, DecentralizedDesign, VelocityFilter, VelocitySource,
    };
    let model = StiffTendonPositioner::thesis_rig();
    let reference = Reference::circle([0.0, 0.0], 0.04, 5.0, 0.0).expect("circle");
    let filter = VelocityFilter::unit_gain(1000.0).expect("filter");
    for velocity in [VelocitySource::Measured, VelocitySource::Filter(filter)] {
        let design = DecentralizedDesign {
            kp: 15775.36,
            kv: 177.6,
            bias_torque: 0.05,
            observer: [100.0, 3100.0, -3.0],
            velocity,
        };
        let mut c =
            DecentralizedController::new(&model, design, &reference, &[0.04, 0.0]).expect("ctrl");
        let mut xc = c.initial_states();
        xc.iter_mut()
            .enumerate()
            .for_each(|(i, v)| *v = 1e-3 * i as f64);
        let mut rates = vec![0.0; xc.len()];
        let mut correction = [0.0; 4];
        let mut step = |c: &mut DecentralizedController<'_>, k: usize| {
            let (t, x) = state(k);
            c.command_into(t, &x[..2], &x[2..], &xc).expect("command");
            correction.copy_from_slice(&c.command().correction);
            c.state_rates_into(&x[..2], &xc, &correction, &mut rates)
                .expect("rates");
            assert!(rates.iter().all(|v| v.is_finite()));
        };
        step(&mut c, 0);
        let info = measure(|| {
            for k in 1..1001 {
                step(&mut c, k);
            }
        });
        assert_eq!(info.count_total, 0, "{velocity:?}");
    }
}

/// The arm laws of [TA81] and [K87] (docs/models.md 4.1, 4.2): `wrench` and `lyapunov`
/// of joint PD + gravity, task PD with task and joint damping, and exact linearization
/// (square, on the [TA81] arm's task map) allocate nothing once their workspace has
/// made its task buffers (the first call).
#[test]
fn arm_laws_allocate_nothing_per_call() {
    use agon_plant::chain::Ta81TaskMap;
    use agon_plant::ChainOutput;
    let arm = ta81_arm().expect("arm");
    let out = ChainOutput::Ta81(Ta81TaskMap::default());
    let gains = agon_synth::PdGains::from_kp_kv(30.0, 15.0);
    let reference = Reference::SetPoint {
        q: vec![0.8, 0.1, 0.9, 1.57],
    };
    let (q, qd) = ([0.1, -0.3, 1.5, 0.37], [0.2, -0.1, 0.3, 0.05]);
    let r = ReferencePoint {
        q: vec![0.8, 0.1, 0.9, 1.57],
        qd: vec![0.1, 0.0, -0.1, 0.0],
        qdd: vec![0.0, 0.2, 0.0, 0.0],
    };
    for key in [
        "joint-pd-gravity",
        "task-pd",
        "task-pd-joint-damping",
        "exact-linearization",
        "exact-linearization-m-weighted",
    ] {
        let law = LawKind::from_key(key)
            .expect("registered")
            .build_for_output(&arm, &out, &gains, &reference)
            .expect("law");
        let mut ws = LawWorkspace::for_system(&arm);
        let mut w = [0.0; 4];
        let at = LawInput {
            sys: &arm,
            q: &q,
            qd: &qd,
            r: &r,
        };
        let mut run = || {
            law.wrench(&at, &mut ws, &mut w).expect("wrench");
            law.lyapunov(&at, &mut ws).expect("lyapunov");
        };
        run();
        let info = measure(|| {
            for _ in 0..100 {
                run();
            }
        });
        assert_eq!(info.count_total, 0, "{key}");
    }
}
