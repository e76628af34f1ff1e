//! Per-state cost of the serial-chain dynamics of the [TA81] arm.
//!
//! Run: `cargo bench -p agon-plant --bench dynamics -- --warm-up-time 1 --measurement-time 3`.

#![allow(clippy::unwrap_used)]

mod common;

use std::hint::black_box;

use agon_plant::chain::ta81_arm;
use agon_plant::{ElasticTendonPositioner, NaturalSystem, StiffTendonPositioner, Terms};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{DMatrix, DVector};

fn dynamics(c: &mut Criterion) {
    let arm = ta81_arm().unwrap();
    let q = [0.3, -0.7, 1.1, 0.4];
    let qd = [0.5, -1.2, 0.8, 2.0];
    let qdd = [1.0, 0.5, -0.3, 0.2];
    let mut m = DMatrix::zeros(4, 4);
    let mut cm = DMatrix::zeros(4, 4);
    let mut md = DMatrix::zeros(4, 4);
    let mut g = DVector::zeros(4);
    let mut tau = DVector::zeros(4);
    let mut data = arm.workspace();
    let mut terms = Terms::new(4);

    let mut grp = c.benchmark_group("ta81");
    grp.bench_function("M (CRBA)", |b| {
        b.iter(|| arm.mass_matrix(black_box(&q), &mut m).unwrap())
    });
    grp.bench_function("C (AD Christoffel)", |b| {
        b.iter(|| {
            arm.coriolis_matrix(black_box(&q), black_box(&qd), &mut cm)
                .unwrap()
        })
    });
    grp.bench_function("g", |b| {
        b.iter(|| arm.gravity(black_box(&q), &mut g).unwrap())
    });
    grp.bench_function("Mdot (AD)", |b| {
        b.iter(|| {
            arm.mass_matrix_dot(black_box(&q), black_box(&qd), &mut md)
                .unwrap()
        })
    });
    common::mcg(&mut grp, &arm, &q, &qd);
    grp.bench_function("M + C + g + Mdot (terms_with)", |b| {
        b.iter(|| {
            arm.terms_with(&mut data, black_box(&q), black_box(&qd), &mut terms)
                .unwrap()
        })
    });
    grp.bench_function("inverse dynamics (RNEA)", |b| {
        b.iter(|| {
            arm.inverse_dynamics(black_box(&q), black_box(&qd), black_box(&qdd), &mut tau)
                .unwrap()
        })
    });
    grp.finish();

    // The thesis rig [Y97] 5.1 at an off-centre state inside |x| + |y| < 0.08.
    let rig = StiffTendonPositioner::thesis_rig();
    let (q2, qd2) = ([0.02, -0.015], [0.1, 0.2]);
    let mut m2 = DMatrix::zeros(2, 2);
    let mut c2 = DMatrix::zeros(2, 2);
    let mut md2 = DMatrix::zeros(2, 2);
    let mut g2 = DVector::zeros(2);
    let mut grp = c.benchmark_group("tendon-stiff");
    grp.bench_function("M", |b| {
        b.iter(|| rig.mass_matrix(black_box(&q2), &mut m2).unwrap())
    });
    grp.bench_function("C", |b| {
        b.iter(|| {
            rig.coriolis_matrix(black_box(&q2), black_box(&qd2), &mut c2)
                .unwrap()
        })
    });
    grp.bench_function("g", |b| {
        b.iter(|| rig.gravity(black_box(&q2), &mut g2).unwrap())
    });
    grp.bench_function("Mdot", |b| {
        b.iter(|| {
            rig.mass_matrix_dot(black_box(&q2), black_box(&qd2), &mut md2)
                .unwrap()
        })
    });
    grp.bench_function("M + C + g", |b| {
        b.iter(|| {
            rig.mass_matrix(black_box(&q2), &mut m2).unwrap();
            rig.coriolis_matrix(black_box(&q2), black_box(&qd2), &mut c2)
                .unwrap();
            rig.gravity(black_box(&q2), &mut g2).unwrap();
        })
    });
    grp.finish();

    let el = ElasticTendonPositioner::thesis_rig();
    let q6 = [0.02, -0.015, 0.1, -0.2, 0.05, 0.0];
    let qd6 = [0.1, 0.2, 3.0, -1.0, 2.0, 0.5];
    let mut terms6 = Terms::new(6);
    let mut acc6 = DVector::zeros(6);
    let mut grp = c.benchmark_group("tendon-elastic");
    grp.bench_function("M + C + g + Mdot", |b| {
        b.iter(|| {
            el.terms(black_box(&q6), black_box(&qd6), &mut terms6)
                .unwrap()
        })
    });
    grp.bench_function("forward dynamics", |b| {
        b.iter(|| {
            el.forward_dynamics(
                black_box(&q6),
                black_box(&qd6),
                black_box(&[0.05; 6]),
                &mut acc6,
            )
            .unwrap()
        })
    });
    grp.finish();
}

criterion_group!(benches, dynamics);
criterion_main!(benches);
