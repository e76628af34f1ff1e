//! `agon verify`: bad options, regions, models and designs, and a failing design's exit.

use agon_tests::cli::Case;

/// The rows of the `verify` table.
pub fn cases() -> Vec<Case> {
    vec![
        Case::new(
            "verify-unknown-property",
            "verify --property stiffness --samples 10",
            2,
        )
        .says("--property")
        .says("unknown property \"stiffness\"")
        .says("mass-matrix"),
        // A property asked for that does not apply is an error, never an empty answer.
        Case::new(
            "verify-model-without-force-set",
            "verify --model thesis-rig --property tension-positivity --samples 10",
            2,
        )
        .says("property \"tension-positivity\"")
        .says("give a design file"),
        Case::new(
            "verify-law-property-on-an-arm",
            "verify --model ta81-arm --property lyapunov --samples 10",
            2,
        )
        .says("does not apply to a serial chain")
        .says("mass-matrix, skew, identities"),
        Case::new(
            "verify-unknown-sampler",
            "verify --sampler halton --samples 10",
            2,
        )
        .says("--sampler")
        .says("sobol, uniform or grid"),
        Case::new(
            "verify-shard-out-of-range",
            "verify --shard 3/2 --samples 10",
            2,
        )
        .says("--shard")
        .says("0 <= i < n"),
        Case::new(
            "verify-shard-not-a-fraction",
            "verify --shard half --samples 10",
            2,
        )
        .says("--shard"),
        Case::new(
            "verify-shard-zero-count",
            "verify --shard 0/0 --samples 10",
            2,
        )
        .says("--shard"),
        Case::new("verify-zero-samples", "verify --samples 0", 2).says("--samples"),
        Case::new(
            "verify-negative-speed",
            "verify --qd-max -1 --samples 10",
            2,
        )
        .says("--qd-max"),
        Case::new("verify-nan-speed", "verify --qd-max NaN --samples 10", 2).says("--qd-max"),
        Case::new(
            "verify-rig-region-three-numbers",
            "verify --region -0.01,0.01,0 --property mass-matrix --samples 10",
            2,
        )
        .says("--region")
        .says("4 numbers"),
        Case::new(
            "verify-rig-region-reversed",
            "verify --region 0.01,-0.01,0,0.01 --property mass-matrix --samples 10",
            2,
        )
        .says("--region")
        .says("lo <= hi"),
        Case::new(
            "verify-chain-region-wrong-length",
            "verify --model planar-2link --region 0,1 --samples 10",
            2,
        )
        .says("--region")
        .says("4 numbers"),
        Case::new(
            "verify-unknown-model",
            "verify --model scara --samples 10",
            2,
        )
        .says("unknown model \"scara\""),
        Case::new(
            "verify-missing-design",
            "verify {dir}/nope.toml --samples 10",
            2,
        )
        .says("nope.toml")
        .says("cannot read"),
        Case::new(
            "verify-design-bad-key",
            "verify {dir}/d.toml --samples 10",
            2,
        )
        .file(
            "d.toml",
            "[plant]\npreset = \"thesis-rig\"\n[controller]\nwn = -3.0\n",
        )
        .says("d.toml:4")
        .says("controller.wn"),
        Case::new("verify-zero-threads", "verify --threads 0 --samples 10", 2).says("--threads"),
        Case::new(
            "verify-negative-observer-decay",
            "verify --model thesis-rig-elastic --property observer-certificate --observer-decay -1",
            2,
        )
        .says("--observer-decay")
        .says(">= 0")
        .never("unexpected argument"),
        Case::new(
            "verify-observer-decay-nan",
            "verify --model thesis-rig-elastic --property observer-certificate --observer-decay NaN",
            2,
        )
        .says("--observer-decay")
        .says("finite"),
        Case::new(
            "verify-observer-decay-without-the-property",
            "verify --model thesis-rig-elastic --property mass-matrix --observer-decay 20",
            2,
        )
        .says("--observer-decay")
        .says("observer-certificate"),
        Case::new(
            "verify-observer-decay-with-certify",
            "verify --model thesis-rig-elastic --property observer-certificate --certify --observer-decay 20",
            2,
        )
        .says("--observer-decay")
        .says("--certify"),
        Case::new("verify-merge-no-files", "verify merge", 2).says("verify merge"),
        Case::new("verify-merge-missing-file", "verify merge {dir}/s0.json", 2).says("s0.json"),
        Case::new("verify-merge-not-json", "verify merge {dir}/s0.json", 2)
            .file("s0.json", "{\"properties\": [1, 2]}\n")
            .says("s0.json"),
        Case::new(
            "verify-two-designs",
            "verify {dir}/a.toml {dir}/b.toml --samples 10",
            2,
        )
        .says("expected one design file"),
        Case::new(
            "verify-model-and-design",
            "verify {dir}/a.toml --model planar-2link --samples 10",
            2,
        )
        .says("--model planar-2link"),
        Case::new(
            "verify-heatmaps-written",
            "verify --model planar-2link --samples 50 --heatmaps {dir}/maps",
            0,
        )
        .leaves("maps/mass-matrix.png")
        .leaves("maps/skew.png"),
        Case::new(
            "verify-heatmaps-foreign-folder",
            "verify --model planar-2link --samples 50 --heatmaps {dir}/maps",
            2,
        )
        .file("maps/notes.txt", "mine")
        .says("--force"),
        Case::new("verify-table-unknown-property", "verify {dir}/d.toml", 2)
            .file("d.toml", "[plant]\npreset = \"thesis-rig\"\n[verify]\nproperties = [\"skew\", \"stiffness\"]\n")
            .says("d.toml:4")
            .says("verify.properties[1]")
            .says("unknown property \"stiffness\""),
        // A property the plan cannot check is bad input at load (before any stage of
        // agon report runs), naming the entry: decentralized control gets the model's
        // properties and lyapunov along its run, not the stiff rig's static bounds.
        Case::new("verify-table-property-not-for-plan", "report --design {dir}/d.toml --out {dir}/r", 2)
            .file(
                "d.toml",
                format!(
                    "{}\n[verify]\nproperties = [\"skew\", \"torque-bounds\"]\n",
                    agon_tests::cli::shipped_design("y8-decentralized.toml")
                ),
            )
            .says("verify.properties[1]")
            .says("\"torque-bounds\" does not apply to decentralized control designs")
            .leaves_no("r"),
        Case::new("verify-table-zero-samples", "verify {dir}/d.toml", 2)
            .file("d.toml", "[plant]\npreset = \"thesis-rig\"\n[verify]\nsamples = 0\n")
            .says("d.toml:4")
            .says("verify.samples"),
        Case::new("verify-table-bad-sampler", "verify {dir}/d.toml", 2)
            .file("d.toml", "[plant]\npreset = \"thesis-rig\"\n[verify]\nsampler = \"halton\"\n")
            .says("verify.sampler"),
        Case::new("verify-table-region-length", "verify {dir}/d.toml", 2)
            .file("d.toml", "[plant]\npreset = \"thesis-rig\"\n[verify]\nregion = [0.0, 0.01]\n")
            .says("verify.region")
            .says("xmin, xmax, ymin, ymax"),
        Case::new("verify-table-unknown-key", "verify {dir}/d.toml", 2)
            .file("d.toml", "[plant]\npreset = \"thesis-rig\"\n[verify]\nsample = 10\n")
            .says("d.toml:4")
            .says("sample"),
        Case::new(
            "verify-table-selects-properties",
            "verify {dir}/d.toml --samples 50",
            0,
        )
        .file("d.toml", "[plant]\npreset = \"thesis-rig\"\n[verify]\nproperties = [\"skew\"]\n")
        .says("holds: skew")
        .never("mass-matrix"),
        // Torque bounds too tight for the law (T_max = 0.08 N m): the allocation
        // cannot give the law's wrench at fast states, and V rises there.
        Case::new(
            "verify-lyapunov-finds-inexact-allocation",
            "verify {dir}/tight.toml --property lyapunov --samples 4000",
            1,
        )
        .file(
            "tight.toml",
            include_str!("../../../designs/thesis-rig.toml")
                .replace("torque_max = 1.13", "torque_max = 0.08"),
        )
        .says("FAILS: lyapunov"),
        Case::new(
            "verify-model-holds",
            "verify --model planar-2link --samples 200",
            0,
        )
        .says("holds: mass-matrix")
        .says("holds: skew")
        .says("holds: identities"),
        Case::new(
            "verify-thesis-bias-fails",
            "verify {dir}/y1.toml --property torque-bounds --samples 200",
            1,
        )
        .file(
            "y1.toml",
            include_str!("../../../designs/y1-thesis-bias.toml"),
        )
        .says("FAILS: torque-bounds [bias, along the design's run]")
        .says("t = 0"),
        // --certify and check-certificate (issue 9, "Sampling and proof").
        Case::new("verify-certify-no-property", "verify --certify", 2)
            .says("--certify")
            .says("--property NAME"),
        Case::new(
            "verify-certify-property-without-enclosure",
            "verify --certify --property skew",
            2,
        )
        .says("no enclosure for property \"skew\"")
        .says("torque-bounds"),
        Case::new(
            "verify-certify-zero-boxes",
            "verify --certify --property mass-matrix --max-boxes 0",
            2,
        )
        .says("--max-boxes"),
        Case::new(
            "verify-certificate-without-certify",
            "verify --certificate {dir}/c.json --samples 10",
            2,
        )
        .says("only with --certify")
        .leaves_no("c.json"),
        Case::new(
            "verify-certify-nan-floor",
            "verify --model planar-2link --property mass-matrix --certify --lambda-min NaN",
            2,
        )
        .says("--lambda-min")
        .says("finite"),
        Case::new(
            "verify-certify-floor-on-forces",
            "verify --certify --property tension-positivity --lambda-min 1",
            2,
        )
        .says("--lambda-min")
        .says("only with --property mass-matrix"),
        Case::new(
            "verify-certify-sharded",
            "verify --certify --property mass-matrix --shard 0/2",
            2,
        )
        .says("--shard 0/2")
        .says("not with --certify"),
        Case::new(
            "verify-certify-model-forces",
            "verify --model planar-2link --property torque-bounds --certify",
            2,
        )
        .says("needs a design's torque bounds"),
        Case::new(
            "verify-certify-chain-region-length",
            "verify --model ta81-arm --property mass-matrix --certify --region 0,1,0",
            2,
        )
        .says("--region")
        .says("8 numbers"),
        Case::new(
            "verify-certify-region-reversed",
            "verify --certify --property tension-positivity --region 0.01,-0.01,0,0.01",
            2,
        )
        .says("--region")
        .says("lo <= hi"),
        Case::new(
            "verify-certify-unwritable-certificate",
            "verify --model planar-2link --property mass-matrix --certify --certificate {dir}/no/such/c.json",
            2,
        )
        .says("--certificate")
        .says("cannot write"),
        Case::new(
            "verify-certify-proves-the-arm",
            "verify --model planar-2link --property mass-matrix --certify --region 0,0.1,0,0.1 --certificate {dir}/c.json",
            0,
        )
        .says("proved: mass-matrix (certified")
        .says("assuming:")
        .says("libm")
        .leaves("c.json"),
        Case::new(
            "verify-certify-refutes-the-rig",
            "verify --certify --property tension-positivity",
            1,
        )
        .says("FAILS: tension-positivity (certified")
        .says("rechecked in interval arithmetic"),
        Case::new(
            "verify-check-certificate-missing",
            "verify check-certificate {dir}/none.json",
            2,
        )
        .says("none.json")
        .says("cannot read"),
        Case::new(
            "verify-check-certificate-two-files",
            "verify check-certificate {dir}/a.json {dir}/b.json",
            2,
        )
        .says("expected one certificate file, got 2"),
        Case::new(
            "verify-check-certificate-not-json",
            "verify check-certificate {dir}/c.json",
            2,
        )
        .file("c.json", "{\n\"format\": \"agon-certificate/1\",\n\"leaves\": [1, 2\n")
        .says("c.json:3"),
        Case::new(
            "verify-check-certificate-wrong-format",
            "verify check-certificate {dir}/c.json",
            2,
        )
        .file("c.json", certificate("agon-certificate/0", "revolute", 0.0))
        .says("c.json:2")
        .says("format")
        .says("agon-certificate/1"),
        Case::new(
            "verify-check-certificate-bad-joint",
            "verify check-certificate {dir}/c.json",
            2,
        )
        .file("c.json", certificate("agon-certificate/1", "spherical", 0.0))
        .says("c.json:7")
        .says("model.joints.kind")
        .says("revolute or prismatic"),
        Case::new(
            "verify-check-certificate-holds",
            "verify check-certificate {dir}/c.json",
            0,
        )
        .file("c.json", certificate("agon-certificate/1", "revolute", 0.0))
        .says("holds: mass-matrix proved (1 leaves re-verified"),
        Case::new(
            "verify-check-certificate-tampered-bound",
            "verify check-certificate {dir}/c.json",
            1,
        )
        .file("c.json", certificate("agon-certificate/1", "revolute", 5.0))
        .says("does NOT hold")
        .says("leaves[0]"),
    ]
}

