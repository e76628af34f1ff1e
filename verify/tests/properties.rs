//! The properties over sampled domains: correct models hold, deliberately broken ones
//! fail with a counterexample that is re-checked, closed-form cases agree.

mod common;
use common::lambda_min_2link;

use agon_plant::chain::planar_2link;
use agon_plant::{NaturalSystem, SerialChain, StiffTendonPositioner, TendonGeometry};
use agon_synth::allocation::{Method, Objective};
use agon_synth::{TorqueBounds, WrenchSet};
use agon_verify::property::{
    check, Identities, MassMatrix, Property, Skew, StaticAllocation, StaticBound,
};
use agon_verify::{Block, SampleOptions, Sampler, Status};
use nalgebra::{DMatrix, DVector};

/// How a model is broken.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Break {
    None,
    /// `C^T` for `C`.
    TransposedC,
    /// `1.5 C`: `Mdot - 2C` is no longer skew.
    ScaledC,
    /// `-g` for `g`.
    GravitySign,
    /// `M - 0.1 q1^2 I`: indefinite for `|q1| > ~0.8`.
    IndefiniteM,
}

/// The 2-link planar arm with one defect.
#[derive(Debug)]
struct Broken {
    arm: SerialChain,
    how: Break,
}

impl NaturalSystem for Broken {
    fn nq(&self) -> usize {
        2
    }
    fn check_configuration(&self, q: &[f64]) -> agon_plant::Result<()> {
        self.arm.check_configuration(q)
    }
    fn mass_matrix(&self, q: &[f64], m: &mut DMatrix<f64>) -> agon_plant::Result<()> {
        self.arm.mass_matrix(q, m)?;
        if self.how == Break::IndefiniteM {
            for k in 0..2 {
                m[(k, k)] -= 0.1 * q[0] * q[0];
            }
        }
        Ok(())
    }
    fn coriolis_matrix(
        &self,
        q: &[f64],
        qd: &[f64],
        c: &mut DMatrix<f64>,
    ) -> agon_plant::Result<()> {
        self.arm.coriolis_matrix(q, qd, c)?;
        match self.how {
            Break::TransposedC => c.transpose_mut(),
            Break::ScaledC => *c *= 1.5,
            _ => {}
        }
        Ok(())
    }
    fn gravity(&self, q: &[f64], g: &mut DVector<f64>) -> agon_plant::Result<()> {
        self.arm.gravity(q, g)?;
        if self.how == Break::GravitySign {
            g.neg_mut();
        }
        Ok(())
    }
    fn mass_matrix_dot(
        &self,
        q: &[f64],
        qd: &[f64],
        m: &mut DMatrix<f64>,
    ) -> agon_plant::Result<()> {
        self.arm.mass_matrix_dot(q, qd, m)
    }
    fn inverse_dynamics(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        tau: &mut DVector<f64>,
    ) -> agon_plant::Result<()> {
        self.arm.inverse_dynamics(q, qd, qdd, tau)
    }
    fn potential_energy(&self, q: &[f64]) -> agon_plant::Result<f64> {
        self.arm.potential_energy(q)
    }
    fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> agon_plant::Result<f64> {
        self.arm.kinetic_energy(q, qd)
    }
}

fn arm(how: Break) -> Broken {
    Broken {
        arm: planar_2link().unwrap(),
        how,
    }
}

fn joints() -> Block {
    let pi = std::f64::consts::PI;
    Block::new("q", vec![-pi, -pi], vec![pi, pi])
}

fn speeds() -> Block {
    Block::new("qd", vec![-3.0, -3.0], vec![3.0, 3.0])
}

fn opts(samples: u64) -> SampleOptions {
    SampleOptions {
        samples,
        seed: 7,
        sampler: Sampler::Sobol,
        ..SampleOptions::default()
    }
}

fn fails_with_rechecked_counterexample(r: &agon_verify::PropertyReport) {
    assert_eq!(r.status, Status::Fails, "{r:#?}");
    let c = r.counterexample.as_ref().unwrap();
    assert!(c.margin < 0.0 && c.rechecked, "{c:?}");
}

#[test]
fn the_correct_arm_holds_every_model_property() {
    let a = arm(Break::None);
    for r in [
        check(&MassMatrix::new(&a, joints()), &opts(2000)).unwrap(),
        check(&Skew::new(&a, joints(), speeds()), &opts(2000)).unwrap(),
        check(&Identities::new(&a, joints(), speeds()), &opts(2000)).unwrap(),
    ] {
        assert_eq!(r.status, Status::Holds, "{r:#?}");
        assert_eq!(r.samples, 2000);
        assert!(r.margin >= 0.0);
    }
}

