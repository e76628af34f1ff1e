//! Design files: the shipped thesis rig, and errors that name file, key and line.

use std::path::Path;

use agon_design::Design;
use agon_plant::ChainOutput;
use agon_plant::PlantModel;
use agon_synth::LawKind;
use agon_verify::IntegratorKind;

fn parse(text: &str) -> Result<Design, agon_design::DesignError> {
    Design::from_toml_str(text, "test.toml", Path::new("."))
}

// Line 1 is empty: [plant] is line 2, kind 3, passage_points 4, mass 5, pulley_radius 6.
const MINIMAL: &str = r#"
[plant]
kind = "tendon-stiff"
passage_points = [[-0.08, 0.0], [0.0, -0.08], [0.08, 0.0], [0.0, 0.08]]
mass = 0.01
pulley_radius = 0.01
rotor_inertia = 1e-6
"#;

#[test]
fn shipped_thesis_rig_is_the_built_in_default() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../designs/thesis-rig.toml");
    let file = Design::from_file(&path).unwrap();
    let built_in = Design::thesis_rig().unwrap();
    assert_eq!(file.setup.plant, built_in.setup.plant);
    assert_eq!(file.setup.controller, built_in.setup.controller);
    // [Y97] 5.1 and docs/experiments.md Y1: wn = 125.6, zeta = 0.707 -> kp = 15775.36, kv = 177.6.
    assert!((file.setup.controller.gains.kp - 15775.36).abs() < 1e-9);
    assert!((file.setup.controller.gains.kv - 177.5984).abs() < 1e-9);
    assert_eq!(file.setup.controller.law.key(), "computed-torque");
    assert_eq!(
        Some(file.setup.controller.law),
        LawKind::from_key("computed-torque")
    );
    let PlantModel::TendonStiff(p) = &file.setup.plant else {
        panic!("stiff rig expected")
    };
    assert_eq!(p.params.mass, 0.01);
    assert_eq!(p.n_tendons(), 4);
    assert_eq!(
        file.setup.simulation.integrator,
        IntegratorKind::Rk4 { step: 1e-4 }
    );
}

#[test]
fn minimal_file_gets_documented_defaults() {
    let d = parse(MINIMAL).unwrap();
    assert_eq!(
        d.setup.q0,
        vec![0.04, 0.0],
        "start defaults to the reference at t = 0"
    );
    assert_eq!(d.setup.motor, agon_plant::DcMotor::clifton_jdth_2250());
}

fn err(text: &str) -> agon_design::DesignError {
    parse(text).expect_err("must be rejected")
}

#[test]
fn unknown_key_names_its_line() {
    let e = err(&MINIMAL.replace("mass = 0.01", "mass = 0.01\nmas = 0.02"));
    assert_eq!(e.line(), Some(6), "{e}");
    assert!(e.to_string().contains("unknown field `mas`"), "{e}");
    assert!(e.to_string().starts_with("test.toml:6:"), "{e}");
}

#[test]
fn wrong_type_names_key_and_line() {
    let e = err(&MINIMAL.replace("mass = 0.01", "mass = \"heavy\""));
    assert_eq!(e.line(), Some(5), "{e}");
    assert_eq!(e.key(), "plant.mass");
}

#[test]
fn non_physical_values_name_key_line_and_expectation() {
    let cases = [
        ("mass = 0.01", "mass = -0.01", "plant.mass", 5, "> 0"),
        (
            "pulley_radius = 0.01",
            "pulley_radius = 0.0",
            "plant.pulley_radius",
            6,
            "> 0",
        ),
        (
            "rotor_inertia = 1e-6",
            "rotor_inertia = nan",
            "plant.rotor_inertia",
            7,
            "finite",
        ),
        (
            "passage_points = [[-0.08, 0.0], [0.0, -0.08], [0.08, 0.0], [0.0, 0.08]]",
            "passage_points = [[0.0, 0.0], [0.1, 0.1], [0.2, 0.2]]",
            "plant.passage_points",
            4,
            "collinear",
        ),
        (
            "passage_points = [[-0.08, 0.0], [0.0, -0.08], [0.08, 0.0], [0.0, 0.08]]",
            "passage_points = [[-0.08, 0.0], [0.08, 0.0]]",
            "plant.passage_points",
            4,
            "at least 3",
        ),
    ];
    for (from, to, key, line, expect) in cases {
        let e = err(&MINIMAL.replace(from, to));
        assert_eq!(e.key(), key, "{e}");
        assert_eq!(e.line(), Some(line), "{e}");
        assert!(e.message().contains(expect), "{e}");
    }
}

#[test]
fn initial_state_outside_the_workspace_is_rejected() {
    let e = err(&format!("{MINIMAL}\n[initial]\nq = [0.07, 0.03]\n"));
    assert_eq!(e.key(), "initial.q");
    assert!(e.message().contains("outside the workspace"), "{e}");
    let e = err(&format!("{MINIMAL}\n[initial]\nq = [0.0]\n"));
    assert!(e.message().contains("expected 2 numbers"), "{e}");
}

