//! Bad-input cases: design files (`[plant]` ... `[workspace]`), URDF models, and the
//! run outcomes of a design (a diverging simulation is exit 1, not bad input).
//!
//! Every text is `S` = [`short_rig`] (the thesis rig with `duration = 0.1`) with one
//! string replaced; the line numbers below are those of `designs/thesis-rig.toml`
//! (`[plant]` is line 9, `passage_points` 12, `mass` 13, ..., `grid` 60).

use agon_tests::cli::{short_rig, Case};

/// `S` with `from` replaced by `to` (exactly one occurrence, or the table is wrong).
fn s_with(from: &str, to: &str) -> String {
    let s = short_rig();
    assert_eq!(s.matches(from).count(), 1, "{from:?} must occur once in S");
    s.replace(from, to)
}

/// `agon report` on a design that must be refused (exit 2, no report folder).
fn report(name: &'static str, from: &str, to: &str) -> Case {
    Case::new(name, "report --design {dir}/d.toml --out {dir}/r", 2)
        .file("d.toml", s_with(from, to))
        .leaves_no("r")
}

/// `agon workspace` on a design that must be refused (exit 2, no map folder).
fn workspace(name: &'static str, from: &str, to: &str) -> Case {
    Case::new(name, "workspace --design {dir}/d.toml --out {dir}/w", 2)
        .file("d.toml", s_with(from, to))
        .leaves_no("w")
}

/// `agon plant eval` of a design file's plant.
fn eval(name: &'static str, text: &str, code: i32) -> Case {
    Case::new(name, "plant eval --model {dir}/d.toml --q 0,0", code).file("d.toml", text)
}

/// A two-link chain written as `[[plant.links]]`; lines: `[plant]` 1, the first
/// link's header 5 (mass 8), the second's header 12 (mass 16, inertia 18).
const CHAIN: &str = "[plant]
kind = \"chain\"
gravity = [0.0, 0.0, -9.8]

[[plant.links]]
joint = \"revolute\"
axis = [0.0, 0.0, 1.0]
mass = 1.0
com = [0.5, 0.0, 0.0]
inertia = [0.001, 0.1, 0.1, 0.0, 0.0, 0.0]

[[plant.links]]
joint = \"revolute\"
axis = [0.0, 0.0, 1.0]
origin = [1.0, 0.0, 0.0]
mass = 1.0
com = [0.5, 0.0, 0.0]
inertia = [0.001, 0.1, 0.1, 0.0, 0.0, 0.0]
";

fn chain_with(from: &str, to: &str) -> String {
    let i = CHAIN.rfind(from).expect("text of the second link");
    format!("{}{to}{}", &CHAIN[..i], &CHAIN[i + from.len()..])
}

/// A one-joint URDF arm; `<limit>` is on line 5, `<inertia>` on line 3.
const URDF: &str = "<robot name=\"arm\">
  <link name=\"base\"/>
  <link name=\"a\"><inertial><origin xyz=\"0.5 0 0\"/><mass value=\"1\"/><inertia ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"/></inertial></link>
  <joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"a\"/><axis xyz=\"0 0 1\"/>
    <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>
</robot>
";

/// A tree: j1, j2 to `b`, a fixed `tool` on `b` and a prismatic finger `f1` on `b`;
/// lines: `j1` 6, `j2` 7, `f1` 9.
const TREE: &str = "<robot name=\"tree\">
  <link name=\"base\"/>
  <link name=\"a\"><inertial><origin xyz=\"0.5 0 0\"/><mass value=\"1\"/><inertia ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"/></inertial></link>
  <link name=\"b\"><inertial><origin xyz=\"0.5 0 0\"/><mass value=\"1\"/><inertia ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"/></inertial></link>
  <link name=\"tool\"/><link name=\"finger\"><inertial><mass value=\"0.1\"/><inertia ixx=\"0.0001\" ixy=\"0\" ixz=\"0\" iyy=\"0.0001\" iyz=\"0\" izz=\"0.0001\"/></inertial></link>
  <joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"a\"/><axis xyz=\"0 0 1\"/></joint>
  <joint name=\"j2\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><origin xyz=\"1 0 0\"/><axis xyz=\"0 0 1\"/></joint>
  <joint name=\"tl\" type=\"fixed\"><parent link=\"b\"/><child link=\"tool\"/><origin xyz=\"1 0 0\"/></joint>
  <joint name=\"f1\" type=\"prismatic\"><parent link=\"b\"/><child link=\"finger\"/><axis xyz=\"0 1 0\"/><limit lower=\"0\" upper=\"0.04\" effort=\"1\" velocity=\"1\"/></joint>
