//! Bad-input cases: allocate (issue 7: the polish, the batch exit code, streaming,
//! `--repeat` without `--batch`, true workspace messages, and every input hole).

use agon_tests::cli::{short_rig, Case};

/// A batch file with one infeasible case (index 1: 300 N along x needs 300 N in
/// tendon 3 alone, beyond T_max / r = 100 N, as in `cli/tests/cli.rs`).
const BATCH_ONE_INFEASIBLE: &str = r#"{"tmin": 0.01, "tmax": 1.0, "cases": [
  {"q": [0, 0], "force": [1, 0]},
  {"q": [0, 0], "force": [300, 0]},
  {"q": [0.01, -0.02], "force": [0, 2]}
]}"#;

const BATCH_OK: &str = r#"{"tmin": 0.01, "tmax": 1.0, "cases": [
  {"q": [0, 0], "force": [1, 0]},
  {"q": [0.01, -0.02], "force": [0, 2]}
]}"#;

/// `S` with three passage points (a triangle around the 4 cm circle).
fn three_tendons() -> String {
    short_rig().replace(
        "passage_points = [[-0.08, 0.0], [0.0, -0.08], [0.08, 0.0], [0.0, 0.08]]",
        "passage_points = [[-0.12, -0.07], [0.12, -0.07], [0.0, 0.12]]",
    )
}

