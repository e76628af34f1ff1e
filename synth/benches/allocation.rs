//! Per-solve time of the allocation paths on 10,000 random instances of the
//! thesis rig (q with workspace margin > 5 mm, moderate w, T in [0.01, 1] N m).
//!
//! `cargo bench -p agon-synth --bench allocation -- --warm-up-time 1 --measurement-time 5`

use std::hint::black_box;

use agon_plant::TendonGeometry;
use agon_synth::allocation::{Allocation, Allocator, Method};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use nalgebra::DMatrix;

const N: usize = 10_000;

/// SplitMix64, so the instances are the same on every run (seed 0x5EED).
struct Rng(u64);
impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn instances() -> Vec<(DMatrix<f64>, [f64; 2])> {
    let g = TendonGeometry::square(0.08).expect("thesis rig");
    let mut rng = Rng(0x5EED);
    let mut out = Vec::with_capacity(N);
    while out.len() < N {
        let q = [rng.uniform(-0.08, 0.08), rng.uniform(-0.08, 0.08)];
        if g.workspace_margin(&q).expect("q") <= 0.005 {
            continue;
        }
        let w = [rng.uniform(-2e-3, 2e-3), rng.uniform(-2e-3, 2e-3)];
        out.push((g.structure_matrix(&q).expect("W"), w));
    }
    out
}

fn bench(c: &mut Criterion) {
    let inst = instances();
    let mut al = Allocator::uniform(4, 0.01, 0.01, 1.0).expect("allocator");
    let mut out = Allocation::empty();
    let mut group = c.benchmark_group("allocation_10k");
    group.throughput(Throughput::Elements(N as u64));
    group.sample_size(10);
    for (name, method) in [("clarabel", Method::Clarabel), ("fast", Method::Fast)] {
        group.bench_function(name, |b| {
            b.iter(|| {
                for (wm, w) in &inst {
                    al.allocate_into(method, wm, w, &mut out).expect("solve");
                    black_box(&out);
                }
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