#[test]
fn each_broken_model_fails_the_property_it_breaks() {
    // C^T keeps x^T C x (so skew and Mdot = C + C^T still hold) but breaks
    // C qd = ID(q, qd, 0) - g: identity 3 of Identities::NAMES.
    let t = arm(Break::TransposedC);
    let r = check(&Identities::new(&t, joints(), speeds()), &opts(500)).unwrap();
    fails_with_rechecked_counterexample(&r);
    assert_eq!(r.counterexample.unwrap().index, Some(3));
    assert_eq!(
        check(&Skew::new(&t, joints(), speeds()), &opts(500))
            .unwrap()
            .status,
        Status::Holds
    );

    let s = arm(Break::ScaledC);
    fails_with_rechecked_counterexample(
        &check(&Skew::new(&s, joints(), speeds()), &opts(500)).unwrap(),
    );

    let g = arm(Break::GravitySign);
    let r = check(&Identities::new(&g, joints(), speeds()), &opts(500)).unwrap();
    fails_with_rechecked_counterexample(&r);
    assert_eq!(r.counterexample.unwrap().index, Some(3));

    // M - 0.1 q1^2 I loses definiteness where 0.1 q1^2 > lambda_min(M(q2)), i.e. for
    // |q1| above about 0.8 rad (lambda_min >= 0.066, the closed form below): the
    // counterexample lies there, and its reported lambda_min is the closed form's
    // minus 0.1 q1^2.
    let m = arm(Break::IndefiniteM);
    let r = check(&MassMatrix::new(&m, joints()), &opts(500)).unwrap();
    fails_with_rechecked_counterexample(&r);
    let q = r.counterexample.as_ref().unwrap().point["q"]
        .as_array()
        .unwrap()
        .clone();
    let (q1, q2) = (q[0].as_f64().unwrap(), q[1].as_f64().unwrap());
    assert!(q1.abs() > 0.8, "{q:?}");
    let want = lambda_min_2link(q2) - 0.1 * q1 * q1;
    assert!(
        (r.worst_value - want).abs() < 1e-12,
        "{} vs {want}",
        r.worst_value
    );
    assert!(r.worst_value < 0.0);
}

#[test]
fn mass_matrix_bounds_match_the_closed_form_of_the_2link_arm() {
    // On a grid of q2 (q1 fixed: M does not depend on it) the reported lambda_min is
    // the closed form's minimum over the same points, to rounding.
    let a = planar_2link().unwrap();
    let block = Block::new("q", vec![0.3, 0.0], vec![0.3 + 1e-9, std::f64::consts::PI]);
    let o = SampleOptions {
        samples: 1 << 12,
        sampler: Sampler::Grid,
        ..opts(0)
    };
    let r = check(&MassMatrix::new(&a, block), &o).unwrap();
    assert_eq!(r.status, Status::Holds);
    let k = 64; // 4096 = 64^2 grid points: q2 at the 64 cell centres.
    let want = (0..k)
        .map(|j| lambda_min_2link((j as f64 + 0.5) / k as f64 * std::f64::consts::PI))
        .fold(f64::INFINITY, f64::min);
    let got = r.bounds["lambda_min"].as_f64().unwrap();
    assert!(
        (got - want).abs() < 1e-12 * want.abs().max(1.0),
        "{got} vs {want}"
    );
    // lambda_min is smallest with the arm stretched (q2 -> 0) and grows as it folds.
    assert!(lambda_min_2link(0.0) < lambda_min_2link(1.0));
}