#[test]
fn controller_and_simulation_errors_name_their_keys() {
    let e = err(&format!("{MINIMAL}\n[controller]\nwn = 100.0\n"));
    assert_eq!(e.key(), "controller.wn");
    let e = err(&format!("{MINIMAL}\n[controller]\nlaw = \"magic\"\n"));
    assert_eq!(e.key(), "controller.law");
    let e = err(&format!("{MINIMAL}\n[controller]\ntorque_min = -1.0\n"));
    assert!(e.message().contains("only pull"), "{e}");
    let e = err(&format!(
        "{MINIMAL}\n[simulation]\nstep = 3e-4\noutput_step = 1e-3\n"
    ));
    assert_eq!(e.key(), "simulation.step");
    let e = err(&format!("{MINIMAL}\n[trajectory]\nradius = -0.04\n"));
    assert_eq!(e.key(), "trajectory.radius");
}

#[test]
fn stiff_only_and_elastic_only_keys_are_checked() {
    let e = err(&MINIMAL.replace("mass = 0.01", "mass = 0.01\ntendon_stiffness = 1000.0"));
    assert_eq!(e.key(), "plant.tendon_stiffness");
    // An elastic rig needs a balancing pretension at the start.
    let elastic = MINIMAL.replace("tendon-stiff", "tendon-elastic")
        + "tendon_stiffness = 1000.0\npretension = [5.0, 5.0, 6.0, 5.0]\n";
    let e = err(&elastic);
    assert_eq!(e.key(), "plant.pretension");
    assert!(e.message().contains("do not balance"), "{e}");
    let ok = MINIMAL.replace("tendon-stiff", "tendon-elastic")
        + "tendon_stiffness = 1000.0\npretension = [5.0, 5.0, 5.0, 5.0]\n[initial]\nq = [0.0, 0.0]\n";
    let d = parse(&ok).unwrap();
    let PlantModel::TendonElastic(p) = &d.setup.plant else {
        panic!("elastic rig expected")
    };
    // At rest at the origin each tendon is a = 0.08 m long; e = f / k = 5 mm (docs/models.md 2.2).
    for l0 in p.free_lengths() {
        assert!((l0 - 0.075).abs() < 1e-15);
    }
}

#[test]
fn chain_plants_from_presets_urdf_and_explicit_links() {
    let d = parse("[plant]\npreset = \"ta81-arm\"\n").unwrap();
    let PlantModel::Chain {
        output: ChainOutput::Ta81(_),
        ..
    } = &d.setup.plant
    else {
        panic!()
    };
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../plant/tests/data");
    let d = Design::from_toml_str("[plant]\nurdf = \"ta81_arm.urdf\"\n", "arm.toml", &dir).unwrap();
    assert_eq!(d.setup.plant.system().nq(), 4);
    // A one-link pendulum given explicitly: M = m l^2 + I about the joint.
    let text = r#"
[plant]
kind = "chain"
gravity = [0.0, -9.8, 0.0]
tip = [1.0, 0.0, 0.0]
[[plant.links]]
joint = "revolute"
axis = [0.0, 0.0, 1.0]
mass = 2.0
com = [0.5, 0.0, 0.0]
inertia = [0.0, 0.1, 0.1, 0.0, 0.0, 0.0]
"#;
    let d = parse(text).unwrap();
    let t = d.setup.plant.system().eval(&[0.3], &[0.0]).unwrap();
    // m lc^2 + Izz = 2 * 0.25 + 0.1 = 0.6 (parallel-axis theorem).
    assert!((t.m[(0, 0)] - 0.6).abs() < 1e-12, "{}", t.m);
    let e = err(&text.replace(
        "inertia = [0.0, 0.1, 0.1, 0.0, 0.0, 0.0]",
        "inertia = [0.0, 0.1, 0.3, 0.0, 0.0, 0.0]",
    ));
    // Issue 7: the entry and field, not just `plant.links`.
    assert_eq!(e.key(), "plant.links[0].inertia");
    assert!(e.message().contains("triangle"), "{e}");
    let e = err("[plant]\npreset = \"ta81-arm\"\nmass = 1.0\n");
    assert_eq!(e.key(), "plant.mass");
    let e = err("[plant]\npreset = \"no-such\"\n");
    assert_eq!(e.key(), "plant.preset");
}

// ------------------------------------------------------------------ issue 7

/// Issue 7: the third number of a passage point was dropped silently.
#[test]
fn a_passage_point_of_three_numbers_is_refused_at_its_line() {
    let e = err(&MINIMAL.replace("[[-0.08, 0.0],", "[[-0.08, 0.0, 7.0],"));
    assert_eq!(e.key(), "plant.passage_points[0]");
    assert_eq!(e.line(), Some(4));
    assert!(e.message().contains("expected 2 numbers, got 3"), "{e}");
}

