//! `--certify`: correct models proved over boxes, a broken one refuted with a
//! re-checked counterexample, closed-form thresholds proved on one side and refuted on
//! the other, agreement with the wrench-feasible map, and certificates re-checked
//! (and rejected when tampered with).

mod common;
use common::lambda_min_2link;

use agon_plant::chain::{planar_2link, ta81_arm};
use agon_plant::{NaturalSystem, StiffTendonPositioner, TendonGeometry};
use agon_synth::{wrench_feasible_map, TorqueBounds, WrenchSet};
use agon_verify::certify::{
    certify, certify_spec, check_certificate, Certificate, CertifyOptions, ChainSpec, ForceSet,
    IntervalMass, MassCertify, ModelSpec, PropertySpec, RigSpec,
};
use agon_verify::interval::Interval;
use agon_verify::Status;
use nalgebra::DMatrix;
use std::f64::consts::PI;

fn opts(max_boxes: usize) -> CertifyOptions {
    CertifyOptions { max_boxes }
}

fn rig_spec(g: &TendonGeometry) -> RigSpec {
    let p = agon_plant::TendonParams::thesis();
    RigSpec {
        passage_points: g.passage_points().iter().map(|v| [v[0], v[1]]).collect(),
        mass: p.mass,
        pulley_radius: p.pulley_radius,
        rotor_inertia: p.rotor_inertia,
    }
}

fn thesis_rig() -> RigSpec {
    rig_spec(&TendonGeometry::square(0.08).unwrap())
}

fn mass(ratio: f64, floor: f64) -> PropertySpec {
    PropertySpec::MassMatrix { ratio, floor }
}

/// Every entry of the plant's `M` at `q` lies in the interval enclosure `enc`
/// (row-major), up to 1e-12 of M's largest entry (the plant's own rounding).
fn assert_encloses(enc: &[Interval], m: &nalgebra::DMatrix<f64>, q: &[f64]) {
    let n = m.nrows();
    let tol = 1e-12 * m.amax();
    for i in 0..n {
        for j in 0..n {
            let e = enc[i * n + j];
            assert!(
                e.lo - tol <= m[(i, j)] && m[(i, j)] <= e.hi + tol,
                "{q:?} ({i},{j}): {e:?} vs {}",
                m[(i, j)]
            );
        }
    }
}

#[test]
fn the_chain_enclosure_contains_the_plants_mass_matrix() {
    // At points (degenerate boxes) the enclosure holds the plant's own M(q) (CRBA),
    // to its rounding; on a small box it holds M at points inside.
    for chain in [planar_2link().unwrap(), ta81_arm().unwrap()] {
        let spec = ChainSpec::from_chain(&chain);
        let n = spec.nq();
        let mut m = DMatrix::zeros(n, n);
        let mut enc = vec![Interval::point(0.0); n * n];
        for k in 0..50 {
            let q: Vec<f64> = (0..n)
                .map(|i| ((k * 7 + i * 13) as f64 * 0.37).sin() * 3.0)
                .collect();
            chain.mass_matrix(&q, &mut m).unwrap();
            let qi: Vec<Interval> = q
                .iter()
                .map(|&x| Interval::new(x - 1e-3, x + 1e-3))
                .collect();
            spec.mass_matrix(&qi, &mut enc);
            assert_encloses(&enc, &m, &q);
            for e in &enc {
                assert!(e.width() < 0.05 * m.amax(), "{e:?}");
            }
            // A wider box (the mean-value form matters there): points inside lie in it.
            let qi: Vec<Interval> = q.iter().map(|&x| Interval::new(x - 0.3, x + 0.3)).collect();
            spec.mass_matrix(&qi, &mut enc);
            for t in 0..20 {
                let x: Vec<f64> = q
                    .iter()
                    .enumerate()
                    .map(|(i, &c)| c + 0.3 * ((t * 5 + i * 3) as f64 * 0.71).sin())
                    .collect();
                chain.mass_matrix(&x, &mut m).unwrap();
                assert_encloses(&enc, &m, &x);
            }
        }
    }
}

