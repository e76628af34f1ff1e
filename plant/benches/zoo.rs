//! Per-state cost of M + C + g for the 7-DOF zoo arm (`models/arm7-gripper.urdf`,
//! Panda-like, issue 13).
//!
//! Run: `cargo bench -p agon-plant --bench zoo -- --warm-up-time 1 --measurement-time 3`.
//!
//! Until the loader takes kinematic trees, the bench loads the file's main chain: the
//! two finger joints and links removed (they are a side branch on the hand; 2 x 15 g,
//! locking them into the hand does not change the per-state work of a 7-joint chain).
//! The state is an arbitrary one inside the file's joint limits (the cost does not
//! depend on it).

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::hint::black_box;

use agon_plant::{NaturalSystem, SerialChain};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{DMatrix, DVector};

/// `text` without the `<tag name="name" ...>` element (self-closing or with a body).
fn remove_element(text: &str, tag: &str, name: &str) -> String {
    let open = format!("<{tag} name=\"{name}\"");
    let start = text.find(&open).expect("element present");
    let head_end = start + text[start..].find('>').expect("tag closes");
    let end = if text[..head_end].ends_with('/') {
        head_end + 1
    } else {
        let close = format!("</{tag}>");
        head_end + text[head_end..].find(&close).expect("element closes") + close.len()
    };
    format!("{}{}", &text[..start], &text[end..])
}

fn arm7_chain() -> SerialChain {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/arm7-gripper.urdf");
    let mut text = std::fs::read_to_string(path).unwrap();
    for j in ["panda_finger_joint1", "panda_finger_joint2"] {
        text = remove_element(&text, "joint", j);
    }
    for l in ["panda_leftfinger", "panda_rightfinger"] {
        text = remove_element(&text, "link", l);
    }
    SerialChain::from_urdf_str(&text).unwrap()
}

fn zoo(c: &mut Criterion) {
    let arm = arm7_chain();
    let n = arm.nq();
    assert_eq!(n, 7);
    let q = [0.3, -0.5, 0.8, -1.9, 0.4, 1.6, -0.7];
    let qd = [0.5, -1.2, 0.8, 1.0, -0.6, 0.9, 1.4];
    let mut m = DMatrix::zeros(n, n);
    let mut cm = DMatrix::zeros(n, n);
    let mut g = DVector::zeros(n);
    let mut data = arm.workspace();

    let mut grp = c.benchmark_group("arm7-gripper");
    grp.bench_function("M + C + g (mcg_with)", |b| {
        b.iter(|| {
            arm.mcg_with(
                &mut data,
                black_box(&q),
                black_box(&qd),
                &mut m,
                &mut cm,
                &mut g,
            )
            .unwrap()
        })
    });
    grp.bench_function("M + C + g (trait methods)", |b| {
        b.iter(|| {
            arm.mass_matrix(black_box(&q), &mut m).unwrap();
            arm.coriolis_matrix(black_box(&q), black_box(&qd), &mut cm)
                .unwrap();
            arm.gravity(black_box(&q), &mut g).unwrap();
        })
    });
    grp.finish();
}

criterion_group!(benches, zoo);
criterion_main!(benches);
