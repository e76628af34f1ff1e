//! `care` on random dense systems, n = 100 (m = 25) and n = 200 (m = 50), single-threaded.

use agon_synth::riccati::{care, CareOptions, RiccatiStatus};
use criterion::{criterion_group, criterion_main, Criterion};
use faer::Mat;

/// Uniform [-1, 1) entries from a fixed 64-bit LCG (no rand dependency, same data every run).
fn random(rows: usize, cols: usize, seed: &mut u64) -> Mat<f64> {
    Mat::from_fn(rows, cols, |_, _| {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    })
}

fn bench_care(c: &mut Criterion) {
    let mut group = c.benchmark_group("care");
    group.sample_size(10);
    for &(n, m) in &[(100usize, 25usize), (200, 50)] {
        let mut seed = 42;
        let a = random(n, n, &mut seed);
        let b = random(n, m, &mut seed);
        let q = Mat::<f64>::identity(n, n);
        let r = Mat::<f64>::identity(m, m);
        let opts = CareOptions::default();
        let sol = care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), &opts).ok();
        if let Some(s) = &sol {
            assert_eq!(s.status, RiccatiStatus::Ok);
            eprintln!(
                "care n={n} m={m}: residual {:e}, sign iterations {}, Newton steps {}",
                s.residual, s.iterations, s.refinement_steps
            );
        }
        group.bench_function(format!("n{n}_m{m}"), |bch| {
            bch.iter(|| care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), &opts))
        });
    }
    group.finish();
}

criterion_group!(benches, bench_care);
criterion_main!(benches);