#[test]
fn the_correct_arms_and_the_rigs_mass_matrices_are_proved() {
    let two = ModelSpec::Chain(ChainSpec::from_chain(&planar_2link().unwrap()));
    let run = certify_spec(
        &two,
        &mass(1e-9, 0.0),
        &[-PI, -PI],
        &[PI, PI],
        &opts(50_000),
    )
    .unwrap();
    let r = &run.report;
    assert_eq!(r.status, Status::Proved, "{r:#?}");
    // The certified lower bound is below the true minimum over the box (the closed
    // form at q2 = 0) and close to it.
    let lmin = r.bounds["lambda_min_lower"].as_f64().unwrap();
    assert!(lmin <= lambda_min_2link(0.0) && lmin > 0.0, "{lmin}");
    assert!(r.details["assumptions"].as_array().unwrap().len() >= 3);

    let ta81 = ModelSpec::Chain(ChainSpec::from_chain(&ta81_arm().unwrap()));
    let (lo, hi) = (vec![-0.5; 4], vec![0.5; 4]);
    let run = certify_spec(&ta81, &mass(1e-9, 0.0), &lo, &hi, &opts(50_000)).unwrap();
    assert_eq!(run.report.status, Status::Proved, "{:#?}", run.report);

    let rig = ModelSpec::TendonRig(thesis_rig());
    let run = certify_spec(
        &rig,
        &mass(1e-3, 0.0),
        &[-0.07, -0.07],
        &[0.07, 0.07],
        &opts(50_000),
    )
    .unwrap();
    assert_eq!(run.report.status, Status::Proved, "{:#?}", run.report);
    // The certified lower bound lies below every sampled lambda_min and within a
    // factor 4 of them (lambda_min >= m r^2 = 1e-6: J b b^T is semidefinite).
    let lmin = run.report.bounds["lambda_min_lower"].as_f64().unwrap();
    let plant = StiffTendonPositioner::thesis_rig();
    let mut m = DMatrix::zeros(2, 2);
    let mut sampled = f64::INFINITY;
    for i in 0..=20 {
        for j in 0..=20 {
            let q = [-0.07 + 0.007 * i as f64, -0.07 + 0.007 * j as f64];
            if plant.mass_matrix(&q, &mut m).is_err() {
                continue; // outside the workspace, where the plant refuses
            }
            sampled = sampled.min(m.symmetric_eigenvalues().min());
        }
    }
    assert!(lmin <= sampled && lmin > 0.0, "{lmin} vs {sampled}");
    // A floor below m r^2 = 1e-6 is proved; one above the sampled minimum refuted.
    let floor = |f: f64| {
        certify_spec(
            &rig,
            &mass(0.0, f),
            &[-0.07, -0.07],
            &[0.07, 0.07],
            &opts(50_000),
        )
        .unwrap()
        .report
        .status
    };
    assert_eq!(floor(0.9e-6), Status::Proved);
    assert_eq!(floor(sampled * 1.01), Status::Fails);
}

/// The 2-link arm with `M - 0.1 q1^2 I` (tests/properties.rs `Break::IndefiniteM`).
#[derive(Debug)]
struct IndefiniteM(ChainSpec);

impl IntervalMass for IndefiniteM {
    fn nq(&self) -> usize {
        2
    }
    fn mass_enclosure(&self, q: &[Interval], m: &mut [Interval]) {
        self.0.mass_matrix(q, m);
        let d = q[0].sqr() * 0.1;
        m[0] = m[0] - d;
        m[3] = m[3] - d;
    }
}

#[test]
fn the_broken_mass_matrix_is_refuted_with_a_rechecked_counterexample() {
    let broken = IndefiniteM(ChainSpec::from_chain(&planar_2link().unwrap()));
    let p = MassCertify::new(&broken, 1e-9, 0.0);
    let o = certify(&p, &[-PI, -PI], &[PI, PI], &opts(50_000));
    assert_eq!(o.status, Status::Fails);
    let (x, m) = o.counterexample.unwrap();
    assert!(m.hi < 0.0);
    // There lambda_min(M) - 0.1 q1^2 < 0 in closed form.
    assert!(lambda_min_2link(x[1]) - 0.1 * x[0] * x[0] < 0.0, "{x:?}");
    // The correct arm on the same box is proved.
    let good = ChainSpec::from_chain(&planar_2link().unwrap());
    let o = certify(
        &MassCertify::new(&good, 1e-9, 0.0),
        &[-PI, -PI],
        &[PI, PI],
        &opts(50_000),
    );
    assert_eq!(o.status, Status::Proved);
}

