//! Bad-input cases of `agon simulate` and `agon init` (issue 10): a bad design or
//! output path is exit 2 with one line and no output left behind; init never
//! replaces a file without `--force`.

use agon_tests::cli::{short_rig, Case};

/// The table.
pub fn cases() -> Vec<Case> {
    vec![
        Case::new(
            "simulate-missing-design",
            "simulate {dir}/nope.toml --out {dir}/s",
            2,
        )
        .says("nope.toml")
        .leaves_no("s"),
        Case::new("simulate-bad-key", "simulate {dir}/d.toml --out {dir}/s", 2)
            .file(
                "d.toml",
                short_rig().replace("duration = 0.1", "duratoin = 0.1"),
            )
            .says("d.toml:")
            .says("duratoin")
            .leaves_no("s"),
        Case::new(
            "simulate-out-is-a-file",
            "simulate {dir}/d.toml --out {dir}/notes.txt",
            2,
        )
        .file("d.toml", short_rig())
        .file("notes.txt", "x\n")
        .says("notes.txt: is a file"),
        Case::new(
            "simulate-short-rig",
            "simulate {dir}/d.toml --out {dir}/s",
            0,
        )
        .file("d.toml", short_rig())
        .leaves("s/timeseries.csv")
        .leaves("s/summary.json"),
        Case::new("init-unknown-preset", "init --preset nope", 2)
            .says("--preset")
            .says("unknown design \"nope\"")
            .says("thesis-rig"),
        Case::new("init-keeps-a-file", "init --out {dir}/d.toml", 2)
            .file("d.toml", "# mine\n")
            .says("exists")
            .says("--force"),
        Case::new("init-into-a-folder", "init --out {dir}/sub --force", 2)
            .file("sub/keep.txt", "x\n")
            .says("is a folder"),
        Case::new(
            "init-writes",
            "init --preset y1-thesis-bias --out {dir}/new.toml",
            0,
        )
        .leaves("new.toml"),
    ]
}
