//! The elastic Y6 run (docs/experiments.md Y6): the composite law with the sliding-mode
//! term on the thesis rig with k = 1000 N/m, 3 s of the 0.04 m circle at a 1e-4 s
//! control period (zero-order hold, RK4 with step 5e-5 s), recorded every 1e-3 s
//! ([`ElasticSetup::thesis`]); and the same run with the observer in the loop (Y7).
//!
//! `cargo bench -p agon-verify --bench elastic_y6 -- --warm-up-time 1 --measurement-time 3`

use std::hint::black_box;

use agon_verify::{run_elastic, ElasticRow, ElasticSetup};
use criterion::{criterion_group, criterion_main, Criterion};

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("elastic_closed_loop");
    g.sample_size(10);
    for (name, row) in [
        ("y6_3s_ts1e-4", ElasticRow::Y6),
        ("y7_3s_ts1e-4", ElasticRow::Y7),
    ] {
        let setup = ElasticSetup::thesis(row).expect("setup");
        g.bench_function(name, |b| {
            b.iter(|| {
                let run = run_elastic(black_box(&setup)).expect("run");
                assert!(run.summary.completed);
                black_box(run.summary.radial_error_max)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
