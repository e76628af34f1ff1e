//! Issue 13: URDF trees. Side branches folded into the body they hang from (fixed
//! frames silently, fingers locked with a warning, mimic joints by their relation), the
//! tip chosen by link name, inertias rounded to 5 digits accepted with a warning.
//!
//! References are independent of the loader: the merged inertials are written here from
//! the parallel-axis theorem about the combined centre of mass (Featherstone, *Rigid Body
//! Dynamics Algorithms*, 2008, sec. 2.13), and tip positions by composing the URDF
//! origins and joint rotations by hand.

use agon_plant::chain::{Joint, Link, UrdfOptions};
use agon_plant::{NaturalSystem, OutputMap, PlantError, SerialChain};
use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, Vector3};

/// Deterministic pseudo-random configurations in [-pi, pi) (xorshift64*, fixed seed).
fn states(n: usize, count: usize) -> Vec<Vec<f64>> {
    let mut s: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = || {
        s ^= s >> 12;
        s ^= s << 25;
        s ^= s >> 27;
        let u = (s.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
        (2.0 * u - 1.0) * std::f64::consts::PI
    };
    (0..count)
        .map(|_| (0..n).map(|_| next()).collect())
        .collect()
}

/// `max |a - b| / max(1, max |b|)` of M and of g over the states.
fn same_dynamics(a: &SerialChain, b: &SerialChain, tol: f64) {
    let n = b.nq();
    assert_eq!(a.nq(), n);
    for q in states(n, 20) {
        let (mut ma, mut mb) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
        let (mut ga, mut gb) = (DVector::zeros(n), DVector::zeros(n));
        a.mass_matrix(&q, &mut ma).unwrap();
        b.mass_matrix(&q, &mut mb).unwrap();
        a.gravity(&q, &mut ga).unwrap();
        b.gravity(&q, &mut gb).unwrap();
        let em = (&ma - &mb).amax() / mb.amax().max(1.0);
        let eg = (&ga - &gb).amax() / gb.amax().max(1.0);
        assert!(em <= tol, "M differs by {em:e} at q = {q:?}\n{ma}\n{mb}");
        assert!(eg <= tol, "g differs by {eg:e} at q = {q:?}\n{ga}\n{gb}");
    }
}

const INERTIA: &str = r#"<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.025"/>"#;

/// A 3-joint arm (z, y, y axes); `extra` is spliced into the robot element.
fn arm(extra: &str) -> String {
    format!(
        r#"<robot name="arm">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0 0 0.1"/><mass value="2"/>{INERTIA}</inertial></link>
  <link name="l2"><inertial><origin xyz="0.2 0 0"/><mass value="1.5"/>{INERTIA}</inertial></link>
  <link name="l3"><inertial><origin xyz="0.15 0 0"/><mass value="1"/>{INERTIA}</inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.2"/><axis xyz="0 0 1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.3" rpy="0.1 0 0"/><axis xyz="0 1 0"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0.4 0 0"/><axis xyz="0 1 0"/></joint>
{extra}
</robot>"#
    )
}

#[test]
fn a_massless_fixed_side_frame_is_dropped() {
    let plain = SerialChain::from_urdf_str(&arm("")).unwrap();
    // A massless camera frame beside l3 (a side branch of l2) and one on the base.
    let framed = arm(r#"<link name="camera"/><link name="base_frame"/>
  <joint name="cam" type="fixed"><parent link="l2"/><child link="camera"/><origin xyz="0.1 0.05 0" rpy="0 0.3 0"/></joint>
  <joint name="bf" type="fixed"><parent link="base"/><child link="base_frame"/><origin xyz="1 2 3"/></joint>"#);
    let m = SerialChain::from_urdf_str_with(&framed, &UrdfOptions::default()).unwrap();
    assert_eq!(m.tip_link, "l3", "the leaf with the most moving joints");
    assert!(m.warnings.is_empty(), "{:?}", m.warnings);
    same_dynamics(&m.chain, &plain, 1e-14);
}

/// The arm with a hand fixed on l3 and two prismatic fingers along +-y of the hand.
fn gripper(finger2: &str) -> String {
    arm(&format!(
        r#"<link name="hand"><inertial><origin xyz="0 0 0.03"/><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.0015"/></inertial></link>
  <link name="left"><inertial><origin xyz="0 0.01 0.02"/><mass value="0.1"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.00015"/></inertial></link>
  <link name="right"><inertial><origin xyz="0 -0.01 0.02"/><mass value="0.1"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.00015"/></inertial></link>
  <joint name="hand_joint" type="fixed"><parent link="l3"/><child link="hand"/><origin xyz="0.3 0 0" rpy="0 0 1.5707963267948966"/></joint>
  <joint name="f1" type="prismatic"><parent link="hand"/><child link="left"/><origin xyz="0 0 0.05"/><axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="20" velocity="0.2"/></joint>
  <joint name="f2" type="prismatic"><parent link="hand"/><child link="right"/><origin xyz="0 0 0.05"/><axis xyz="0 -1 0"/><limit lower="0.005" upper="0.04" effort="20" velocity="0.2"/>{finger2}</joint>"#
    ))
}

/// The hand-built chain: l1, l2 as in [`arm`], l3 merged with the hand and the fingers at
/// `(q1, q2)`, written out from the parallel-axis theorem about the merged COM.
fn merged_by_hand(q1: f64, q2: f64) -> SerialChain {
    let i0 = Matrix3::from_diagonal(&Vector3::new(0.01, 0.02, 0.025));
    // Hand frame in l3: translation (0.3, 0, 0), rotation Rz(pi/2) = [[0,-1,0],[1,0,0],[0,0,1]].
    let rh = Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
    let th = Vector3::new(0.3, 0.0, 0.0);
    let in_l3 = |p: Vector3<f64>| th + rh * p;
    // Bodies in l3: (mass, COM, inertia about own COM in l3 axes).
    let hand_i = Matrix3::from_diagonal(&Vector3::new(0.001, 0.002, 0.0015));
    let finger_i = Matrix3::from_diagonal(&Vector3::new(0.0001, 0.0002, 0.00015));
    let bodies = [
        (1.0, Vector3::new(0.15, 0.0, 0.0), i0),
        (
            0.5,
            in_l3(Vector3::new(0.0, 0.0, 0.03)),
            rh * hand_i * rh.transpose(),
        ),
        // left: hand (0, 0, 0.05) + q1 (0, 1, 0), COM (0, 0.01, 0.02) in its frame.
        (
            0.1,
            in_l3(Vector3::new(0.0, q1 + 0.01, 0.07)),
            rh * finger_i * rh.transpose(),
        ),
        // right: hand (0, 0, 0.05) + q2 (0, -1, 0), COM (0, -0.01, 0.02).
        (
            0.1,
            in_l3(Vector3::new(0.0, -q2 - 0.01, 0.07)),
            rh * finger_i * rh.transpose(),
        ),
    ];
    let m: f64 = bodies.iter().map(|b| b.0).sum();
    let c = bodies.iter().map(|b| b.1 * b.0).sum::<Vector3<f64>>() / m;
    let mut i = Matrix3::zeros();
    for (mk, ck, ik) in bodies {
        let d = ck - c;
        i += ik + (Matrix3::identity() * d.dot(&d) - d * d.transpose()) * mk;
    }
    let y = Vector3::new(0.0, 1.0, 0.0);
    let joints = vec![
        Joint::revolute("j1", Vector3::new(0.0, 0.0, 1.0))
            .with_placement(Rotation3::identity(), Vector3::new(0.0, 0.0, 0.2)),
        Joint::revolute("j2", Rotation3::from_euler_angles(0.1, 0.0, 0.0) * y).with_placement(
            Rotation3::from_euler_angles(0.1, 0.0, 0.0),
            Vector3::new(0.0, 0.0, 0.3),
        ),
        Joint::revolute("j3", y).with_placement(Rotation3::identity(), Vector3::new(0.4, 0.0, 0.0)),
    ];
    let links = vec![
        Link::new("l1", 2.0, Vector3::new(0.0, 0.0, 0.1), i0),
        Link::new("l2", 1.5, Vector3::new(0.2, 0.0, 0.0), i0),
        Link::new("l3", m, c, i),
    ];
    SerialChain::new(joints, links).unwrap()
}

#[test]
fn locked_fingers_are_merged_at_their_pose_and_named() {
    let opts = UrdfOptions {
        tip_link: Some("hand".into()),
        locked: vec![("f1".into(), 0.02)],
    };
    let m = SerialChain::from_urdf_str_with(&gripper(""), &opts).unwrap();
    assert_eq!(m.chain.nq(), 3);
    let texts: Vec<String> = m.warnings.iter().map(|w| w.to_string()).collect();
    assert_eq!(texts.len(), 2, "{texts:?}");
    assert!(
        texts[0].contains(
            r#"joint "f1" (prismatic) is not on the path to tip "hand": locked at 0.02 m"#
        ),
        "{texts:?}"
    );
    // f2's limits exclude 0: clamped to its lower limit.
    assert!(
        texts[1].contains(r#"joint "f2" (prismatic)"#) && texts[1].contains("locked at 0.005 m"),
        "{texts:?}"
    );
    assert!(m.warnings.iter().all(|w| w.line.is_some()));
    same_dynamics(&m.chain, &merged_by_hand(0.02, 0.005), 1e-13);
}

#[test]
fn a_mimic_finger_off_the_path_follows_its_locked_leader() {
    let mimic = r#"<mimic joint="f1" multiplier="1" offset="0.001"/>"#;
    let opts = UrdfOptions {
        tip_link: Some("hand".into()),
        locked: vec![("f1".into(), 0.02)],
    };
    let m = SerialChain::from_urdf_str_with(&gripper(mimic), &opts).unwrap();
    let f2 = m
        .warnings
        .iter()
        .find(|w| w.message.contains(r#"joint "f2""#))
        .expect("a warning for f2");
    assert!(f2.message.contains("mimics \"f1\""), "{}", f2.message);
    same_dynamics(&m.chain, &merged_by_hand(0.02, 0.021), 1e-13);
}

#[test]
fn a_mimic_joint_on_the_path_is_refused_at_its_line() {
    let mimic = r#"<mimic joint="f1" multiplier="1"/>"#;
    let opts = UrdfOptions {
        tip_link: Some("right".into()),
        locked: vec![("f1".into(), 0.02)],
    };
    let e = SerialChain::from_urdf_str_with(&gripper(mimic), &opts).unwrap_err();
    let text = e.to_string();
    // The <mimic> element is on line 16 of gripper(): 4 arm links, 3 joints, 3 + 3 lines.
    let line = gripper(mimic)
        .lines()
        .position(|l| l.contains("<mimic"))
        .unwrap()
        + 1;
    assert!(
        text.starts_with(&format!("<URDF text>:{line}: joint \"f2\" <mimic>:")),
        "{text}"
    );
    assert!(
        text.contains("coupled joints on the chain are not supported"),
        "{text}"
    );
    assert!(
        text.contains("--tip") && text.contains("--lock f2=VALUE"),
        "{text}"
    );
    // Locked explicitly, it is not coupled: the chain ends at the right finger, locked.
    let opts = UrdfOptions {
        tip_link: Some("right".into()),
        locked: vec![("f1".into(), 0.02), ("f2".into(), 0.01)],
    };
    let m = SerialChain::from_urdf_str_with(&gripper(mimic), &opts).unwrap();
    assert_eq!(m.chain.nq(), 3);
}

#[test]
fn floating_and_planar_joints_are_refused_naming_joint_and_line() {
    for kind in ["floating", "planar"] {
        let text = arm(&format!(
            "<link name=\"free\"/>\n<joint name=\"loose\" type=\"{kind}\"><parent link=\"l3\"/><child link=\"free\"/></joint>"
        ));
        let line = text.lines().position(|l| l.contains("\"loose\"")).unwrap() + 1;
        let e = SerialChain::from_urdf_str(&text).unwrap_err().to_string();
        assert!(
            e.starts_with(&format!(
                "<URDF text>:{line}: joint \"loose\" attribute 'type':"
            )),
            "{e}"
        );
        assert!(e.contains(kind), "{e}");
    }
}

#[test]
fn several_roots_and_unknown_or_on_path_locks_are_errors() {
    // c and d are each other's parent: no root among them, unreachable from base.
    let cycle = arm(r#"<link name="c"/><link name="d"/>
  <joint name="cd" type="fixed"><parent link="c"/><child link="d"/></joint>
  <joint name="dc" type="fixed"><parent link="d"/><child link="c"/></joint>"#);
    let e = SerialChain::from_urdf_str(&cycle).unwrap_err().to_string();
    assert!(
        e.contains("form a cycle") && e.contains("\"c\", \"d\""),
        "{e}"
    );
    let two_roots = arm(r#"<link name="stray"/>"#);
    let e = SerialChain::from_urdf_str(&two_roots)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("expected one root link") && e.contains("\"stray\""),
        "{e}"
    );
    for (name, needle) in [
        ("nope", "no joint named \"nope\""),
        ("j2", "is on the path"),
    ] {
        let opts = UrdfOptions {
            tip_link: None,
            locked: vec![(name.into(), 0.0)],
        };
        match SerialChain::from_urdf_str_with(&arm(""), &opts) {
            Err(PlantError::InvalidOptions { what, reason }) => {
                assert_eq!(what, "locked");
                assert!(reason.contains(needle), "{reason}");
            }
            other => panic!("expected a lock error, got {other:?}"),
        }
    }
}

/// One revolute link carrying `<inertia>` with the given principal moments.
fn disc(ixx: &str, iyy: &str, izz: &str) -> String {
    format!(
        "<robot name=\"d\">\n<link name=\"base\"/>\n<link name=\"disc\"><inertial><mass value=\"1\"/>\n<inertia ixx=\"{ixx}\" ixy=\"0\" ixz=\"0\" iyy=\"{iyy}\" iyz=\"0\" izz=\"{izz}\"/></inertial></link>\n<joint name=\"j\" type=\"continuous\"><parent link=\"base\"/><child link=\"disc\"/><axis xyz=\"0 0 1\"/></joint>\n</robot>"
    )
}

#[test]
fn a_disc_rounded_to_five_digits_loads_with_a_warning() {
    // A thin disc, I = m r^2 (1/4, 1/4, 1/2) with m r^2 = 1/300, written to 5 digits:
    // 0.00083333 + 0.00083333 = 0.00166666 < 0.00166667 (by 6e-6 relative).
    let m = SerialChain::from_urdf_str_with(
        &disc("0.00083333", "0.00083333", "0.00166667"),
        &UrdfOptions::default(),
    )
    .unwrap();
    assert_eq!(m.warnings.len(), 1, "{:?}", m.warnings);
    let w = &m.warnings[0];
    assert_eq!(w.line, Some(4), "the <inertia> element's line");
    assert!(w.message.contains("triangle inequality"), "{}", w.message);
    // Exact text: no warning.
    let m = SerialChain::from_urdf_str_with(&disc("0.25", "0.25", "0.5"), &UrdfOptions::default())
        .unwrap();
    assert!(m.warnings.is_empty());
}

#[test]
fn a_gross_inertia_violation_is_still_an_error() {
    // izz 2 % above ixx + iyy, 200 times the tolerance 1e-4.
    let e = SerialChain::from_urdf_str(&disc("0.00083333", "0.00083333", "0.0017"))
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("<URDF text>:4:") && e.contains("triangle"),
        "{e}"
    );
    // A negative moment beyond tolerance.
    let e = SerialChain::from_urdf_str(&disc("0.1", "0.1", "-0.001"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("positive definite"), "{e}");
}

/// Two revolute joints, a flange and a tool frame through fixed joints with rotated
/// origins, and a camera leaf beside them.
const TOOL_ARM: &str = r#"<robot name="tool">
  <link name="base"/>
  <link name="a"><inertial><origin xyz="0 0 0.1"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="b"><inertial><origin xyz="0.2 0 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="flange"/><link name="tool"/><link name="camera"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><origin xyz="0 0 0.3"/><axis xyz="0 0 1"/></joint>
  <joint name="j2" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0.4 0 0"/><axis xyz="0 1 0"/></joint>
  <joint name="fl" type="fixed"><parent link="b"/><child link="flange"/><origin xyz="0.2 0 0.05" rpy="0 0 1.5707963267948966"/></joint>
  <joint name="tl" type="fixed"><parent link="flange"/><child link="tool"/><origin xyz="0 0.1 0"/></joint>
  <joint name="cm" type="fixed"><parent link="a"/><child link="camera"/><origin xyz="0 0.1 0.2"/></joint>
</robot>"#;

/// World position of point `r` (in b's frame): `(0, 0, 0.3) + Rz(q1) ((0.4, 0, 0) + Ry(q2) r)`.
fn by_hand(q: &[f64], r: Vector3<f64>) -> Vector3<f64> {
    let (c1, s1, c2, s2) = (q[0].cos(), q[0].sin(), q[1].cos(), q[1].sin());
    let rz = Matrix3::new(c1, -s1, 0.0, s1, c1, 0.0, 0.0, 0.0, 1.0);
    let ry = Matrix3::new(c2, 0.0, s2, 0.0, 1.0, 0.0, -s2, 0.0, c2);
    Vector3::new(0.0, 0.0, 0.3) + rz * (Vector3::new(0.4, 0.0, 0.0) + ry * r)
}

#[test]
fn the_tip_link_chooses_the_output_point() {
    // In b's frame: flange at (0.2, 0, 0.05); tool = flange + Rz(pi/2) (0, 0.1, 0)
    // = (0.2 - 0.1, 0, 0.05).
    for (tip, r) in [
        (None, Vector3::new(0.1, 0.0, 0.05)),
        (Some("tool"), Vector3::new(0.1, 0.0, 0.05)),
        (Some("flange"), Vector3::new(0.2, 0.0, 0.05)),
        (Some("b"), Vector3::zeros()),
    ] {
        let opts = UrdfOptions {
            tip_link: tip.map(str::to_string),
            locked: Vec::new(),
        };
        let m = SerialChain::from_urdf_str_with(TOOL_ARM, &opts).unwrap();
        assert_eq!(m.tip_link, tip.unwrap_or("tool"));
        assert!(
            (m.tip_translation - r).amax() < 1e-15,
            "{tip:?}: {}",
            m.tip_translation
        );
        let out = m.output_map(Vector3::zeros()).unwrap();
        for q in states(2, 10) {
            let mut y = DVector::zeros(3);
            out.output(&q, &mut y).unwrap();
            let want = by_hand(&q, r);
            assert!(
                (Vector3::new(y[0], y[1], y[2]) - want).amax() < 1e-14,
                "{tip:?} at {q:?}"
            );
        }
    }
    // A tip on the first body: the chain ends at j1 (the camera hangs from a).
    let opts = UrdfOptions {
        tip_link: Some("camera".into()),
        locked: Vec::new(),
    };
    let m = SerialChain::from_urdf_str_with(TOOL_ARM, &opts).unwrap();
    assert_eq!(m.chain.nq(), 1);
    assert!((m.tip_translation - Vector3::new(0.0, 0.1, 0.2)).amax() < 1e-15);
}

/// A UR-like end: two fixed frames (`tool0` and `ft_frame`, as the stock UR description
/// has) on the last moving link tie as leaves on the same moving joints, so the default
/// tip is their deepest common link, the last link itself; a `--tip` still picks either.
#[test]
fn leaves_that_differ_by_fixed_frames_default_to_their_common_link() {
    let ur = arm(r#"<link name="tool0"/><link name="ft_frame"/>
  <joint name="t0" type="fixed"><parent link="l3"/><child link="tool0"/><origin xyz="0 0.08 0"/></joint>
  <joint name="ft" type="fixed"><parent link="l3"/><child link="ft_frame"/><origin xyz="0 0.09 0.01"/></joint>"#);
    let m = SerialChain::from_urdf_str_with(&ur, &UrdfOptions::default()).unwrap();
    assert_eq!(m.tip_link, "l3");
    assert!(m.tip_translation.amax() < 1e-15, "{}", m.tip_translation);
    assert!(m.warnings.is_empty(), "{:?}", m.warnings);
    let opts = UrdfOptions {
        tip_link: Some("ft_frame".into()),
        locked: Vec::new(),
    };
    let m = SerialChain::from_urdf_str_with(&ur, &opts).unwrap();
    assert!((m.tip_translation - Vector3::new(0.0, 0.09, 0.01)).amax() < 1e-15);
}

/// A gripper whose second finger mimics the first (as franka_description's does): the
/// leading finger's path would couple its follower, so the default tip is the hand, and
/// both fingers are locked with a warning each.
#[test]
fn the_default_tip_avoids_a_mimic_leader() {
    let g = gripper(r#"<mimic joint="f1"/>"#);
    let m = SerialChain::from_urdf_str_with(&g, &UrdfOptions::default()).unwrap();
    assert_eq!(m.tip_link, "hand");
    assert_eq!(m.chain.nq(), 3);
    assert_eq!(m.warnings.len(), 2, "{:?}", m.warnings);
}