#[test]
fn the_arms_lambda_min_threshold_is_proved_above_and_refuted_below() {
    // lambda_min(M(q2)) grows on [0, 2] (closed form), so on q2 in [theta, 1.5] it is
    // at least mu = lambda_min(theta*) iff theta >= theta*; theta* = 1.
    let spec = ModelSpec::Chain(ChainSpec::from_chain(&planar_2link().unwrap()));
    let mu = lambda_min_2link(1.0);
    let delta = 1e-3;
    let run = |theta: f64| {
        certify_spec(
            &spec,
            &mass(0.0, mu),
            &[0.3, theta],
            &[0.3, 1.5],
            &opts(100_000),
        )
        .unwrap()
        .report
    };
    let above = run(1.0 + delta);
    assert_eq!(above.status, Status::Proved, "{above:#?}");
    let below = run(1.0 - delta);
    assert_eq!(below.status, Status::Fails, "{below:#?}");
    let q = below.counterexample.unwrap().point["q"].as_array().unwrap()[1]
        .as_f64()
        .unwrap();
    assert!(q < 1.0 && lambda_min_2link(q) < mu, "{q}");
}

fn feasibility(t: [f64; 2], n: usize, forces: ForceSet) -> PropertySpec {
    PropertySpec::Feasibility {
        name: "tension-positivity".into(),
        t_min: vec![t[0]; n],
        t_max: vec![t[1]; n],
        forces,
    }
}

#[test]
fn the_square_centre_disk_is_proved_below_and_refuted_above_its_closed_form() {
    // Four cables to the corners of a square, the workpiece at (a tiny box around)
    // the centre, tensions in [f_min, f_max]: a disk of radius rho is feasible iff
    // rho <= f_max - f_min (tests/properties.rs gives the argument).
    let a = 0.08;
    let g = TendonGeometry::new(&[[-a, -a], [a, -a], [a, a], [-a, a]]).unwrap();
    let rig = ModelSpec::TendonRig(rig_spec(&g));
    let r = 0.01;
    let (f_min, f_max) = (0.5, 5.0);
    let edge = (f_max - f_min) * std::f64::consts::SQRT_2;
    let _ = edge;
    // Corner cables at 45 degrees: the zonotope is a square rotated by 45 degrees whose
    // inradius is (f_max - f_min) (each facet normal sees two generators at 45 deg:
    // 2 (f_max - f_min) / 2 * sqrt(2) * cos 45 = f_max - f_min).
    let verdict = |rho: f64| {
        let spec = feasibility(
            [r * f_min, r * f_max],
            4,
            ForceSet::Disk {
                center: [0.0, 0.0],
                radius: rho,
            },
        );
        certify_spec(&rig, &spec, &[-1e-9, -1e-9], &[1e-9, 1e-9], &opts(10_000))
            .unwrap()
            .report
    };
    let d = f_max - f_min;
    assert_eq!(verdict(d - 1e-3).status, Status::Proved);
    let bad = verdict(d + 1e-3);
    assert_eq!(bad.status, Status::Fails, "{bad:#?}");
    assert!(bad.counterexample.unwrap().rechecked);
}

#[test]
fn tension_positivity_agrees_with_the_wrench_feasible_map() {
    // The thesis rig, tensions in [1, 20] N, a disk of 8 N: on small boxes about grid
    // points, proved where the map is feasible with room and refuted where it is not.
    let g = TendonGeometry::square(0.08).unwrap();
    let plant = StiffTendonPositioner::new(g.clone(), agon_plant::TendonParams::thesis()).unwrap();
    let r = plant.params.pulley_radius;
    let bounds = TorqueBounds::uniform(4, 0.01, 0.2).unwrap();
    let set = WrenchSet::Disk {
        center: [0.0, 0.0],
        radius: 8.0,
    };
    let map = wrench_feasible_map(&g, r, &bounds, &set, 21, 21).unwrap();
    let rig = ModelSpec::TendonRig(rig_spec(&g));
    let spec = feasibility([0.01, 0.2], 4, ForceSet::from(&set));
    let (mut proved, mut refuted) = (0, 0);
    for (iy, y) in map.y.iter().enumerate() {
        for (ix, x) in map.x.iter().enumerate() {
            let m = map.margin[[iy, ix]];
            if m.is_nan() || m.abs() < 0.5 {
                continue; // outside, or too close to the boundary for a 1 mm box
            }
            let h = 5e-4;
            let run =
                certify_spec(&rig, &spec, &[x - h, y - h], &[x + h, y + h], &opts(20_000)).unwrap();
            let want = if map.feasible[[iy, ix]] {
                Status::Proved
            } else {
                Status::Fails
            };
            assert_eq!(run.report.status, want, "({x}, {y}) margin {m}");
            match want {
                Status::Proved => proved += 1,
                _ => refuted += 1,
            }
        }
    }
    assert!(
        proved >= 10 && refuted >= 10,
        "{proved} proved, {refuted} refuted"
    );
    // The whole inner square |x|, |y| <= 1 cm is proved in one run.
    let run = certify_spec(&rig, &spec, &[-0.01, -0.01], &[0.01, 0.01], &opts(50_000)).unwrap();
    assert_eq!(run.report.status, Status::Proved, "{:#?}", run.report);
}

