//! The models under simulation: energy conservation of the unforced, frictionless
//! models, and the elastic rig tending to the stiff one as the tendons stiffen
//! (docs/models.md 2.2: "As k -> infinity it reduces to 2.1").

use agon_plant::chain::{planar_2link, ta81_arm};
use agon_plant::sim::{
    simulate, total_energy, FnController, Method, NaturalSystemDynamics, SimOptions, SimStatus,
    ZeroController,
};
use agon_plant::tendon::{
    ElasticTendonDynamics, StiffTendonDynamics, TendonGeometry, TendonParams,
};
use agon_plant::{ElasticTendonPositioner, NaturalSystem, StiffTendonPositioner};

/// Largest relative energy deviation along a trajectory of `x = (q, qd)`.
fn energy_drift(sys: &dyn NaturalSystem, traj: &agon_plant::sim::Trajectory) -> f64 {
    let n = sys.nq();
    let x0 = traj.x_at(0).unwrap();
    let e0 = total_energy(sys, &x0[..n], &x0[n..]).unwrap();
    let scale = e0
        .abs()
        .max(sys.kinetic_energy(&x0[..n], &x0[n..]).unwrap());
    (0..traj.len())
        .map(|i| {
            let x = traj.x_at(i).unwrap();
            (total_energy(sys, &x[..n], &x[n..]).unwrap() - e0).abs() / scale
        })
        .fold(0.0, f64::max)
}

fn dopri(rtol: f64) -> Method {
    Method::dopri5(rtol, rtol * 1e-3)
}

#[test]
fn unforced_arms_conserve_energy_within_the_tolerance() {
    // Gravity does work but no torque acts and nothing dissipates: T + V is constant.
    for (name, sys, x0) in [
        (
            "ta81-arm",
            ta81_arm().unwrap(),
            vec![0.3, 0.4, -0.6, 0.9, 0.5, -0.2, 0.3, 0.1],
        ),
        (
            "planar-2link",
            planar_2link().unwrap(),
            vec![0.7, -0.4, 0.0, 1.0],
        ),
    ] {
        let dynamics = NaturalSystemDynamics::new(&sys);
        let mut prev = f64::INFINITY;
        for rtol in [1e-7, 1e-10] {
            let opts = SimOptions::new(0.0, 3.0, 0.01, dopri(rtol));
            let traj = simulate(&dynamics, &mut ZeroController::new(sys.nq()), &x0, &opts).unwrap();
            assert_eq!(traj.status, SimStatus::Completed, "{name}");
            let drift = energy_drift(&sys, &traj);
            // DOPRI5's global error is of the order of the tolerance per unit time
            // (HNW93 II.4); over 3 s of swinging allow 100x.
            assert!(
                drift < 100.0 * rtol,
                "{name}: drift {drift:e} at rtol {rtol:e}"
            );
            assert!(drift < prev, "{name}: drift must shrink with the tolerance");
            prev = drift;
        }
    }
}

#[test]
fn unforced_tendon_rigs_conserve_energy_within_the_tolerance() {
    // Stiff rig, T = 0: the workpiece coasts, rotors turning with it; the kinetic energy
    // (docs/models.md 2.1, scaled by r^2) is the only energy and is constant.
    let stiff = StiffTendonPositioner::thesis_rig();
    let x0 = [0.01, -0.005, 0.05, 0.03];
    let opts = SimOptions::new(0.0, 0.3, 0.005, dopri(1e-10));
    let traj = simulate(
        &StiffTendonDynamics { model: &stiff },
        &mut ZeroController::new(4),
        &x0,
        &opts,
    )
    .unwrap();
    assert_eq!(traj.status, SimStatus::Completed);
    let drift = energy_drift(&stiff, &traj);
    assert!(drift < 1e-8, "stiff drift {drift:e}");

    // Elastic rig, T = 0 from a displaced state: workpiece, rotors and tendon springs
    // exchange energy (tendons go slack as the unpowered rotors unwind), T + V constant.
    let elastic = ElasticTendonPositioner::thesis_rig();
    let x0 = [
        0.002, -0.001, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    ];
    let opts = SimOptions::new(0.0, 0.05, 0.0005, dopri(1e-10));
    let traj = simulate(
        &ElasticTendonDynamics { model: &elastic },
        &mut ZeroController::new(4),
        &x0,
        &opts,
    )
    .unwrap();
    assert_eq!(traj.status, SimStatus::Completed);
    let drift = energy_drift(&elastic, &traj);
    assert!(drift < 1e-7, "elastic drift {drift:e}");
    assert!(
        traj.events.iter().any(|e| e.name.ends_with("slack")),
        "unpowered rotors let the tendons go slack: {:?}",
        traj.events.len()
    );
}

/// Workpiece position after 0.03 s of a torque pattern, stiff and elastic with stiffness k.
fn elastic_vs_stiff_gap(k: f64) -> f64 {
    let geometry = TendonGeometry::square(0.08).unwrap();
    let params = TendonParams::thesis();
    let q0 = [0.0, 0.0];
    // Rest with 5 N in each tendon (T = r f = 0.05 N m), then a push towards +x, +y.
    let torques = [0.05, 0.05, 0.052, 0.051];
    let stiff = StiffTendonPositioner::new(geometry.clone(), params).unwrap();
    let elastic =
        ElasticTendonPositioner::with_pretension(geometry, params, k, 0.0, &q0, &[5.0; 4]).unwrap();
    let hold = |u: &mut [f64]| u.copy_from_slice(&torques);
    let opts = SimOptions::new(0.0, 0.03, 0.03, dopri(1e-10));
    let mut c1 = FnController::new(4, |_t, _x: &[f64], u: &mut [f64]| {
        hold(u);
        Ok(())
    });
    let ts = simulate(
        &StiffTendonDynamics { model: &stiff },
        &mut c1,
        &[0.0; 4],
        &opts,
    )
    .unwrap();
    let mut c2 = FnController::new(4, |_t, _x: &[f64], u: &mut [f64]| {
        hold(u);
        Ok(())
    });
    let te = simulate(
        &ElasticTendonDynamics { model: &elastic },
        &mut c2,
        &[0.0; 12],
        &opts,
    )
    .unwrap();
    assert_eq!(ts.status, SimStatus::Completed);
    assert_eq!(te.status, SimStatus::Completed);
    let xs = ts.x_final().unwrap();
    let xe = te.x_final().unwrap();
    (xs[0] - xe[0]).hypot(xs[1] - xe[1])
}

#[test]
fn elastic_rig_tends_to_the_stiff_rig_as_k_grows() {
    // docs/models.md 2.2: eps^2 = 1/k; the difference of the slow motion is O(eps^2) = O(1/k)
    // (Tikhonov, singular perturbation). Measured here: 5.1e-5, 4.1e-6, 2.2e-7, 4.4e-8 m
    // for k = 1e3, 1e4, 1e5, 1e6 N/m (the last ratio is set by the phase of the fast
    // oscillation at the sample instant).
    let gaps: Vec<f64> = [1e3, 1e4, 1e5, 1e6]
        .iter()
        .map(|&k| elastic_vs_stiff_gap(k))
        .collect();
    for w in gaps.windows(2) {
        // Each tenfold stiffening shrinks the gap at least threefold ...
        assert!(w[1] < 0.35 * w[0], "gaps {gaps:?}");
    }
    // ... and over three decades at least as fast as first order in 1/k.
    assert!(gaps[3] < 3e-3 * gaps[0], "gaps {gaps:?}");
    println!("elastic vs stiff gap after 30 ms for k = 1e3..1e6 N/m: {gaps:?}");
}
