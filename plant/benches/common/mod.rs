//! Benchmark pieces shared by the plant's benches.

use std::hint::black_box;

use agon_plant::{NaturalSystem, SerialChain};
use criterion::measurement::WallTime;
use criterion::BenchmarkGroup;
use nalgebra::{DMatrix, DVector};

/// M + C + g of `arm` at `(q, qd)`: once through `mcg_with` (one workspace, one pass) and
/// once through the three trait methods.
pub fn mcg(grp: &mut BenchmarkGroup<'_, WallTime>, arm: &SerialChain, q: &[f64], qd: &[f64]) {
    let n = arm.nq();
    let mut m = DMatrix::zeros(n, n);
    let mut cm = DMatrix::zeros(n, n);
    let mut g = DVector::zeros(n);
    let mut data = arm.workspace();
    grp.bench_function("M + C + g (mcg_with)", |b| {
        b.iter(|| {
            arm.mcg_with(
                &mut data,
                black_box(q),
                black_box(qd),
                &mut m,
                &mut cm,
                &mut g,
            )
            .unwrap()
        })
    });
    grp.bench_function("M + C + g (trait methods)", |b| {
        b.iter(|| {
            arm.mass_matrix(black_box(q), &mut m).unwrap();
            arm.coriolis_matrix(black_box(q), black_box(qd), &mut cm)
                .unwrap();
            arm.gravity(black_box(q), &mut g).unwrap();
        })
    });
}