</robot>
";

/// [`TREE`] with a second finger `f2` beside `f1`: two leaves with 3 moving joints each.
fn two_fingers() -> String {
    TREE.replace(
        "</robot>",
        "  <link name=\"finger2\"/>\n  <joint name=\"f2\" type=\"prismatic\"><parent link=\"b\"/><child link=\"finger2\"/><axis xyz=\"0 -1 0\"/><limit lower=\"0\" upper=\"0.04\" effort=\"1\" velocity=\"1\"/></joint>\n</robot>",
    )
}

const LIMIT: &str = "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>";

/// The table.
pub fn cases() -> Vec<Case> {
    let pp = "passage_points = [[-0.08, 0.0], [0.0, -0.08], [0.08, 0.0], [0.0, 0.08]]";
    let box_wrench = "wrench = \"box\"\nfx = [-5.0, 5.0]   # N\nfy = [-5.0, 5.0]   # N\n";
    let circle = "kind = \"circle\"\ncenter = [0.0, 0.0]\n";
    vec![
        // ---- [plant]: passage points
        report("pp-three-numbers", "[-0.08, 0.0],", "[-0.08, 0.0, 7.0],")
            .says("d.toml:12:")
            .says("plant.passage_points[0]")
            .says("expected 2 numbers, got 3"),
        workspace("pp-one-number", "[0.0, -0.08],", "[0.0],")
            .says("d.toml:12:")
            .says("plant.passage_points[1]"),
        workspace("pp-two-points", pp, "passage_points = [[-0.08, 0.0], [0.08, 0.0]]")
            .says("d.toml:12:")
            .says("plant.passage_points"),
        workspace(
            "pp-half-plane",
            pp,
            "passage_points = [[0.0, 0.0], [0.1, 0.1], [0.2, 0.2]]",
        )
        .says("d.toml:12:")
        .says("plant.passage_points"),
        report(
            "pp-do-not-enclose-the-start",
            pp,
            "passage_points = [[-0.08, 0.0], [0.0, -0.08], [0.02, 0.0], [0.0, 0.08]]",
        )
        .says("d.toml:45:")
        .says("initial.q"),
        workspace("pp-not-numbers", "[0.0, 0.08]]", "[0.0, \"up\"]]")
            .says("d.toml:12:")
            .says("plant.passage_points[3]"),
        Case::new("pp-unclosed-array", "report --design {dir}/d.toml --out {dir}/r", 2)
            .file("d.toml", s_with("[0.0, 0.08]]", "[0.0, 0.08]"))
            .says("d.toml:12:")
            .says("plant.passage_points")
            .says("not closed")
            .leaves_no("r"),
        // ---- [plant]: parameters
        report("plant-mass-negative", "mass = 0.01 ", "mass = -0.01 ")
            .says("d.toml:13:")
            .says("plant.mass"),
        report("plant-mass-inf", "mass = 0.01 ", "mass = inf ")
            .says("d.toml:13:")
            .says("plant.mass"),
        workspace("plant-mass-nan", "mass = 0.01 ", "mass = nan ")
            .says("d.toml:13:")
            .says("plant.mass"),
        workspace("plant-mass-string", "mass = 0.01 ", "mass = \"heavy\" ")
            .says("d.toml:13:")
            .says("plant.mass"),
        report("plant-pulley-zero", "pulley_radius = 0.01", "pulley_radius = 0.0")
            .says("d.toml:14:")
            .says("plant.pulley_radius"),
        workspace("plant-rotor-negative", "rotor_inertia = 1e-6", "rotor_inertia = -1e-6")
            .says("d.toml:15:")
            .says("plant.rotor_inertia"),
        report("plant-friction-negative", "coulomb_friction = 0.0", "coulomb_friction = -0.2")
            .says("d.toml:16:")
            .says("plant.coulomb_friction"),
        workspace("plant-friction-inf", "coulomb_friction = 0.0", "coulomb_friction = inf")
            .says("d.toml:16:")
            .says("plant.coulomb_friction"),
        workspace(
            "plant-unknown-key",
            "mass = 0.01 ",
            "colour = \"red\"\nmass = 0.01 ",
        )
        .says("d.toml:13:")
        .says("colour"),
        report("plant-pretension-on-stiff", "mass = 0.01 ", "pretension = [5.0, 5.0, 5.0, 5.0]\nmass = 0.01 ")
            .says("d.toml:13:")
            .says("plant.pretension"),
        workspace("plant-gravity-on-tendons", "mass = 0.01 ", "gravity = [0.0, 0.0, -9.8]\nmass = 0.01 ")
            .says("d.toml:13:")
            .says("plant.gravity"),
        report("plant-unknown-kind", "kind = \"tendon-stiff\"", "kind = \"tendon-soft\"")
            .says("d.toml:10:")
            .says("plant.kind"),
        // ---- [motor]
        report("motor-resistance-zero", "resistance = 1.2", "resistance = 0.0")
            .says("d.toml:20:")
            .says("motor.resistance"),
        workspace("motor-kt-negative", "torque_constant = 0.0565", "torque_constant = -0.0565")
            .says("d.toml:21:")
            .says("motor.torque_constant"),
        report("motor-voltage-inf", "voltage_limit = 24.0", "voltage_limit = inf")
            .says("d.toml:23:")
            .says("motor.voltage_limit"),
        // ---- [controller]
        report("ctrl-law-unknown", "law = \"computed-torque\"", "law = \"lqr\"")
            .says("d.toml:26:")
            .says("controller.law"),
        report("ctrl-wn-negative", "wn = 125.6", "wn = -10.0")
            .says("d.toml:27:")
            .says("controller.wn"),
        workspace("ctrl-wn-inf", "wn = 125.6", "wn = inf")
            .says("d.toml:27:")
            .says("controller.wn"),
        report("ctrl-zeta-zero", "zeta = 0.707", "zeta = 0.0")
            .says("d.toml:28:")
            .says("controller.zeta"),
        report("ctrl-wn-without-zeta", "zeta = 0.707\n", "")
            .says("d.toml:27:")
            .says("controller.wn")
            .says("both wn and zeta"),
        report("ctrl-allocation-unknown", "allocation = \"clarabel\"", "allocation = \"magic\"")
            .says("d.toml:29:")
            .says("controller.allocation"),
        report("ctrl-torque-ref-with-bias", "allocation = \"clarabel\"", "allocation = \"bias\"")
            .says("d.toml:30:")
            .says("controller.torque_ref"),
        report("ctrl-torque-ref-nan", "torque_ref = 0.055", "torque_ref = nan")
            .says("d.toml:30:")
            .says("controller.torque_ref"),
        report("ctrl-torque-min-negative", "torque_min = 0.005", "torque_min = -0.005")
            .says("d.toml:31:")
            .says("controller.torque_min"),
        report("ctrl-torque-max-inf", "torque_max = 1.13", "torque_max = inf")
            .says("d.toml:32:")
            .says("controller.torque_max")
            .says("finite"),
        Case::new("ctrl-torque-max-inf-allocate", "allocate --design {dir}/d.toml --q 0,0 --force 0,0", 2)
            .file("d.toml", s_with("torque_max = 1.13", "torque_max = inf"))
            .says("d.toml:32:")
            .says("controller.torque_max"),
        report("ctrl-torque-max-below-min", "torque_max = 1.13", "torque_max = 0.001")
            .says("d.toml:32:")
            .says("controller.torque_max"),
        report("ctrl-bias-negative", "bias_torque = 0.055", "bias_torque = -0.055")
            .says("d.toml:33:")
            .says("controller.bias_torque"),
        // ---- [trajectory]
        report("traj-kind-unknown", "kind = \"circle\"", "kind = \"square\"")
            .says("d.toml:36:")
            .says("trajectory.kind"),
        report("traj-center-three-numbers", "center = [0.0, 0.0]\nradius", "center = [0.0, 0.0, 1.0]\nradius")
            .says("d.toml:37:")
            .says("trajectory.center"),
        report("traj-radius-zero", "radius = 0.04", "radius = 0.0")
            .says("d.toml:38:")
            .says("trajectory.radius"),
        report("traj-omega-inf", "omega = 5.0", "omega = inf")
            .says("d.toml:39:")
            .says("trajectory.omega"),
        report("traj-radius-on-set-point", circle, "kind = \"set-point\"\ntarget = [0.0, 0.0]\n")
            .says("d.toml:38:")
            .says("trajectory.radius")
            .says("does not apply"),
        report("traj-target-on-circle", "phase = 0.0\n", "phase = 0.0\ntarget = [0.0, 0.0]\n")
            .says("d.toml:41:")
            .says("trajectory.target"),
        report(
            "traj-set-point-without-target",
            "kind = \"circle\"\ncenter = [0.0, 0.0]\nradius = 0.04   # m\nomega = 5.0     # rad/s\nphase = 0.0\n",
            "kind = \"set-point\"\n",
        )
        .says("trajectory.target")
        .says("missing"),
        // ---- [initial]
        report("init-q-three-numbers", "q = [0.04, 0.0]", "q = [0.04, 0.0, 0.0]")
            .says("d.toml:45:")
            .says("initial.q")
            .says("expected 2 numbers"),
        report("init-q-outside", "q = [0.04, 0.0]", "q = [0.09, 0.0]")
            .says("d.toml:45:")
            .says("initial.q")
            .says("outside"),
        report("init-qd-nan", "qd = [0.0, 0.0]", "qd = [nan, 0.0]")
            .says("d.toml:46:")
            .says("initial.qd"),
        report("init-qd-one-number", "qd = [0.0, 0.0]", "qd = [0.0]")
            .says("d.toml:46:")
            .says("initial.qd"),
        // ---- [simulation]
        report("sim-duration-zero", "duration = 0.1 ", "duration = 0.0 ")
            .says("d.toml:49:")
            .says("simulation.duration"),
        report("sim-duration-negative", "duration = 0.1 ", "duration = -1.0 ")
            .says("d.toml:49:")
            .says("simulation.duration"),
        report("sim-method-unknown", "method = \"rk4\"", "method = \"euler\"")
            .says("d.toml:50:")
            .says("simulation.method"),
        report("sim-step-too-small", "step = 1e-4 ", "step = 1e-9 ")
            .says("d.toml:51:")
            .says("simulation.step")
            .says("1.0e8 steps; at most 1.0e6 allowed"),
        report("sim-output-step-not-multiple", "output_step = 1e-3", "output_step = 2.5e-4")
            .says("d.toml:51:")
            .says("simulation.step")
            .says("divides output_step"),
        report("sim-output-step-above-duration", "output_step = 1e-3", "output_step = 1.0")
            .says("d.toml:52:")
            .says("simulation.output_step"),
        report("sim-too-many-samples", "step = 1e-4           # s\noutput_step = 1e-3", "step = 1e-8\noutput_step = 1e-8")
            .says("d.toml:52:")
            .says("simulation.output_step")
            .says("at most 1.0e6 allowed"),
        report("sim-rtol-with-rk4", "output_step = 1e-3    # s\n", "output_step = 1e-3    # s\nrtol = 1e-6\n")
            .says("d.toml:53:")
            .says("simulation.rtol")
            .says("does not apply"),
        report("sim-step-with-dopri5", "method = \"rk4\"", "method = \"dopri5\"")
            .says("d.toml:51:")
            .says("simulation.step")
            .says("does not apply"),
        report("sim-atol-zero", "method = \"rk4\"\nstep = 1e-4           # s\n", "method = \"dopri5\"\natol = 0.0\n")
            .says("d.toml:51:")
            .says("simulation.atol"),
        report("sim-control-unknown", "control = \"sampled\"", "control = \"hold\"")
            .says("d.toml:53:")
            .says("simulation.control")
            .says("\"sampled\" or \"continuous\""),
        report("sim-control-period-not-dividing", "control_period = 1e-4", "control_period = 3e-4")
            .says("d.toml:54:")
            .says("simulation.control_period")
            .says("divides output_step"),
        report("sim-control-period-zero", "control_period = 1e-4", "control_period = 0.0")
            .says("d.toml:54:")
            .says("simulation.control_period"),
        report("sim-control-period-when-continuous", "control = \"sampled\"", "control = \"continuous\"")
            .says("d.toml:54:")
            .says("simulation.control_period")
            .says("does not apply"),
        // ---- [workspace]
        workspace("ws-disk-without-radius", box_wrench, "wrench = \"disk\"\ncenter = [0.0, 0.0]\n")
            .says("d.toml:56:")
            .says("workspace.radius")
            .says("missing"),
        workspace("ws-disk-without-center", box_wrench, "wrench = \"disk\"\nradius = 1.0\n")
            .says("d.toml:56:")
            .says("workspace.center")
            .says("missing"),
        workspace("ws-box-without-fy", "fy = [-5.0, 5.0]   # N\n", "")
            .says("workspace.fy")
            .says("missing"),
        workspace("ws-radius-on-box", "grid = 81", "radius = 1.0\ngrid = 81")
            .says("d.toml:62:")
            .says("workspace.radius")
            .says("does not apply"),
        workspace("ws-fx-on-disk", "wrench = \"box\"", "wrench = \"disk\"\ncenter = [0.0, 0.0]\nradius = 1.0")
            .says("d.toml:62:")
            .says("workspace.fx"),
        workspace("ws-fx-inverted", "fx = [-5.0, 5.0]", "fx = [5.0, -5.0]")
            .says("d.toml:60:")
            .says("workspace.fx"),
        workspace("ws-fx-three-numbers", "fx = [-5.0, 5.0]", "fx = [-5.0, 5.0, 9.0]")
            .says("d.toml:60:")
            .says("workspace.fx")
            .says("expected 2 numbers"),
        workspace("ws-grid-one", "grid = 81", "grid = 1")
            .says("d.toml:62:")
            .says("workspace.grid"),
        workspace("ws-grid-negative", "grid = 81", "grid = -1")
            .says("d.toml:62:")
            .says("workspace.grid"),
        // ---- other commands read the same file
        Case::new("observer-rotor-zero", "observer --method decentralized --design {dir}/d.toml", 2)
            .arg("--poles=-50,-60,-70")
            .file("d.toml", s_with("rotor_inertia = 1e-6", "rotor_inertia = 0.0"))
            .says("d.toml:15:")
            .says("plant.rotor_inertia"),
        Case::new("observer-riccati-stiff-design", "observer --method riccati --design {dir}/d.toml", 2)
            .file("d.toml", short_rig())
            .says("d.toml")
            .says("--method riccati")
            .says("kind = \"tendon-elastic\""),
        Case::new("allocate-pp-three-numbers", "allocate --design {dir}/d.toml --q 0,0 --force 0,0", 2)
            .file("d.toml", s_with("[0.08, 0.0],", "[0.08, 0.0, 1.0],"))
            .says("d.toml:12:")
            .says("plant.passage_points[2]"),
        // A byte-order mark does not change anything.
        Case::new("bom-design-works", "workspace --design {dir}/d.toml --out {dir}/w", 0)
            .file("d.toml", format!("\u{feff}{}", short_rig())),
        Case::new("bom-design-lines", "report --design {dir}/d.toml --out {dir}/r", 2)
            .file("d.toml", format!("\u{feff}{}", s_with("mass = 0.01 ", "mass = -1.0 ")))
            .says("d.toml:13:")
            .says("plant.mass")
            .leaves_no("r"),
        // ---- chains: [[plant.links]] entries are named and placed
        eval("links-second-mass-negative", &chain_with("mass = 1.0", "mass = -1.0"), 2)
            .says("d.toml:16:")
            .says("plant.links[1].mass"),
        eval("links-second-axis-two-numbers", &chain_with("axis = [0.0, 0.0, 1.0]", "axis = [0.0, 1.0]"), 2)
            .says("d.toml:14:")
            .says("plant.links[1].axis"),
        eval("links-second-axis-zero", &chain_with("axis = [0.0, 0.0, 1.0]", "axis = [0.0, 0.0, 0.0]"), 2)
            .says("d.toml:14:")
            .says("plant.links[1].axis"),
        eval("links-second-joint-unknown", &chain_with("joint = \"revolute\"", "joint = \"ball\""), 2)
            .says("d.toml:13:")
            .says("plant.links[1].joint"),
        eval(
            "links-second-inertia-triangle",
            &chain_with("inertia = [0.001, 0.1, 0.1, 0.0, 0.0, 0.0]", "inertia = [1.0, 0.1, 0.1, 0.0, 0.0, 0.0]"),
            2,
        )
        .says("d.toml:18:")
        .says("plant.links[1].inertia"),
        eval("links-second-com-string", &chain_with("com = [0.5, 0.0, 0.0]", "com = \"middle\""), 2)
            .says("d.toml:17:")
            .says("plant.links[1].com"),
        eval("links-chain-with-mass-key", &CHAIN.replace("gravity = [0.0, 0.0, -9.8]", "mass = 0.01"), 2)
            .says("d.toml:3:")
            .says("plant.mass"),
        eval("links-chain-works", CHAIN, 0).says("nq = 2"),
        // ---- URDF: the URDF's own file and line
        Case::new("urdf-inverted-limit", "plant eval --model {dir}/arm.urdf --q 0", 2)
            .file("arm.urdf", URDF.replace(LIMIT, "<limit lower=\"1\" upper=\"-1\" effort=\"1\" velocity=\"1\"/>"))
            .says("arm.urdf:5:")
            .says("<limit>")
            .says("lower = 1 is above upper = -1")
            .never("--model:"),
        Case::new("urdf-mimic", "plant eval --model {dir}/d.toml --q 0", 2)
            .file("arm.urdf", URDF.replace(LIMIT, "<mimic joint=\"j0\"/>"))
            .file("d.toml", "[plant]\nurdf = \"arm.urdf\"\n")
            .says("arm.urdf:5:")
            .says("joint \"j1\" <mimic>")
            .says("not supported"),
        Case::new("urdf-bad-inertia-once", "plant eval --model {dir}/arm.urdf --q 0", 2)
            .file("arm.urdf", URDF.replace("ixx=\"0.001\"", "ixx=\"1\""))
            .says("arm.urdf:3:")
            .says("bad inertia")
            .never("<inertia>: bad inertia: URDF"),
        Case::new("urdf-missing-file", "plant eval --model {dir}/none.urdf --q 0", 2)
            .says("none.urdf")
            .says("cannot read")
            .never("os error"),
        Case::new("urdf-works", "plant eval --model {dir}/arm.urdf --q 0", 0)
            .file("arm.urdf", URDF)
            .says("nq = 1"),
        // ---- URDF trees (issue 13): the tip link by name, locked side joints
        Case::new("urdf-tree-default-tip-works", "plant eval --model {dir}/tree.urdf --q 0,0,0", 0)
            .file("tree.urdf", TREE)
            .says("nq = 3"),
        Case::new("urdf-tree-tip-locks-finger", "plant eval --model {dir}/tree.urdf --tip tool --q 0,0", 0)
            .file("tree.urdf", TREE)
            .says("agon: warning: ")
            .says("tree.urdf:9: joint \"f1\" (prismatic) is not on the path to tip \"tool\": locked at 0.0 m")
            .says("h = [2.000000e0, 0.000000e0, 0.000000e0]"),
        Case::new("urdf-tree-tip-unknown", "plant eval --model {dir}/tree.urdf --tip nowhere --q 0,0", 2)
            .file("tree.urdf", TREE)
            .says("--tip")
            .says("no link named \"nowhere\"")
            .says("finger, tool"),
        Case::new("urdf-tree-tie", "plant eval --model {dir}/tree.urdf --q 0,0,0", 2)
            .file("tree.urdf", two_fingers())
            .says("\"finger\", \"finger2\" tie with 3 moving joints")
            .says("--tip LINK"),
        Case::new("urdf-tree-tie-in-design", "plant eval --model {dir}/d.toml --q 0,0,0", 2)
            .file("tree.urdf", two_fingers())
            .file("d.toml", "[plant]\nurdf = \"tree.urdf\"\n")
            .says("d.toml:2:")
            .says("tie"),
        Case::new("urdf-tip-on-preset", "plant eval --model ta81-arm --tip a --q 0,0,0,0", 2)
            .says("--tip: ta81-arm: applies to a .urdf model only"),
        Case::new("urdf-lock-on-design-file", "plant eval --model {dir}/d.toml --lock f1=0 --q 0,0", 2)
            .file("tree.urdf", TREE)
            .file("d.toml", "[plant]\nurdf = \"tree.urdf\"\n")
            .says("--lock")
            .says("set tip_link and locked under [plant]"),
        Case::new("urdf-lock-no-value", "plant eval --model {dir}/tree.urdf --tip tool --lock f1 --q 0,0", 2)
            .file("tree.urdf", TREE)
            .says("--lock f1: expected JOINT=VALUE"),
        Case::new("urdf-lock-on-path", "plant eval --model {dir}/tree.urdf --tip tool --lock j2=0 --q 0,0", 2)
            .file("tree.urdf", TREE)
            .says("--lock")
            .says("joint \"j2\" is on the path to the tip link \"tool\""),
        Case::new("urdf-design-tip-and-lock-work", "plant eval --model {dir}/d.toml --q 0,0", 0)
            .file("tree.urdf", TREE)
            .file("d.toml", "[plant]\nurdf = \"tree.urdf\"\ntip_link = \"tool\"\nlocked = { f1 = 0.02 }\n")
            .says("locked at 0.02 m")
            .says("nq = 2"),
        Case::new("urdf-design-tip-unknown", "plant eval --model {dir}/d.toml --q 0,0", 2)
            .file("tree.urdf", TREE)
            .file("d.toml", "[plant]\nurdf = \"tree.urdf\"\ntip_link = \"nowhere\"\n")
            .says("d.toml:3:")
            .says("plant.tip_link")
            .says("no link named \"nowhere\""),
        Case::new("urdf-design-lock-unknown", "plant eval --model {dir}/d.toml --q 0,0", 2)
            .file("tree.urdf", TREE)
            .file("d.toml", "[plant]\nurdf = \"tree.urdf\"\ntip_link = \"tool\"\nlocked = { nope = 0.0 }\n")
            .says("d.toml:4:")
            .says("plant.locked")
            .says("no joint named \"nope\""),
        eval("tip-link-on-links-chain", &CHAIN.replace("kind = \"chain\"\n", "kind = \"chain\"\ntip_link = \"b\"\n"), 2)
            .says("d.toml:3:")
            .says("plant.tip_link")
            .says("only for a chain loaded from urdf"),
        eval("tip-link-on-tendon-rig", "[plant]\npreset = \"thesis-rig\"\ntip_link = \"b\"\n", 2)
            .says("d.toml:3:")
            .says("plant.tip_link"),
        Case::new("urdf-error-names-design-key", "plant eval --model {dir}/d.toml --q 0", 2)
            .file("arm.urdf", URDF.replace(LIMIT, "<limit lower=\"1\" upper=\"-1\" effort=\"1\" velocity=\"1\"/>"))
            .file("d.toml", "[plant]\nurdf = \"arm.urdf\"\n")
            .says("arm.urdf:5: joint \"j1\" <limit>: lower = 1 is above upper = -1")
            .says("(from ")
            .says("d.toml:2 plant.urdf)"),
        Case::new("urdf-floating-joint", "plant eval --model {dir}/arm.urdf --q 0", 2)
            .file("arm.urdf", URDF.replace("type=\"revolute\"", "type=\"floating\""))
            .says("arm.urdf:4: joint \"j1\" attribute 'type': floating joints"),
        // ---- the elastic preset works on its own; a bad override is blamed on its key
        Case::new("elastic-preset-alone", "plant eval --model {dir}/d.toml --q 0.04,0,0,0,0,0", 0)
            .file("d.toml", "[plant]\npreset = \"thesis-rig-elastic\"\n")
            .never("pretension"),
        Case::new("elastic-preset-moved-start", "plant eval --model {dir}/d.toml --q 0.02,0.01,0,0,0,0", 0)
            .file("d.toml", "[plant]\npreset = \"thesis-rig-elastic\"\n\n[initial]\nq = [0.02, 0.01]\n")
            .never("pretension"),
        Case::new("elastic-pretension-unbalanced", "plant eval --model {dir}/d.toml --q 0.04,0,0,0,0,0", 2)
            .file("d.toml", "[plant]\npreset = \"thesis-rig-elastic\"\npretension = [5.0, 1.0, 5.0, 5.0]\n")
            .says("d.toml:3:")
            .says("plant.pretension"),
        // ---- run outcomes: a diverging simulation is exit 1 with its time and state
        Case::new("diverge-wn", "report --design {dir}/d.toml --out {dir}/r", 1)
            .file("d.toml", s_with("wn = 125.6", "wn = 1e6"))
            .says("diverged at t =")
            .never("is not finite"),
        Case::new("diverge-friction", "report --design {dir}/d.toml --out {dir}/r", 1)
            .file("d.toml", s_with("coulomb_friction = 0.0", "coulomb_friction = 1e6"))
            .says("diverged at t = 0.0000 s")
            .says("q = (4.0000e-2, 0.0000e0) m")
            .never("is not finite"),
        Case::new("diverge-initial-speed", "report --design {dir}/d.toml --out {dir}/r", 1)
            .file("d.toml", s_with("qd = [0.0, 0.0]", "qd = [1e6, 0]"))
            .says("diverged at t = 0.0000 s")
            .says("qd = (1.0000e6, 0.0000e0) m/s")
            .never("is not finite"),
        // A plant error names its key once, not twice.
        Case::new("elastic-unbalanced-pretension", "plant eval --model {dir}/p.toml --q 0,0,0,0,0,0", 2)
            .file("p.toml", "[plant]\npreset = \"thesis-rig-elastic\"\npretension = [1.0, 1.0, 1.0, 5.0]\n")
            .says("p.toml:3: plant.pretension: tensions do not balance")
            .never("pretension: pretension"),
        // Extreme numbers print short, not as 300 digits.
        report("huge-negative-mass", "mass = 0.01 ", "mass = -1e300 ")
            .says("plant.mass")
            .says("got -1e300")
            .never("0000000000000000"),
        report("huge-torque-bounds", "torque_min = 0.005 ", "torque_min = 2e300 ")
            .says("controller.")
            .says("2e300")
            .never("0000000000000000"),
    ]
}