#[test]
fn the_bias_torques_at_the_centre_match_their_closed_form() {
    // Thesis rig at the centre: B^+ = W^T / (2 r), so T_i = N + (r / 2) b_i . F and
    // over a disk of radius rho min T_i = N - r rho / 2: T_i >= 0 iff rho <= 2 N / r.
    let rig = ModelSpec::TendonRig(thesis_rig());
    let n = 0.055;
    let verdict = |rho: f64| {
        let spec = PropertySpec::BiasTorques {
            t_min: vec![0.0; 4],
            t_max: vec![1.0; 4],
            bias: n,
            forces: ForceSet::Disk {
                center: [0.0, 0.0],
                radius: rho,
            },
        };
        certify_spec(&rig, &spec, &[-1e-9, -1e-9], &[1e-9, 1e-9], &opts(10_000))
            .unwrap()
            .report
    };
    let edge = 2.0 * n / 0.01;
    assert_eq!(verdict(edge - 1e-3).status, Status::Proved);
    assert_eq!(verdict(edge + 1e-3).status, Status::Fails);
}

fn certificate() -> Certificate {
    let two = ModelSpec::Chain(ChainSpec::from_chain(&planar_2link().unwrap()));
    let run = certify_spec(
        &two,
        &mass(1e-9, 0.0),
        &[-1.0, -PI],
        &[1.0, PI],
        &opts(20_000),
    )
    .unwrap();
    assert_eq!(run.report.status, Status::Proved);
    run.certificate
}

#[test]
fn a_written_certificate_checks_and_a_tampered_one_does_not() {
    let cert = certificate();
    assert!(cert.leaves.len() > 1);
    let text = serde_json::to_string(&cert).unwrap();
    let back: Certificate = serde_json::from_str(&text).unwrap();
    assert_eq!(back, cert);
    let ok = check_certificate(&back).unwrap();
    assert!(ok.holds, "{:?}", ok.problems);
    assert_eq!(ok.leaves_checked, cert.leaves.len());

    // A leaf's margin bound raised above what its enclosure gives.
    let mut t = cert.clone();
    t.leaves[0].margin_lower = t.leaves[0].margin_lower.map(|m| m + 1.0);
    assert!(!check_certificate(&t).unwrap().holds);
    // A leaf box shrunk: a gap in the cover.
    let mut t = cert.clone();
    let k = &mut t.leaves[1];
    k.hi[1] = k.lo[1] + 0.5 * (k.hi[1] - k.lo[1]);
    let c = check_certificate(&t).unwrap();
    assert!(
        !c.holds && c.problems.iter().any(|p| p.contains("cover")),
        "{:?}",
        c.problems
    );
    // A leaf dropped.
    let mut t = cert.clone();
    t.leaves.pop();
    assert!(!check_certificate(&t).unwrap().holds);
    // A model changed under the leaves (a heavier link moves M; the bounds no longer
    // follow): the margins recorded exceed the recomputed ones somewhere or a leaf
    // no longer closes.
    let mut t = cert.clone();
    if let ModelSpec::Chain(c) = &mut t.model {
        c.joints[1].inertia[2][2] = -10.0;
    }
    assert!(!check_certificate(&t).unwrap().holds);
    // A malformed one is an error, not a verdict.
    let mut t = cert;
    t.region_lo.push(0.0);
    assert!(check_certificate(&t).is_err());
}
