//! The model zoo (`models/*.urdf`, issue 13) against independent reference values.
//!
//! Reference values: `tests/reference/zoo_reference.json`, computed by Pinocchio (the
//! script `tests/reference/zoo_reference.py` names its version, the states, and the
//! conventions: gravity `(0, 0, -9.8)`, fixed joints merged, fingers locked at 0.02 m).
//! M, C, `C qd`, g and Mdot are compared norm-wise (Frobenius / Euclidean) to a relative
//! 1e-10: both sides are exact algorithms in f64 (agreement observed ~1e-15), so 1e-10
//! leaves rounding room on other platforms while any modelling difference (a wrong
//! inertia rotation, a dropped mass of 15 g, a 1e-4 m offset) is far above it.
//!
//! Each file has a "full" variant (the whole file, side branches folded or locked) and a
//! "chain" variant (the side branches removed: [`SIDE_BRANCHES`]); both are checked for
//! every model, the full file with the reference's tip link and locks.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::{Path, PathBuf};

use agon_plant::chain::{ta81_arm, FramePointMap, UrdfOptions};
use agon_plant::{NaturalSystem, OutputMap, SerialChain};
use nalgebra::{DMatrix, DVector, Vector3};
use serde_json::Value;

/// Relative norm-wise band against Pinocchio (see the module doc).
const REL: f64 = 1e-10;

/// The zoo's side branches, as `zoo_reference.py` `MODELS[..]["side_branches"]` lists
/// them (checked against the JSON): (model, joints, links) removed for the chain variant.
const SIDE_BRANCHES: &[(&str, &[&str], &[&str])] = &[
    (
        "ur5",
        &["base_link-base_fixed_joint", "wrist_3_link-ft_frame"],
        &["base", "ft_frame"],
    ),
    (
        "arm7-gripper",
        &["panda_finger_joint1", "panda_finger_joint2"],
        &["panda_leftfinger", "panda_rightfinger"],
    ),
    ("ta81", &[], &[]),
];

/// Models whose whole file the loader takes: every zoo file (the tree loader folds the
/// UR5's side frames and locks the gripper's fingers).
const FULL_FILE_LOADS: &[&str] = &["ur5", "arm7-gripper", "ta81"];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn reference() -> Value {
    let text = std::fs::read_to_string(root().join("tests/reference/zoo_reference.json"))
        .expect("tests/reference/zoo_reference.json");
    serde_json::from_str(&text).expect("zoo_reference.json parses")
}

fn model_text(key: &str) -> String {
    std::fs::read_to_string(root().join(format!("models/{key}.urdf"))).expect("zoo file")
}

/// `text` without the `<tag name="name" ...>` element (self-closing or with a body).
fn remove_element(text: &str, tag: &str, name: &str) -> String {
    let open = format!("<{tag} name=\"{name}\"");
    let start = text
        .find(&open)
        .unwrap_or_else(|| panic!("no {open} in the file"));
    let head_end = start + text[start..].find('>').expect("tag closes");
    let end = if text[..head_end].ends_with('/') {
        head_end + 1
    } else {
        let close = format!("</{tag}>");
        head_end + text[head_end..].find(&close).expect("element closes") + close.len()
    };
    format!("{}{}", &text[..start], &text[end..])
}

/// The chain variant: `models/{key}.urdf` without its side branches.
fn chain_text(key: &str) -> String {
    let (_, joints, links) = SIDE_BRANCHES
        .iter()
        .find(|(k, _, _)| *k == key)
        .expect("listed model");
    let mut text = model_text(key);
    for j in *joints {
        text = remove_element(&text, "joint", j);
    }
    for l in *links {
        text = remove_element(&text, "link", l);
    }
    text
}

