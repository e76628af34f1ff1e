//! States per second of the property evaluations `agon verify` samples: the exact skew
//! check on the [TA81] arm, the mass-matrix check, and the tendon rig's static tension
//! check (bias, fast and Clarabel allocations), one thread, 1024 states per iteration
//! (criterion's `elem/s` is states per second; `agon verify --json` reports the
//! parallel figure as `throughput_states_per_s`).
//!
//! `cargo bench -p agon-verify --bench throughput`

use std::hint::black_box;

use agon_plant::chain::ta81_arm;
use agon_plant::StiffTendonPositioner;
use agon_synth::allocation::{Method, Objective};
use agon_synth::{TorqueBounds, WrenchSet};
use agon_verify::property::{MassMatrix, Property, Skew, StaticAllocation, StaticBound};
use agon_verify::{Block, Sampler};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};

const N: usize = 1024;

/// `N` points of `p`'s domain that lie in it (scrambled Sobol, seed 1).
fn points<P: Property>(p: &P) -> Vec<Vec<f64>> {
    let d = p.domain().dim();
    let (mut u, mut out) = (vec![0.0; d], Vec::with_capacity(N));
    let mut i = 0;
    while out.len() < N {
        let mut x = vec![0.0; d];
        Sampler::Sobol.unit_point(i, 1 << 20, 1, &mut u);
        p.domain().map_unit(&u, &mut x);
        if p.domain().contains(&x) {
            out.push(x);
        }
        i += 1;
    }
    out
}

fn run<P: Property>(c: &mut Criterion, name: &str, p: &P) {
    let xs = points(p);
    let mut ws = p.workspace();
    let mut g = c.benchmark_group("verify_throughput");
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function(name, |b| {
        b.iter(|| {
            let mut worst = f64::INFINITY;
            for x in &xs {
                let e = p.evaluate(black_box(x), &mut ws).expect("evaluate");
                worst = worst.min(e.margin);
            }
            black_box(worst)
        })
    });
    g.finish();
}

fn bench(c: &mut Criterion) {
    let arm = ta81_arm().expect("arm");
    let pi = std::f64::consts::PI;
    let q = Block::new("q", vec![-pi; 4], vec![pi; 4]);
    let qd = Block::new("qd", vec![-1.0; 4], vec![1.0; 4]);
    run(c, "ta81_skew", &Skew::new(&arm, q.clone(), qd));
    run(c, "ta81_mass_matrix", &MassMatrix::new(&arm, q));

    let rig = StiffTendonPositioner::thesis_rig();
    let bounds = TorqueBounds::uniform(4, 0.005, 1.13).expect("bounds");
    let set = WrenchSet::Disk {
        center: [0.0, 0.0],
        radius: 2.0,
    };
    let q = Block::tendon_workspace("q", &rig.geometry, 1e-6);
    for (name, method) in [
        ("rig_tension_bias", Method::Bias { n: 0.055 }),
        ("rig_tension_fast", Method::Fast),
        ("rig_tension_clarabel", Method::Clarabel),
    ] {
        let p = StaticAllocation::new(
            &rig,
            bounds.clone(),
            method,
            Objective::Reference(vec![0.055; 4]),
            set.clone(),
            StaticBound::Tension,
            q.clone(),
        );
        run(c, name, &p);
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