/// A one-leaf certificate of the 2-link arm's mass matrix on `[0, 0.1]^2` (as
/// `agon verify --model planar-2link --property mass-matrix --certify --region
/// 0,0.1,0,0.1 --certificate c.json` writes it, whose bound is 0.0638), with the
/// format, joint kind and leaf bound given.
fn certificate(format: &str, kind: &str, bound: f64) -> String {
    let joint = |t: f64| {
        format!(
            r#"{{"kind": "{kind}", "axis": [0.0, 0.0, 1.0], "rotation": [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], "translation": [{t}, 0.0, 0.0], "mass": 1.0, "com": [0.5, 0.0, 0.0], "inertia": [[0.0, 0.0, 0.0], [0.0, 0.08333333333333333, 0.0], [0.0, 0.0, 0.08333333333333333]]}}"#
        )
    };
    let head = format!(
        "{{\n\"format\": \"{format}\",\n\"property\": \"mass-matrix\",\n\"statement\": \"M positive definite\",\n\"status\": \"proved\",\n"
    );
    let model = format!(
        "\"model\": {{\"kind\": \"chain\", \"joints\": [\n{},\n{}\n]}},\n",
        joint(0.0),
        joint(1.0)
    );
    let rest = format!(
        "\"spec\": {{\"kind\": \"mass-matrix\", \"ratio\": 1e-9, \"floor\": 0.0}},\n\"region_lo\": [0.0, 0.0],\n\"region_hi\": [0.1, 0.1],\n\"assumptions\": [],\n\"boxes\": 1,\n\"leaves\": [{{\"lo\": [0.0, 0.0], \"hi\": [0.1, 0.1], \"test\": \"weyl\", \"margin_lower\": {bound:?}}}]\n}}\n"
    );
    head + &model + &rest
}