fn matrix(v: &Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = serde_json::from_value(v.clone()).expect("matrix");
    DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

fn vector(v: &Value) -> DVector<f64> {
    let x: Vec<f64> = serde_json::from_value(v.clone()).expect("vector");
    DVector::from_vec(x)
}

fn assert_close(what: &str, got: &DMatrix<f64>, want: &DMatrix<f64>) {
    assert_eq!(got.shape(), want.shape(), "{what}: shape");
    let scale = want.norm();
    assert!(scale > 0.0, "{what}: the reference is zero");
    let err = (got - want).norm() / scale;
    assert!(err <= REL, "{what}: relative error {err:.3e} > {REL:e}");
}

fn col(v: &DVector<f64>) -> DMatrix<f64> {
    DMatrix::from_column_slice(v.len(), 1, v.as_slice())
}

/// Checks `chain` against the reference variant `variant` of model `key`: M, C, C qd,
/// g, Mdot, the last moving link's origin (agon's default output point) and the tip
/// position through `FramePointMap` at the tip's offset from the reference.
fn check_against_reference(key: &str, variant: &str, chain: &SerialChain) {
    let r = reference();
    let v = &r["models"][key]["variants"][variant];
    let n = v["nq"].as_u64().expect("nq") as usize;
    assert_eq!(chain.nq(), n, "{key}/{variant}: nq");
    let names: Vec<&str> = chain.joints().iter().map(|j| j.name.as_str()).collect();
    let want_names: Vec<String> = serde_json::from_value(v["joints"].clone()).unwrap();
    assert_eq!(names, want_names, "{key}/{variant}: joint order");
    let origin = FramePointMap::new(chain, Vector3::zeros()).unwrap();
    let t = vector(&v["tip_in_last_p"]);
    let tip = FramePointMap::new(chain, Vector3::new(t[0], t[1], t[2])).unwrap();
    let states = v["states"].as_array().expect("states");
    assert_eq!(states.len(), 5, "{key}/{variant}: five states");
    let (mut m, mut c, mut md) = (
        DMatrix::zeros(n, n),
        DMatrix::zeros(n, n),
        DMatrix::zeros(n, n),
    );
    let (mut g, mut h) = (DVector::zeros(n), DVector::zeros(3));
    for (i, s) in states.iter().enumerate() {
        let what = |x: &str| format!("{key}/{variant} state {i}: {x}");
        let q: Vec<f64> = serde_json::from_value(s["q"].clone()).unwrap();
        let qd: Vec<f64> = serde_json::from_value(s["qd"].clone()).unwrap();
        chain.mass_matrix(&q, &mut m).unwrap();
        chain.coriolis_matrix(&q, &qd, &mut c).unwrap();
        chain.gravity(&q, &mut g).unwrap();
        chain.mass_matrix_dot(&q, &qd, &mut md).unwrap();
        assert_close(&what("M"), &m, &matrix(&s["M"]));
        assert_close(&what("C"), &c, &matrix(&s["C"]));
        let cqd = &c * DVector::from_column_slice(&qd);
        assert_close(&what("C qd (RNEA)"), &col(&cqd), &col(&vector(&s["Cqd"])));
        assert_close(&what("g"), &col(&g), &col(&vector(&s["g"])));
        assert_close(&what("Mdot"), &md, &matrix(&s["Mdot"]));
        origin.output(&q, &mut h).unwrap();
        assert_close(
            &what("last link origin"),
            &col(&h),
            &col(&vector(&s["last_p"])),
        );
        tip.output(&q, &mut h).unwrap();
        assert_close(&what("tip position"), &col(&h), &col(&vector(&s["tip_p"])));
    }
}

#[test]
fn side_branch_lists_match_the_reference_script() {
    let r = reference();
    for (key, joints, links) in SIDE_BRANCHES {
        let sb = &r["models"][*key]["side_branches"];
        let want_j: Vec<String> = serde_json::from_value(sb["joints"].clone()).unwrap();
        let want_l: Vec<String> = serde_json::from_value(sb["links"].clone()).unwrap();
        assert_eq!(*joints, want_j.as_slice(), "{key}: side-branch joints");
        assert_eq!(*links, want_l.as_slice(), "{key}: side-branch links");
    }
}

#[test]
fn zoo_chain_variants_match_pinocchio() {
    for (key, _, _) in SIDE_BRANCHES {
        let chain = SerialChain::from_urdf_str(&chain_text(key))
            .unwrap_or_else(|e| panic!("{key} (chain variant) loads: {e}"));
        check_against_reference(key, "chain", &chain);
    }
}

#[test]
fn zoo_full_files_match_pinocchio() {
    let r = reference();
    for key in FULL_FILE_LOADS {
        let m = &r["models"][*key];
        let full = &m["variants"]["full"];
        let tip = full["tip"].as_str().unwrap().to_string();
        // The reference's locks (the gripper's fingers at 0.02 m), the leader only: its
        // mimic follows it by its relation (multiplier 1, offset 0 in the file).
        let locked: Vec<(String, f64)> = m["locked"]
            .as_object()
            .unwrap()
            .iter()
            .filter(|(name, _)| name.as_str() != "panda_finger_joint2")
            .map(|(name, v)| (name.clone(), v.as_f64().unwrap()))
            .collect();
        let opts = UrdfOptions {
            tip_link: Some(tip.clone()),
            locked,
        };
        let loaded = SerialChain::from_urdf_str_with(&model_text(key), &opts)
            .unwrap_or_else(|e| panic!("{key} loads: {e}"));
        assert_eq!(loaded.tip_link, tip);
        check_against_reference(key, "full", &loaded.chain);
        // The loader's own output point and tip pose at the tip link equal Pinocchio's
        // tip frame (position and rotation).
        let out = loaded.output_map(Vector3::zeros()).unwrap();
        let mut h = DVector::zeros(3);
        for (i, st) in full["states"].as_array().unwrap().iter().enumerate() {
            let q: Vec<f64> = serde_json::from_value(st["q"].clone()).unwrap();
            let what = |x: &str| format!("{key}/full state {i}: tip frame {tip} {x}");
            out.output(&q, &mut h).unwrap();
            assert_close(&what("position"), &col(&h), &col(&vector(&st["tip_p"])));
            let (r, p) = loaded.tip_pose(&q).unwrap();
            let p = DVector::from_column_slice(p.as_slice());
            assert_close(&what("pose origin"), &col(&p), &col(&vector(&st["tip_p"])));
            let r = DMatrix::from_column_slice(3, 3, r.as_slice());
            assert_close(&what("rotation"), &r, &matrix(&st["tip_R"]));
        }
    }
}

/// Without `--tip` the stock files load too: the UR5's tie of `tool0` and `ft_frame`
/// gives their common link, the Panda-like hand's mimic fingers give the hand's TCP.
#[test]
fn zoo_files_load_with_the_default_tip() {
    for (key, tip) in [
        ("ur5", "wrist_3_link"),
        ("arm7-gripper", "panda_hand_tcp"),
        ("ta81", "tool"),
    ] {
        let m = SerialChain::from_urdf_str_with(&model_text(key), &UrdfOptions::default())
            .unwrap_or_else(|e| panic!("{key} loads: {e}"));
        assert_eq!(m.tip_link, tip, "{key}");
    }
}

#[test]
fn ta81_file_equals_the_preset() {
    // models/ta81.urdf restates plant/src/chain/presets.rs `ta81_arm` ([TA81] Table 1).
    let file = SerialChain::from_urdf_str(&model_text("ta81")).unwrap();
    let preset = ta81_arm().unwrap();
    assert_eq!(file.nq(), 4);
    let n = 4;
    let (mut m1, mut m2) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
    let (mut c1, mut c2) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
    let (mut d1, mut d2) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
    let (mut g1, mut g2) = (DVector::zeros(n), DVector::zeros(n));
    let r = reference();
    for s in r["models"]["ta81"]["variants"]["full"]["states"]
        .as_array()
        .unwrap()
    {
        let q: Vec<f64> = serde_json::from_value(s["q"].clone()).unwrap();
        let qd: Vec<f64> = serde_json::from_value(s["qd"].clone()).unwrap();
        file.mass_matrix(&q, &mut m1).unwrap();
        preset.mass_matrix(&q, &mut m2).unwrap();
        file.coriolis_matrix(&q, &qd, &mut c1).unwrap();
        preset.coriolis_matrix(&q, &qd, &mut c2).unwrap();
        file.mass_matrix_dot(&q, &qd, &mut d1).unwrap();
        preset.mass_matrix_dot(&q, &qd, &mut d2).unwrap();
        file.gravity(&q, &mut g1).unwrap();
        preset.gravity(&q, &mut g2).unwrap();
        for (what, a, b) in [("M", &m1, &m2), ("C", &c1, &c2), ("Mdot", &d1, &d2)] {
            let err = (a - b).norm() / b.norm();
            assert!(err <= 1e-12, "ta81 {what}: file vs preset {err:.3e}");
        }
        let err = (&g1 - &g2).norm() / g2.norm();
        assert!(err <= 1e-12, "ta81 g: file vs preset {err:.3e}");
    }
    for (a, b) in file.links().iter().zip(preset.links()) {
        assert!((a.mass - b.mass).abs() <= 1e-12, "{}: mass", a.name);
    }
}