/// Issue 7: errors in the second `[[plant.links]]` were placed at `[plant]`.
#[test]
fn the_second_link_is_named_and_placed() {
    let text = "[plant]\nkind = \"chain\"\n\n[[plant.links]]\njoint = \"revolute\"\naxis = [0.0, 0.0, 1.0]\nmass = 1.0\ncom = [0.5, 0.0, 0.0]\ninertia = [0.001, 0.1, 0.1, 0.0, 0.0, 0.0]\n\n[[plant.links]]\njoint = \"revolute\"\naxis = [0.0, 0.0, 1.0]\nmass = -1.0\n";
    let e = err(text);
    assert_eq!(e.key(), "plant.links[1].mass");
    assert_eq!(e.line(), Some(14));
}

/// Issue 7: `step = 1e-9` ran for hours; the work is estimated up front.
#[test]
fn a_simulation_past_the_step_limit_is_refused() {
    let e = err(&format!(
        "{MINIMAL}[simulation]\nduration = 0.1\nstep = 1e-9\n"
    ));
    assert_eq!(e.key(), "simulation.step");
    assert_eq!(e.line(), Some(10));
    assert!(
        e.message().contains("1.0e8 steps; at most 1.0e6 allowed"),
        "{e}"
    );
    // 1e6 steps exactly is allowed: duration 100 s at 1e-4 s.
    assert!(parse(&format!(
        "{MINIMAL}[simulation]\nduration = 100.0\nstep = 1e-4\n"
    ))
    .is_ok());
}

/// Issue 7: keys of another variant were accepted and ignored.
#[test]
fn keys_of_another_variant_are_refused() {
    let e = err(&format!(
        "{MINIMAL}[simulation]\nmethod = \"rk4\"\nrtol = 1e-6\n"
    ));
    assert_eq!((e.key(), e.line()), ("simulation.rtol", Some(10)));
    let e = err(&format!(
        "{MINIMAL}[trajectory]\nkind = \"set-point\"\ntarget = [0.0, 0.0]\nradius = 0.01\n"
    ));
    assert_eq!((e.key(), e.line()), ("trajectory.radius", Some(11)));
    let e = err(&format!(
        "{MINIMAL}[workspace]\nwrench = \"disk\"\nradius = 1.0\n"
    ));
    assert_eq!(e.key(), "workspace.center");
    let e = err(&format!("{MINIMAL}[controller]\ntorque_max = inf\n"));
    assert_eq!((e.key(), e.line()), ("controller.torque_max", Some(9)));
}

/// Issue 7: `preset = "thesis-rig-elastic"` alone failed on a pretension the user
/// never wrote. The preset's pretension is the bias allocation [Y97 (3.6)] of zero
/// wrench at q0, which balances by construction: W(q0) f = 0.
#[test]
fn the_elastic_preset_balances_on_its_own() {
    let d = parse("[plant]\npreset = \"thesis-rig-elastic\"\n").unwrap();
    let PlantModel::TendonElastic(p) = &d.setup.plant else {
        panic!("elastic rig expected")
    };
    assert_eq!(d.setup.q0, vec![0.04, 0.0]);
    let w = p.geometry.structure_matrix(&d.setup.q0).unwrap();
    // Tensions at rest at q0: k e_i with e_i = l_i(q0) - l_i0 (theta = 0).
    let l = p.geometry.lengths(&d.setup.q0).unwrap();
    let f: Vec<f64> = l
        .iter()
        .zip(p.free_lengths())
        .map(|(li, l0)| p.stiffness * (li - l0))
        .collect();
    assert!(f.iter().all(|&fi| fi > 0.0), "{f:?}");
    let net = &w * nalgebra::DVector::from_vec(f.clone());
    assert!(net.norm() < 1e-9 * f.iter().sum::<f64>(), "net force {net}");
    // A pretension the user writes is still checked, and blamed on its key.
    let e = err("[plant]\npreset = \"thesis-rig-elastic\"\npretension = [5.0, 1.0, 5.0, 5.0]\n");
    assert_eq!((e.key(), e.line()), ("plant.pretension", Some(3)));
}

/// Issue 7: a diverging run was reported as bad input ("value NaN is not finite");
/// it is an outcome that says when and where.
#[test]
fn a_diverging_run_is_an_outcome_with_time_and_state() {
    let text = agon_tests::cli::short_rig().replace("qd = [0.0, 0.0]", "qd = [1e6, 0]");
    let d = parse(&text).unwrap();
    let run = agon_verify::run_closed_loop(&d.setup).unwrap();
    assert!(!run.end.completed);
    assert!(
        run.end.reason.starts_with("diverged at t = 0.0000 s"),
        "{}",
        run.end.reason
    );
    assert!(
        run.end.reason.contains("qd = (1.0000e6, 0.0000e0) m/s"),
        "{}",
        run.end.reason
    );
}