/// The table.
pub fn cases() -> Vec<Case> {
    let ok = "allocate --q 0,0 --force 0,0";
    vec![
        // 1. The issue's case: the polish lands on f1 = 0.1 N exactly (it gave 0.10001694).
        Case::new(
            "alloc-polish-issue-case",
            "allocate --q 0.03071516,-0.02043445 --force -0.13029185,0.39649312 --tmin 0.001 --tmax 0.1 --json",
            0,
        )
        .says("\"status\": \"ok\"")
        .says("\"AtLower\",\n    \"AtLower\"")
        .never("0.1000169"),
        Case::new(
            "alloc-polish-issue-case-fast",
            "allocate --q 0.03071516,-0.02043445 --force -0.13029185,0.39649312 --tmin 0.001 --tmax 0.1 --method fast",
            0,
        )
        .says("motor 1: T = 0.001000 N m, tension 0.1000 N, AtLower"),
        // 2. Infeasible: exit 1 in single mode, and in a batch, with every case's output.
        Case::new(
            "alloc-single-infeasible-exit-1",
            "allocate --q 0,0 --force 300,0 --tmin 0.01 --tmax 1 --json",
            1,
        )
        .says("\"status\": \"infeasible\"")
        .says("nearest_force"),
        Case::new("alloc-batch-infeasible-exit-1", "allocate --batch {dir}/b.json --json", 1)
            .file("b.json", BATCH_ONE_INFEASIBLE)
            .says("\"infeasible\": 1")
            .says("\"infeasible_cases\": [\n    1\n  ]")
            .says("\"case\":0,")
            .says("\"case\":1,")
            .says("\"case\":2,")
            .says("\"cases\": 3"),
        Case::new("alloc-batch-infeasible-text-exit-1", "allocate --batch {dir}/b.json", 1)
            .file("b.json", BATCH_ONE_INFEASIBLE)
            .says("infeasible: 1 (cases 1)")
            .says("ok: 2"),
        Case::new(
            "alloc-batch-infeasible-repeat-exit-1",
            "allocate --batch {dir}/b.json --method fast --repeat 2 --json",
            1,
        )
        .file("b.json", BATCH_ONE_INFEASIBLE)
        .says("\"infeasible_cases\"")
        .says("median_s_per_instance"),
        // 3. The timing keys of the contract stay.
        Case::new(
            "alloc-batch-repeat-timing-keys",
            "allocate --batch {dir}/b.json --repeat 2 --json",
            0,
        )
        .file("b.json", BATCH_OK)
        .says("\"median_s_per_instance\"")
        .says("\"p90_s_per_instance\"")
        .says("\"min_s_per_instance\"")
        .says("\"instances\": 4")
        .says("\"infeasible\": 0"),
        // 4. --repeat without --batch, and bad counts.
        Case::new("alloc-repeat-without-batch", "allocate --q 0,0 --force 0,0 --repeat 3", 2)
            .says("--repeat")
            .says("--batch"),
        Case::new("alloc-repeat-zero", "allocate --batch {dir}/b.json --repeat 0", 2)
            .file("b.json", BATCH_OK)
            .says("--repeat: expected a count >= 1"),
        Case::new("alloc-repeat-not-a-count", "allocate --batch {dir}/b.json --repeat -3", 2)
            .file("b.json", BATCH_OK)
            .says("--repeat: \"-3\" is not a count"),
        // 5. Workspace messages that tell the truth, with positive distances.
        Case::new("alloc-q-at-passage-point", "allocate --q 0.08,0 --force 0,0", 2)
            .says("--q")
            .says("at passage point 3 (0.08, 0)")
            .never("-0.000"),
        Case::new(
            "alloc-q-too-close-to-passage-point",
            "allocate --q 0.079999999999,0 --force 0,0",
            2,
        )
        .says("1e-12 m from passage point 3")
        .says("too close to define tendon 3's direction")
        .never("-7.071"),
        Case::new("alloc-q-on-boundary", "allocate --q 0.04,0.04 --force 0,0", 2)
            .says("on the workspace boundary")
            .says("passage point 3 to passage point 4"),
        Case::new("alloc-q-outside", "allocate --q 0.1,0 --force 0,0", 2)
            .says("it is 0.02 m outside the convex hull"),
        // 1e-7 m inside the edge (it was refused within 1e-9 m of the boundary before;
        // the workspace is the open hull): with no pretension, zero force is ok.
        Case::new(
            "alloc-q-just-inside-boundary-ok",
            "allocate --q 0.0399999,0.04 --force 0,0 --tmin 0",
            0,
        )
        .says("status: ok"),
        Case::new("alloc-fast-three-tendons", "allocate --design {dir}/tri.toml --q 0,0 --force 0,0 --method fast", 2)
            .file("tri.toml", three_tendons())
            .says("--method fast needs exactly 4 tendons, the design has 3")
            .says("tri.toml:12: plant.passage_points")
            .never("--q"),
        Case::new("alloc-three-tendons-clarabel-ok", "allocate --design {dir}/tri.toml --q 0,0 --force 0,0", 0)
            .file("tri.toml", three_tendons())
            .says("motor 3"),
        // 6. --q / --force holes.
        Case::new("alloc-q-three-numbers", "allocate --q 0,0,7 --force 0,0", 2)
            .says("--q: expected 2 numbers x,y (m), got 3"),
        Case::new("alloc-q-one-number", "allocate --q 0 --force 0,0", 2)
            .says("--q: expected 2 numbers x,y (m), got 1"),
        Case::new("alloc-q-nan", "allocate --q nan,0 --force 0,0", 2)
            .says("--q: nan is not finite"),
        Case::new("alloc-q-inf", "allocate --q 0,-inf --force 0,0", 2)
            .says("--q: -inf is not finite"),
        Case::new("alloc-q-not-a-number", "allocate --q 0,abc --force 0,0", 2)
            .says("--q: \"abc\" is not a number"),
        Case::new("alloc-force-one-number", "allocate --q 0,0 --force 1", 2)
            .says("--force: expected 2 numbers fx,fy (N), got 1"),
        Case::new("alloc-force-nan", "allocate --q 0,0 --force 0,NaN", 2)
            .says("--force: NaN is not finite"),
        Case::new("alloc-force-overflow", "allocate --q 0,0 --force 1e999,0", 2)
            .says("--force: 1e999 is not finite"),
        Case::new("alloc-force-missing", "allocate --q 0,0", 2).says("expected --force fx,fy"),
        Case::new("alloc-nothing", "allocate", 2).says("expected --q x,y"),
        // Bounds: tmin > tmax, negative tmin, non-finite, blamed on what the user gave.
        Case::new("alloc-tmin-above-tmax", &format!("{ok} --tmin 0.5 --tmax 0.1"), 2)
            .says("--tmin: 0.5 N m exceeds the largest torque 0.1 N m (--tmax)"),
        Case::new("alloc-tmax-below-design-tmin", &format!("{ok} --tmax 0.001"), 2)
            .says("--tmax: 0.001 N m is below the smallest torque 0.005 N m")
            .says("controller.torque_min"),
        Case::new("alloc-tmin-above-design-tmax", &format!("{ok} --design {{dir}}/s.toml --tmin 2"), 2)
            .file("s.toml", short_rig())
            .says("--tmin: 2 N m exceeds the largest torque 1.13 N m")
            .says("s.toml:32: controller.torque_max"),
        Case::new("alloc-tmin-negative", &format!("{ok} --tmin -0.1"), 2)
            .says("--tmin: -0.1 N m is negative")
            .says("only pull"),
        Case::new("alloc-tmin-nan", &format!("{ok} --tmin nan"), 2).says("--tmin: nan is not finite"),
        Case::new("alloc-tmax-inf", &format!("{ok} --tmax inf"), 2).says("--tmax: inf is not finite"),
        Case::new("alloc-tmin-not-a-number", &format!("{ok} --tmin abc"), 2)
            .says("--tmin: \"abc\" is not a number"),
        Case::new("alloc-tmin-equals-tmax-ok", &format!("{ok} --tmin 0.1 --tmax 0.1"), 0)
            .says("status: ok"),
        Case::new("alloc-tref-above-tmax", &format!("{ok} --tref 5"), 2)
            .says("--tref: 5 N m is outside [tmin, tmax] = [0.005, 1.13] N m"),
        Case::new("alloc-tref-below-tmin", &format!("{ok} --tmin 0.01 --tref 0.001"), 2)
            .says("--tref: 0.001 N m is outside"),
        Case::new("alloc-tref-nan", &format!("{ok} --tref nan"), 2).says("--tref: nan is not finite"),
        Case::new("alloc-tref-with-bias", &format!("{ok} --tref 0.1 --method bias"), 2)
            .says("--tref: only with --method clarabel or fast"),
        // Batch files: shapes named by key and line, BOM, empty, bad bounds.
        Case::new("alloc-batch-bom-accepted", "allocate --batch {dir}/b.json --json", 0)
            .file("b.json", format!("\u{feff}{BATCH_OK}"))
            .says("\"ok\": 2"),
        Case::new("alloc-batch-empty-cases", "allocate --batch {dir}/b.json", 2)
            .file("b.json", "{\n  \"tmin\": 0.01,\n  \"cases\": []\n}")
            .says("b.json:3: cases: is empty"),
        Case::new("alloc-batch-q-three-numbers", "allocate --batch {dir}/b.json", 2)
            .file("b.json", "{\"cases\": [\n  {\"q\": [-0.08, 0.0, 7.0], \"force\": [0, 0]}\n]}")
            .says("b.json:2:")
            .says("invalid length 3, expected \"q\": [x, y], two numbers (m)"),
        Case::new("alloc-batch-force-one-number", "allocate --batch {dir}/b.json", 2)
            .file("b.json", "{\"cases\": [\n  {\"q\": [0, 0],\n   \"force\": [1]}\n]}")
            .says("b.json:3:")
            .says("invalid length 1, expected \"force\": [fx, fy]"),
        Case::new("alloc-batch-q-string", "allocate --batch {dir}/b.json", 2)
            .file("b.json", "{\"cases\": [\n  {\"q\": \"origin\", \"force\": [0, 0]}\n]}")
            .says("b.json:2:")
            .says("expected \"q\": [x, y]"),
        Case::new("alloc-batch-q-element-string", "allocate --batch {dir}/b.json", 2)
            .file("b.json", "{\"cases\": [\n  {\"q\": [0, \"a\"], \"force\": [0, 0]}\n]}")
            .says("b.json:2:")
            .says("expected a number (m) in \"q\": [x, y]"),
        Case::new("alloc-batch-unknown-key", "allocate --batch {dir}/b.json", 2)
            .file("b.json", "{\"cases\": [\n  {\"q\": [0, 0], \"force\": [0, 0], \"tref\": 1}\n]}")
            .says("b.json:2:")
            .says("unknown field `tref`"),
        Case::new("alloc-batch-missing-force", "allocate --batch {dir}/b.json", 2)
            .file("b.json", "{\"cases\": [\n  {\"q\": [0, 0]}\n]}")
            .says("b.json:2:")
            .says("missing field `force`"),
        Case::new("alloc-batch-cases-not-array", "allocate --batch {dir}/b.json", 2)
            .file("b.json", "{\n\"cases\": {\"q\": [0, 0]}\n}")
            .says("b.json:2:")
            .says("expected \"cases\": [{\"q\": [x, y]"),
        Case::new("alloc-batch-case-not-object", "allocate --batch {dir}/b.json", 2)
            .file("b.json", "{\"cases\": [\n  7\n]}")
            .says("b.json:2:")
            .says("expected a case {\"q\": [x, y]"),
        Case::new("alloc-batch-top-level-array", "allocate --batch {dir}/b.json", 2)
            .file("b.json", "[1, 2]")
            .says("b.json:1:")
            .says("expected a batch"),
        Case::new("alloc-batch-not-json", "allocate --batch {dir}/b.json", 2)
            .file("b.json", "{\n  cases: []\n}")
            .says("b.json:2:"),
        Case::new("alloc-batch-number-overflow", "allocate --batch {dir}/b.json", 2)
            .file("b.json", "{\"cases\": [\n  {\"q\": [1e999, 0], \"force\": [0, 0]}\n]}")
            .says("b.json:2:"),
        Case::new("alloc-batch-case-outside-workspace", "allocate --batch {dir}/b.json --json", 2)
            .file(
                "b.json",
                "{\"cases\": [\n  {\"q\": [0, 0], \"force\": [0, 0]},\n  {\"q\": [0.08, 0], \"force\": [0, 0]}\n]}",
            )
            .says("b.json:3: cases[1].q")
            .says("at passage point 3")
            .never("\"results\""),
        Case::new("alloc-batch-tmin-above-tmax", "allocate --batch {dir}/b.json", 2)
            .file("b.json", "{\"tmax\": 0.1,\n \"tmin\": 0.5,\n \"cases\": [{\"q\": [0, 0], \"force\": [0, 0]}]}")
            .says("b.json:2: tmin: 0.5 N m exceeds the largest torque 0.1 N m (")
            .says("b.json:1: tmax)"),
        Case::new("alloc-batch-tmin-negative", "allocate --batch {dir}/b.json", 2)
            .file("b.json", "{\n \"tmin\": -1,\n \"cases\": [{\"q\": [0, 0], \"force\": [0, 0]}]}")
            .says("b.json:2: tmin: -1 N m is negative"),
        Case::new("alloc-batch-tmin-string", "allocate --batch {dir}/b.json", 2)
            .file("b.json", "{\n \"tmin\": \"low\",\n \"cases\": [{\"q\": [0, 0], \"force\": [0, 0]}]}")
            .says("b.json:2:")
            .says("expected \"tmin\": a torque (N m)"),
        Case::new("alloc-batch-flag-beats-file-bound", "allocate --batch {dir}/b.json --tmin 0.5", 2)
            .file("b.json", "{\"tmax\": 0.1, \"cases\": [{\"q\": [0, 0], \"force\": [0, 0]}]}")
            .says("--tmin: 0.5 N m exceeds the largest torque 0.1 N m (")
            .says("b.json:1: tmax)"),
        Case::new("alloc-batch-missing-file", "allocate --batch {dir}/nope.json", 2)
            .says("nope.json: cannot read"),
        Case::new("alloc-batch-with-q", "allocate --batch {dir}/b.json --q 0,0", 2)
            .file("b.json", BATCH_OK)
            .says("--q: not with --batch"),
    ]
}
