//! Bad-input cases: the argument parser and the flag values of `gains`, `observer`
//! and `plant eval` (issue 7: one line with the `agon: error:` prefix, negative numbers
//! accepted as values, overflow is an error, conflicting flags refused).

use agon_tests::cli::Case;

/// The table.
pub fn cases() -> Vec<Case> {
    let arm_q = "0,0.3,0.5,0.2";
    vec![
        // The parser itself.
        Case::new("no-command", "", 2).says("a command is required"),
        Case::new("unknown-command", "frobnicate", 2).says("frobnicate"),
        Case::new("unknown-flag", "gains pd --wn 10 --zeta 0.7 --wm 3", 2).says("--wm"),
        Case::new("missing-required-flag", "gains pd --zeta 0.7", 2).says("--wn"),
        Case::new("missing-flag-value", "gains pd --zeta 0.7 --wn", 2).says("--wn"),
        Case::new("subcommand-missing", "gains", 2),
        Case::new("plant-subcommand-missing", "plant", 2),
        Case::new("help-is-ok", "--help", 0).says("Usage"),
        Case::new("version-is-ok", "--version", 0).says("agon"),
        Case::new("subcommand-help-is-ok", "gains pd --help", 0).says("--wn"),
        // gains pd.
        Case::new("gains-ok", "gains pd --wn 125.6 --zeta 0.707 --json", 0).says("15775.3"),
        Case::new(
            "gains-negative-wn-is-a-value",
            "gains pd --wn -10 --zeta 0.7",
            2,
        )
        .says("--wn")
        .says("> 0")
        .never("unexpected argument"),
        Case::new("gains-zero-zeta", "gains pd --wn 10 --zeta 0", 2).says("zeta"),
        Case::new(
            "gains-wn-overflow",
            "gains pd --wn 1e200 --zeta 0.7 --json",
            2,
        )
        .says("finite")
        .says("1e200")
        .never("null"),
        Case::new(
            "gains-kv-overflow",
            "gains pd --wn 1e150 --zeta 1e300 --json",
            2,
        )
        .says("zeta")
        .never("null"),
        Case::new("gains-huge-but-finite", "gains pd --wn 1e150 --zeta 0.7", 0)
            .says("1e300")
            .never("000000000000000000000"),
        Case::new("gains-nan", "gains pd --wn nan --zeta 0.7", 2).says("wn"),
        Case::new("gains-inf", "gains pd --wn inf --zeta 0.7", 2).says("wn"),
        Case::new("gains-not-a-number", "gains pd --wn fast --zeta 0.7", 2).says("fast"),
        Case::new(
            "gains-json-and-format",
            "gains pd --wn 10 --zeta 0.7 --json --format csv",
            2,
        )
        .says("--json")
        .says("--format"),
        Case::new(
            "gains-unknown-format",
            "gains pd --wn 10 --zeta 0.7 --format xml",
            2,
        )
        .says("xml"),
        Case::new(
            "gains-mass-matrix",
            "gains pd --wn 10 --zeta 0.7 --mass-matrix-at 0,0 --json",
            0,
        )
        .says("M_q0"),
        Case::new(
            "gains-mass-matrix-negative",
            "gains pd --wn 10 --zeta 0.7 --mass-matrix-at -0.01,0",
            0,
        )
        .says("Kp"),
        Case::new(
            "gains-mass-matrix-not-a-number",
            "gains pd --wn 10 --zeta 0.7 --mass-matrix-at 0,x",
            2,
        )
        .says("--mass-matrix-at"),
        Case::new(
            "gains-mass-matrix-length",
            "gains pd --wn 10 --zeta 0.7 --mass-matrix-at 0",
            2,
        )
        .says("--mass-matrix-at"),
        Case::new(
            "gains-mass-matrix-outside",
            "gains pd --wn 10 --zeta 0.7 --mass-matrix-at 0.5,0",
            2,
        )
        .says("outside"),
        Case::new(
            "gains-unknown-model",
            "gains pd --wn 10 --zeta 0.7 --mass-matrix-at 0,0 --model nosuch",
            2,
        )
        .says("nosuch"),
        // observer.
        Case::new(
            "observer-ok",
            "observer --method decentralized --poles=-20,-30,-50 --json",
            0,
        )
        .says("3100"),
        Case::new(
            "observer-negative-poles-as-value",
            "observer --method decentralized --poles -20,-30,-50",
            0,
        )
        .says("3100"),
        Case::new(
            "observer-complex-poles",
            "observer --method decentralized --poles -20,-3+4i,-3-4i",
            0,
        ),
        Case::new(
            "observer-two-poles",
            "observer --method decentralized --poles -20,-30",
            2,
        )
        .says("expected 3 poles"),
        Case::new(
            "observer-bad-pole",
            "observer --method decentralized --poles -20,x,-50",
            2,
        )
        .says("\"x\""),
        Case::new(
            "observer-unstable-pole",
            "observer --method decentralized --poles 20,-30,-50",
            2,
        )
        .says("left half plane"),
        Case::new(
            "observer-lone-complex-pole",
            "observer --method decentralized --poles -20,-3+4i,-50",
            2,
        )
        .says("conjugate"),
        Case::new(
            "observer-unknown-method",
            "observer --method magic --poles -1,-2,-3",
            2,
        )
        .says("magic"),
        Case::new(
            "observer-json-and-format",
            "observer --method decentralized --poles -1,-2,-3 --json --format csv",
            2,
        )
        .says("--format"),
        // observer on the elastic rig (lmi, riccati, lqg-nominal): the flags are checked
        // before any synthesis.
        Case::new(
            "observer-negative-decay",
            "observer --method lmi --decay -1",
            2,
        )
        .says("--decay")
        .says(">= 0")
        .never("unexpected argument"),
        Case::new(
            "observer-nan-decay",
            "observer --method riccati --decay nan",
            2,
        )
        .says("--decay")
        .says("finite"),
        Case::new(
            "observer-zero-region",
            "observer --method riccati --region-radius 0",
            2,
        )
        .says("--region-radius")
        .says("positive, finite"),
        Case::new(
            "observer-nan-region",
            "observer --method lmi --region-radius NaN",
            2,
        )
        .says("--region-radius")
        .says("positive, finite"),
        Case::new(
            "observer-negative-region",
            "observer --method lqg-nominal --region-radius -0.06",
            2,
        )
        .says("--region-radius")
        .never("unexpected argument"),
        Case::new(
            "observer-region-past-the-passage-points",
            "observer --method riccati --region-radius 0.09",
            2,
        )
        .says("--region-radius"),
        // plant eval.
        Case::new(
            "eval-ok",
            &format!("plant eval --model ta81-arm --q {arm_q} --json"),
            0,
        )
        .says("Mdot"),
        Case::new(
            "eval-negative-q",
            "plant eval --model ta81-arm --q -0.1,0.3,0.5,0.2",
            0,
        )
        .says("M"),
        Case::new("eval-q-length", "plant eval --model ta81-arm --q 0,0.3", 2).says("q"),
        Case::new(
            "eval-qd-length",
            &format!("plant eval --model ta81-arm --q {arm_q} --qd 1,2"),
            2,
        )
        .says("qd"),
        Case::new(
            "eval-q-outside-workspace",
            "plant eval --model thesis-rig --q 0.1,0",
            2,
        )
        .says("outside"),
        Case::new("eval-q-nan", "plant eval --model thesis-rig --q 0,nan", 2).says("--q"),
        Case::new(
            "eval-qd-overflow",
            "plant eval --model thesis-rig --q 0,0 --qd 1e400,0",
            2,
        )
        .says("--qd")
        .says("not finite"),
        Case::new("eval-unknown-model", "plant eval --model nosuch --q 0", 2).says("nosuch"),
        Case::new(
            "eval-missing-urdf",
            "plant eval --model {dir}/none.urdf --q 0",
            2,
        )
        .says("none.urdf"),
        Case::new("eval-missing-q", "plant eval --model thesis-rig", 2).says("--q"),
        // report and workspace flags.
        Case::new("report-unknown-flag", "report --bogus", 2).says("--bogus"),
        Case::new(
            "workspace-missing-design",
            "workspace --design {dir}/none.toml --out {dir}/w",
            2,
        )
        .says("none.toml")
        .leaves_no("w"),
    ]
}
