//! The Y1 closed loop ([Y97] 5.2) over 3 s (the thesis rig tracking the 4 cm
//! circle with computed torque, 1e-4 s RK4 steps, 1e-3 s output), once with the
//! Clarabel allocation and once with the exact 4-tendon method: the per-sample path
//! end to end (law, allocation, dynamics, recording). Issue 8 asks for it before and
//! after the reshaping.
//!
//! `cargo bench -p agon-tests --bench closed_loop` (before issue 8 it lived in
//! `agon-synth`, with the same group and function names).

use std::hint::black_box;
use std::path::Path;

use agon_design::Design;
use agon_verify::run_closed_loop;
use criterion::{criterion_group, criterion_main, Criterion};

/// The shipped default design with `duration = 3` and the given allocation.
fn y1_design(allocation: &str) -> Design {
    let text = include_str!("../../designs/thesis-rig.toml")
        .replace("duration = 1.26", "duration = 3.0")
        .replace(
            "allocation = \"clarabel\"",
            &format!("allocation = \"{allocation}\""),
        );
    assert!(
        text.contains("duration = 3.0"),
        "the shipped design changed"
    );
    Design::from_toml_str(&text, "thesis-rig.toml", Path::new(".")).expect("design")
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("y1_3s");
    g.sample_size(10);
    for allocation in ["clarabel", "fast"] {
        let design = y1_design(allocation);
        g.bench_function(allocation, |b| {
            b.iter(|| {
                let run = run_closed_loop(black_box(&design.setup)).expect("run");
                assert!(run.end.completed);
                black_box(run.samples.len())
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
