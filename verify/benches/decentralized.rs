//! The 3 s decentralized run of docs/experiments.md Y8 (the thesis rig, the 3 cm
//! circle at 5 rad/s from (0.01, 0.01) m, kv = 177.6, kp = 15775.36, N = 0.05, the
//! observer k = (100, 3100, -3)), the correction sampled and held every 1e-4 s, the
//! plant and the observers integrated by RK4 with a step of 1e-4 s, output every 1 ms.
//!
//! `cargo bench -p agon-verify --bench decentralized`

use std::hint::black_box;

use agon_synth::{DecentralizedDesign, VelocityFilter, VelocitySource};
use agon_verify::{run_decentralized, DecentralizedSetup};
use criterion::{criterion_group, criterion_main, Criterion};

fn setup(kp: f64, kv: f64, velocity: VelocitySource) -> DecentralizedSetup {
    let design = DecentralizedDesign {
        kp,
        kv,
        bias_torque: 0.05,
        observer: [100.0, 3100.0, -3.0],
        velocity,
    };
    DecentralizedSetup::thesis_circle(0.03, [0.01, 0.01], design).expect("Y8 setup")
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("decentralized_run");
    g.sample_size(10);
    let y8 = setup(15775.36, 177.6, VelocitySource::Measured);
    g.bench_function("y8_3s_zoh_1e-4", |b| {
        b.iter(|| black_box(run_decentralized(black_box(&y8)).expect("run")))
    });
    let filter = VelocityFilter::unit_gain(1000.0).expect("filter");
    let y10 = setup(50.0, 15.0, VelocitySource::Filter(filter));
    g.bench_function("y10_3s_zoh_1e-4_filter", |b| {
        b.iter(|| black_box(run_decentralized(black_box(&y10)).expect("run")))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
