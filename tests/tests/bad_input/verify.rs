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
    ]
}