#[test]
fn tensions_at_the_centre_of_a_square_match_the_closed_form_disk() {
    // Four cables to the corners of a square, the workpiece at the centre, tensions in
    // [t_min, t_max]: a disk of forces of radius rho is feasible iff
    // rho <= t_max - t_min. (At the centre the directions are +-e1, +-e2: a force
    // (fx, fy) takes f_right - f_left = fx, f_up - f_down = fy, each difference at
    // most t_max - t_min, and a disk of radius rho needs |fx|, |fy| up to rho.)
    let a = 0.08;
    let geometry = TendonGeometry::new(&[[-a, 0.0], [0.0, -a], [a, 0.0], [0.0, a]]).unwrap();
    let plant =
        StiffTendonPositioner::new(geometry.clone(), agon_plant::TendonParams::thesis()).unwrap();
    let r = plant.params.pulley_radius;
    let (f_min, f_max) = (0.5, 5.0); // tensions (N): torques r f
    let bounds = TorqueBounds::uniform(4, r * f_min, r * f_max).unwrap();
    let centre = Block::new("q", vec![0.0, 0.0], vec![1e-12, 1e-12]);
    let verdict = |radius: f64| {
        let p = StaticAllocation::new(
            &plant,
            bounds.clone(),
            Method::Clarabel,
            Objective::MinNorm,
            WrenchSet::Disk {
                center: [0.0, 0.0],
                radius,
            },
            StaticBound::Tension,
            centre.clone(),
        );
        assert_eq!(p.name(), "tension-positivity");
        check(&p, &opts(256)).unwrap().status
    };
    let edge = f_max - f_min;
    assert_eq!(verdict(edge - 1e-3), Status::Holds);
    assert_eq!(verdict(edge + 1e-3), Status::Fails);
}

#[test]
fn merged_shards_give_the_unsharded_verdict() {
    // Three shards of a failing and a holding property, merged, equal the unsharded
    // run field for field (timings aside): the same worst point, shrunk the same way.
    let bad = arm(Break::IndefiniteM);
    let good = arm(Break::None);
    let run = |shard: (u64, u64)| {
        let o = SampleOptions { shard, ..opts(900) };
        vec![
            check(&MassMatrix::new(&bad, joints()), &o).unwrap(),
            check(&Skew::new(&good, joints(), speeds()), &o).unwrap(),
        ]
    };
    let whole = run((0, 1));
    let shards: Vec<_> = (0..3).map(|i| run((i, 3))).collect();
    let merged = agon_verify::merge(&shards).unwrap();
    assert_eq!(merged.len(), 2);
    for (m, w) in merged.iter().zip(&whole) {
        let mut m = m.clone();
        m.throughput_states_per_s = w.throughput_states_per_s;
        assert_eq!(&m, w);
    }
    assert_eq!(merged[0].status, Status::Fails);
    // A shard given twice is refused.
    let twice = vec![shards[0].clone(), shards[0].clone(), shards[2].clone()];
    assert!(agon_verify::merge(&twice).is_err());
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 64, ..Default::default() })]
    /// The user-facing strategy and residual helper on the 2-link arm: every sampled
    /// state's identities hold to 1e-9.
    #[test]
    fn the_testing_strategies_drive_a_users_property_test(
        (q, qd) in agon_verify::testing::states(vec![-3.0, -3.0], vec![3.0, 3.0], 2.0)
    ) {
        let a = planar_2link().unwrap();
        let r = agon_verify::testing::worst_identity_residual(&a, &q, &qd).unwrap();
        proptest::prop_assert!(r < 1e-9, "{r:e} at q {q:?} qd {qd:?}");
    }
}

#[test]
fn static_voltage_at_rest_is_r_over_kt_times_the_torque() {
    // The bias allocation of a zero force at the centre of the square gives T_i = N on
    // every motor [Y97 (3.6)], so at rest u_V = (R / k_t) N = 1.2 / 0.0565 * 0.055
    // = 1.16814... V (docs/models.md 2.4, the thesis motor): within 24 V, beyond 1 V.
    let plant = StiffTendonPositioner::thesis_rig();
    let bounds = TorqueBounds::uniform(4, 0.0, 1.13).unwrap();
    let centre = Block::new("q", vec![0.0, 0.0], vec![1e-12, 1e-12]);
    let verdict = |limit: f64| {
        let mut motor = agon_plant::DcMotor::clifton_jdth_2250();
        motor.voltage_limit = limit;
        let p = StaticAllocation::new(
            &plant,
            bounds.clone(),
            Method::Bias { n: 0.055 },
            Objective::MinNorm,
            WrenchSet::Disk {
                center: [0.0, 0.0],
                radius: 0.0,
            },
            StaticBound::Voltage(motor),
            centre.clone(),
        );
        assert_eq!(p.name(), "voltage");
        check(&p, &opts(64)).unwrap()
    };
    let ok = verdict(24.0);
    assert_eq!(ok.status, Status::Holds);
    let want = 1.2 / 0.0565 * 0.055;
    assert!(
        (ok.worst_value - want).abs() < 1e-6,
        "{} vs {want}",
        ok.worst_value
    );
    assert_eq!(verdict(1.0).status, Status::Fails);
}
