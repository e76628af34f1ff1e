//! Per-state cost of M + C + g for the 7-DOF zoo arm (`models/arm7-gripper.urdf`,
//! Panda-like, issue 13).
//!
//! Run: `cargo bench -p agon-plant --bench zoo -- --warm-up-time 1 --measurement-time 3`.
//!
//! The whole file is loaded as a user would (`agon plant eval --model
//! models/arm7-gripper.urdf`): the tree's chain to `panda_hand_tcp`, the fingers locked at
//! 0.02 m and folded into the hand. The state is an arbitrary one inside the file's joint
//! limits (the cost does not depend on it). The Pinocchio counterpart,
//! tests/reference/zoo_pinocchio_timing.py, times the file's main chain (fingers removed):
//! the same 7-joint work per state.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use agon_plant::chain::UrdfOptions;
use agon_plant::{NaturalSystem, SerialChain};
use criterion::{criterion_group, criterion_main, Criterion};

fn arm7_chain() -> SerialChain {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/arm7-gripper.urdf");
    let opts = UrdfOptions {
        tip_link: Some("panda_hand_tcp".into()),
        locked: vec![("panda_finger_joint1".into(), 0.02)],
    };
    SerialChain::from_urdf_file_with(std::path::Path::new(path), &opts)
        .unwrap()
        .chain
}

fn zoo(c: &mut Criterion) {
    let arm = arm7_chain();
    assert_eq!(arm.nq(), 7);
    let q = [0.3, -0.5, 0.8, -1.9, 0.4, 1.6, -0.7];
    let qd = [0.5, -1.2, 0.8, 1.0, -0.6, 0.9, 1.4];
    let mut grp = c.benchmark_group("arm7-gripper");
    common::mcg(&mut grp, &arm, &q, &qd);
    grp.finish();
}

criterion_group!(benches, zoo);
criterion_main!(benches);
