//! The task-space laws of [TA81] and [K87] on serial chains: K1 (exact linearization
//! equals the operational-space form), K2 (refusal at a singular J), `ydd = u` for
//! every resolution, and hand computations of the energy-shaping laws.

use std::sync::Arc;

use agon_plant::chain::{ta81_arm, FramePointMap, Joint, Link, Ta81TaskMap};
use agon_plant::{ChainOutput, NaturalSystem, OutputMap, SerialChain};
use agon_synth::{
    operational_space_torque, ControlLaw, ExactLinearization, JointPdGravity, LawInput, LawKind,
    LawWorkspace, PdGains, Reference, ReferencePoint, Resolution, SynthError, TaskDamping, TaskPd,
};
use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, Vector3};

fn diag(v: &[f64]) -> DMatrix<f64> {
    DMatrix::from_diagonal(&DVector::from_column_slice(v))
}

/// A deterministic uniform sequence in [lo, hi) (64-bit LCG, Knuth's MMIX constants).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// A planar 3-link arm (links 0.5, 0.4, 0.3 m, 1 kg, thin rods) in the vertical x-y
/// plane with its tip (x, y): a redundant map, ny = 2 < nq = 3.
fn planar_3link() -> (SerialChain, FramePointMap) {
    let ls = [0.5, 0.4, 0.3];
    let mut joints = Vec::new();
    let mut links = Vec::new();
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

fn sigma_min(map: &dyn OutputMap, q: &[f64]) -> f64 {
    let mut j = DMatrix::zeros(map.ny(), map.nq_out());
    map.jacobian(q, &mut j).unwrap();
    j.svd(false, false).singular_values.min()
}

/// `ydd = J qdd + Jdot qd` under `tau` (forward dynamics of the chain).
fn task_acceleration(
    sys: &SerialChain,
    map: &dyn OutputMap,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> DVector<f64> {
    let n = q.len();
    let mut qdd = DVector::zeros(n);
    sys.forward_dynamics(q, qd, tau, &mut qdd).unwrap();
    let mut j = DMatrix::zeros(map.ny(), n);
    map.jacobian(q, &mut j).unwrap();
    let mut jdqd = DVector::zeros(map.ny());
    map.jacobian_dot_qd(q, qd, &mut jdqd).unwrap();
    j * qdd + jdqd
}

fn el(map: Arc<dyn OutputMap>, res: Resolution) -> ExactLinearization {
    let ny = map.ny();
    ExactLinearization::new(map, diag(&vec![25.0; ny]), diag(&vec![10.0; ny]), res).unwrap()
}

/// docs/experiments.md K1: at 200 random states of the [TA81] arm (joint angles in
/// [-pi, pi), rates in [-2, 2) rad/s, u in [-5, 5)), the exact linearization
/// `M J^-1 (u - Jdot qd) + V` equals `J^T (Lambda u + mu)`, `Lambda = J^-T M J^-1`, to
/// 1e-9 relative. States with sigma_min(J) < 0.05 are skipped: there both forms lose
/// digits as 1/sigma^2 (the comparison is of formulas, not of conditioning); the
/// band 1e-9 leaves ~5 digits above the ~1e-14 rounding of two different
/// factorizations at condition numbers up to ~1e2.
#[test]
fn k1_exact_linearization_equals_the_operational_space_form() {
    let arm = ta81_arm().unwrap();
    let map: Arc<dyn OutputMap> = Arc::new(Ta81TaskMap::default());
    let law = el(map.clone(), Resolution::MinimumNorm);
    let mut ws = LawWorkspace::for_system(&arm);
    let mut rng = Lcg(7);
    let (mut checked, mut worst) = (0, 0.0f64);
    let r = ReferencePoint::zeros(4);
    while checked < 200 {
        let q: Vec<f64> = (0..4)
            .map(|_| rng.next(-std::f64::consts::PI, std::f64::consts::PI))
            .collect();
        let qd: Vec<f64> = (0..4).map(|_| rng.next(-2.0, 2.0)).collect();
        let u: Vec<f64> = (0..4).map(|_| rng.next(-5.0, 5.0)).collect();
        if sigma_min(&*map, &q) < 0.05 {
            continue;
        }
        let mut tau = [0.0; 4];
        let at = LawInput {
            sys: &arm,
            q: &q,
            qd: &qd,
            r: &r,
        };
        law.torque_for(&at, &u, &mut ws, &mut tau).unwrap();
        let os = operational_space_torque(&arm, &*map, &q, &qd, &u).unwrap();
        let tau = DVector::from_column_slice(&tau);
        let rel = (&tau - &os).norm() / tau.norm().max(1e-300);
        worst = worst.max(rel);
        assert!(rel < 1e-9, "K1 at q = {q:?}, qd = {qd:?}: relative {rel:e}");
        // And it linearizes: ydd = u (same band, same reason).
        let ydd = task_acceleration(&arm, &*map, &q, &qd, tau.as_slice());
        let ud = DVector::from_column_slice(&u);
        assert!(
            (&ydd - &ud).norm() <= 1e-9 * (1.0 + ud.norm()),
            "ydd = {ydd}, u = {ud}"
        );
        checked += 1;
    }
    println!("K1: worst relative difference over {checked} states {worst:e}");
}

/// K1 for a redundant map (planar 3-link, ny = 2): the M-weighted resolution is the
/// operational-space torque (with the null-space part of V); the minimum-norm one is
/// another torque with the same `ydd = u` (both to 1e-9, as in K1).
#[test]
fn k1_redundant_m_weighted_is_operational_space_and_both_resolutions_linearize() {
    let (chain, map) = planar_3link();
    let map: Arc<dyn OutputMap> = Arc::new(map);
    let mw = el(map.clone(), Resolution::MassWeighted);
    let mn = el(map.clone(), Resolution::MinimumNorm);
    let mut ws = LawWorkspace::for_system(&chain);
    let mut rng = Lcg(11);
    let r = ReferencePoint::zeros(2);
    let mut differ = 0;
    let mut n = 0;
    while n < 100 {
        let q: Vec<f64> = (0..3).map(|_| rng.next(-3.0, 3.0)).collect();
        let qd: Vec<f64> = (0..3).map(|_| rng.next(-2.0, 2.0)).collect();
        let u: Vec<f64> = (0..2).map(|_| rng.next(-5.0, 5.0)).collect();
        if sigma_min(&*map, &q) < 0.05 {
            continue;
        }
        let at = LawInput {
            sys: &chain,
            q: &q,
            qd: &qd,
            r: &r,
        };
        let (mut t_mw, mut t_mn) = ([0.0; 3], [0.0; 3]);
        mw.torque_for(&at, &u, &mut ws, &mut t_mw).unwrap();
        mn.torque_for(&at, &u, &mut ws, &mut t_mn).unwrap();
        let os = operational_space_torque(&chain, &*map, &q, &qd, &u).unwrap();
        let t_mw = DVector::from_column_slice(&t_mw);
        assert!(
            (&t_mw - &os).norm() <= 1e-9 * t_mw.norm(),
            "M-weighted vs OS at {q:?}"
        );
        let ud = DVector::from_column_slice(&u);
        for t in [t_mw.as_slice(), &t_mn[..]] {
            let ydd = task_acceleration(&chain, &*map, &q, &qd, t);
            assert!(
                (&ydd - &ud).norm() <= 1e-9 * (1.0 + ud.norm()),
                "ydd = {ydd} u = {ud}"
            );
        }
        if (&t_mw - DVector::from_column_slice(&t_mn)).norm() > 1e-6 * t_mw.norm() {
            differ += 1;
        }
        n += 1;
    }
    // The two resolutions are different torques (not the same formula twice).
    assert!(
        differ > 90,
        "minimum-norm and M-weighted torques differ at only {differ} of 100 states"
    );
}

/// docs/experiments.md K2: at the upright arm q = 0 ([TA81] arm: the hand on the yaw
/// axis and the links aligned) J loses rank; the law refuses with the configuration
/// and the smallest singular value (0 up to rounding: below 1e-12), not with torques.
/// Near it (elbow bent by 1e-5 rad, hand on the axis at theta_2 = 0) sigma_min is still
/// below the default guard 1e-3 and the law refuses too; at the T1 start it answers.
#[test]
fn k2_exact_linearization_refuses_at_a_singular_configuration() {
    let arm = ta81_arm().unwrap();
    let map: Arc<dyn OutputMap> = Arc::new(Ta81TaskMap::default());
    let law = el(map.clone(), Resolution::MinimumNorm);
    let mut ws = LawWorkspace::for_system(&arm);
    let r = ReferencePoint {
        q: vec![0.5, 0.1, 1.0, 1.57],
        qd: vec![0.0; 4],
        qdd: vec![0.0; 4],
    };
    let mut tau = [0.0; 4];
    for q in [[0.0, 0.0, 0.0, 0.0], [0.3, 0.0, 1e-5, 0.0]] {
        let at = LawInput {
            sys: &arm,
            q: &q,
            qd: &[0.0; 4],
            r: &r,
        };
        match law.wrench(&at, &mut ws, &mut tau) {
            Err(SynthError::SingularJacobian {
                q: at_q,
                sigma_min,
                guard,
                ..
            }) => {
                assert_eq!(at_q, q.to_vec());
                assert!(sigma_min < 1e-3, "sigma_min = {sigma_min}");
                assert_eq!(guard, 1e-3);
                let msg = law.wrench(&at, &mut ws, &mut tau).unwrap_err().to_string();
                assert!(msg.contains("smallest singular value"), "{msg}");
                assert!(msg.contains(&format!("{:.4}", q[0])), "{msg}");
                if q == [0.0; 4] {
                    assert!(sigma_min < 1e-12, "sigma_min = {sigma_min}");
                }
            }
            other => panic!("expected a refusal at q = {q:?}, got {other:?} with tau = {tau:?}"),
        }
    }
    // The T1 start (relative angles of the absolute (0, -0.3, 1.2, 1.57)) is regular.
    let q = [0.0, -0.3, 1.5, 0.37];
    let at = LawInput {
        sys: &arm,
        q: &q,
        qd: &[0.0; 4],
        r: &r,
    };
    law.wrench(&at, &mut ws, &mut tau).unwrap();
    assert!(
        tau.iter().all(|t| t.is_finite() && t.abs() < 100.0),
        "{tau:?}"
    );
}

/// [TA81 (32)] and (38) by hand at the T1 start, from the map's J and the chain's g:
/// `tau = g - J^T (K_p e + K_d J qd)` and `g - J^T K_p e - K_d qd`; [TA81 (22)]:
/// `g - K_p e - K_d qd`.
#[test]
fn energy_shaping_laws_match_their_equations() {
    let arm = ta81_arm().unwrap();
    let map = Ta81TaskMap::default();
    let q = [0.1, -0.3, 1.5, 0.37];
    let qd = [0.2, -0.1, 0.3, 0.05];
    let yd = vec![0.9, 0.2, 0.9, 1.5];
    let mut y = DVector::zeros(4);
    map.output(&q, &mut y).unwrap();
    let mut j = DMatrix::zeros(4, 4);
    map.jacobian(&q, &mut j).unwrap();
    let mut g = DVector::zeros(4);
    arm.gravity(&q, &mut g).unwrap();
    let e = &y - DVector::from_column_slice(&yd);
    let qdv = DVector::from_column_slice(&qd);
    let kp = diag(&[30.0, 30.0, 30.0, 5.0]);
    let kd = diag(&[15.0, 20.0, 15.0, 5.0]);
    let kj = diag(&[1.0, 2.0, 3.0, 4.0]);
    let r = ReferencePoint {
        q: yd.clone(),
        qd: vec![0.0; 4],
        qdd: vec![0.0; 4],
    };
    let at = LawInput {
        sys: &arm,
        q: &q,
        qd: &qd,
        r: &r,
    };
    let mut ws = LawWorkspace::for_system(&arm);
    let cases: Vec<(Box<dyn ControlLaw>, DVector<f64>)> = vec![
        (
            Box::new(
                TaskPd::new(
                    Arc::new(map.clone()),
                    kp.clone(),
                    TaskDamping::Task(kd.clone()),
                )
                .unwrap(),
            ),
            &g - j.transpose() * (&kp * &e + &kd * (&j * &qdv)),
        ),
        (
            Box::new(
                TaskPd::new(
                    Arc::new(map.clone()),
                    kp.clone(),
                    TaskDamping::Joint(kj.clone()),
                )
                .unwrap(),
            ),
            &g - j.transpose() * (&kp * &e) - &kj * &qdv,
        ),
    ];
    for (law, want) in cases {
        let mut w = [0.0; 4];
        law.wrench(&at, &mut ws, &mut w).unwrap();
        let got = DVector::from_column_slice(&w);
        assert!(
            (&got - &want).norm() < 1e-12 * want.norm(),
            "{}: {got} vs {want}",
            law.label()
        );
    }
    let qdes = [0.0, 0.2, 0.8, 0.5];
    let rq = ReferencePoint {
        q: qdes.to_vec(),
        qd: vec![0.0; 4],
        qdd: vec![0.0; 4],
    };
    let jp = JointPdGravity::new(kp.clone(), kd.clone()).unwrap();
    let mut w = [0.0; 4];
    jp.wrench(
        &LawInput {
            sys: &arm,
            q: &q,
            qd: &qd,
            r: &rq,
        },
        &mut ws,
        &mut w,
    )
    .unwrap();
    let want = &g
        - &kp * (DVector::from_column_slice(&q) - DVector::from_column_slice(&qdes))
        - &kd * &qdv;
    assert!((DVector::from_column_slice(&w) - &want).norm() < 1e-12 * want.norm());
}

/// The registry builds the arm laws from a design's scalar gains and the chain's
/// output map; without an output map the task-space laws refuse by name.
#[test]
fn the_registry_builds_the_arm_laws_for_a_chain_output() {
    let arm = ta81_arm().unwrap();
    let out = ChainOutput::Ta81(Ta81TaskMap::default());
    let gains = PdGains::from_kp_kv(30.0, 15.0);
    let reference = Reference::SetPoint {
        q: vec![0.8, 0.1, 0.9, 1.57],
    };
    for (key, eq) in [
        ("joint-pd-gravity", "[TA81 (22)]"),
        ("task-pd", "[TA81 (32)]"),
        ("task-pd-joint-damping", "[TA81 (38)]"),
        ("exact-linearization", "[K87 (23)]"),
        ("exact-linearization-m-weighted", "[K87 (23)]"),
    ] {
        let kind = LawKind::from_key(key).unwrap();
        let law = kind
            .build_for_output(&arm, &out, &gains, &reference)
            .unwrap();
        assert_eq!(law.equation(), eq);
        assert_eq!(law.nq(), 4);
        if key != "joint-pd-gravity" {
            assert_eq!(law.reference_space(), agon_synth::Space::Task);
            let err = kind.build(&arm, &gains, &reference).unwrap_err();
            assert!(matches!(err, SynthError::MissingOutputMap { .. }), "{err}");
            assert!(err.to_string().contains("output map"), "{err}");
        }
    }
}
