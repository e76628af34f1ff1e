//! The T1 closed loop of [TA81] (docs/experiments.md T1): the 4-DOF arm under task-space
//! PD + gravity [TA81 (32)] with W = diag(30, 30, 30, 5), Q = diag(15, 20, 15, 5), from
//! the absolute angles (0, -0.3, 1.2, 1.57) to y(0) + (0.4, 0.3, 0.2, 0), 3 s, the law
//! sampled every 1e-4 s (ZOH) with RK4 steps of 1e-4 s and output every 1 ms: law,
//! dynamics and recording end to end (`run_arm`).
//!
//! `cargo bench -p agon-verify --bench arm_t1`

use std::hint::black_box;
use std::sync::Arc;

use agon_plant::chain::{ta81_arm, Ta81TaskMap};
use agon_plant::{ChainOutput, OutputMap};
use agon_synth::{TaskDamping, TaskPd};
use agon_verify::{run_arm, ArmOutput, ArmReference, ArmSetup};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{DMatrix, DVector};

fn diag(v: &[f64]) -> DMatrix<f64> {
    DMatrix::from_diagonal(&DVector::from_column_slice(v))
}

fn bench(c: &mut Criterion) {
    let map = Ta81TaskMap::default();
    let q0 = vec![0.0, -0.3, 1.5, 0.37];
    let mut y0 = DVector::zeros(4);
    map.output(&q0, &mut y0).expect("y0");
    let target: Vec<f64> = (0..4).map(|i| y0[i] + [0.4, 0.3, 0.2, 0.0][i]).collect();
    let law = TaskPd::new(
        Arc::new(map.clone()),
        diag(&[30.0, 30.0, 30.0, 5.0]),
        TaskDamping::Task(diag(&[15.0, 20.0, 15.0, 5.0])),
    )
    .expect("law");
    let setup = ArmSetup::new(
        ta81_arm().expect("arm"),
        ArmOutput::Chain(ChainOutput::Ta81(map)),
        Arc::new(law),
        ArmReference::SetPoint { y: target },
        q0,
    );
    assert_eq!(setup.duration, 3.0);
    let mut g = c.benchmark_group("t1_3s");
    g.sample_size(10);
    g.bench_function("task_pd_zoh_1e-4", |b| {
        b.iter(|| {
            let run = run_arm(black_box(&setup)).expect("run");
            assert!(run.summary.end.completed);
            black_box(run.samples.len())
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
