//! Bad-input cases of `agon simulate` and `agon init` (issue 10): a bad design or
//! output path is exit 2 with one line and no output left behind; init never
//! replaces a file without `--force`.

use agon_tests::cli::{shipped_design, short_rig, Case};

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
        // The plans' keys (issue 10): each names its key and line.
        Case::new(
            "plan-composite-key-on-a-stiff-law",
            "simulate {dir}/d.toml --out {dir}/s",
            2,
        )
        .file(
            "d.toml",
            short_rig().replace(
                "[controller]\n",
                "[controller]\nfast_gains = [50.0, 15.0]\n",
            ),
        )
        .says("controller.fast_gains")
        .says("law = \"composite\"")
        .leaves_no("s"),
        Case::new(
            "plan-decentralized-on-an-elastic-rig",
            "simulate {dir}/d.toml --out {dir}/s",
            2,
        )
        .file(
            "d.toml",
            shipped_design("y5-composite.toml")
                .replace("law = \"composite\"", "law = \"decentralized\"")
                .replace("fast_gains = [50.0, 15.0]", ""),
        )
        .says("controller.law")
        .says("tendon-stiff"),
        Case::new(
            "plan-stiff-law-on-an-elastic-rig",
            "simulate {dir}/d.toml --out {dir}/s",
            2,
        )
        .file(
            "d.toml",
            shipped_design("y5-composite.toml")
                .replace("law = \"composite\"", "law = \"pd-plus\"")
                .replace("fast_gains = [50.0, 15.0]", ""),
        )
        .says("controller.law")
        .says("law = \"composite\""),
        Case::new(
            "plan-unknown-velocity",
            "simulate {dir}/d.toml --out {dir}/s",
            2,
        )
        .file(
            "d.toml",
            shipped_design("y8-decentralized.toml")
                .replace("observer_gains", "velocity = \"psychic\"\nobserver_gains"),
        )
        .says("controller.velocity")
        .says("\"measured\", \"filter\" or \"observer\""),
        Case::new(
            "plan-unknown-eta-rate",
            "simulate {dir}/d.toml --out {dir}/s",
            2,
        )
        .file(
            "d.toml",
            shipped_design("y5-composite.toml")
                .replace("fast_gains", "eta_rate = \"soon\"\nfast_gains"),
        )
        .says("controller.eta_rate"),
        Case::new(
            "plan-kp-diag-alone",
            "simulate {dir}/d.toml --out {dir}/s",
            2,
        )
        .file(
            "d.toml",
            shipped_design("t1-task-pd-reachable.toml")
                .replace("kd_diag = [15.0, 20.0, 15.0, 5.0]\n", ""),
        )
        .says("controller.kd_diag")
        .says("both kp_diag and kd_diag"),
        Case::new(
            "plan-task-target-wrong-length",
            "simulate {dir}/d.toml --out {dir}/s",
            2,
        )
        .file(
            "d.toml",
            shipped_design("t1-task-pd-reachable.toml")
                .replace("offset = [0.2, 0.15, 0.1, 0.0]", "offset = [0.2, 0.15]"),
        )
        .says("task.offset")
        .says("4"),
        Case::new(
            "plan-task-on-a-tendon-rig",
            "simulate {dir}/d.toml --out {dir}/s",
            2,
        )
        .file(
            "d.toml",
            format!("{}\n[task]\ntarget = [0.01, 0.0]\n", short_rig()),
        )
        .says("[task] is for chain plants"),
        Case::new(
            "plan-observer-needs-sampled-control",
            "simulate {dir}/d.toml --out {dir}/s",
            2,
        )
        .file(
            "d.toml",
            shipped_design("y7-observer.toml").replace(
                "control = \"sampled\"\ncontrol_period = 1e-4",
                "control = \"continuous\"",
            ),
        )
        .says("controller.observer")
        .says("sampled"),
        Case::new(
            "plan-observer-unknown",
            "simulate {dir}/d.toml --out {dir}/s",
            2,
        )
        .file(
            "d.toml",
            shipped_design("y7-observer.toml")
                .replace("observer = \"lqe-nominal\"", "observer = \"kalman\""),
        )
        .says("d.toml:")
        .says("controller.observer")
        .says("expected \"lqe-nominal\" or \"lmi\"")
        .leaves_no("s"),
        Case::new(
            "plan-observer-decay-negative",
            "simulate {dir}/d.toml --out {dir}/s",
            2,
        )
        .file(
            "d.toml",
            shipped_design("y7-observer-lmi.toml")
                .replace("observer_decay = 20.0", "observer_decay = -5.0"),
        )
        .says("controller.observer_decay")
        .says("expected a finite number > 0")
        .leaves_no("s"),
        Case::new(
            "plan-observer-decay-nan",
            "simulate {dir}/d.toml --out {dir}/s",
            2,
        )
        .file(
            "d.toml",
            shipped_design("y7-observer-lmi.toml")
                .replace("observer_decay = 20.0", "observer_decay = nan"),
        )
        .says("controller.observer_decay")
        .says("expected a finite number > 0")
        .leaves_no("s"),
        Case::new(
            "plan-observer-decay-infeasible",
            "simulate {dir}/d.toml --out {dir}/s",
            2,
        )
        .file(
            "d.toml",
            // The grid LMIs of the thesis region are feasible up to 64.56 1/s
            // (docs/models.md 4.6): 1000 1/s is not.
            shipped_design("y7-observer-lmi.toml")
                .replace("observer_decay = 20.0", "observer_decay = 1000.0"),
        )
        .says("controller.observer_decay")
        .says("expected a smaller observer_decay")
        .leaves_no("s"),
        Case::new(
            "plan-observer-decay-above-the-sampling-rate",
            "simulate {dir}/d.toml --out {dir}/s",
            2,
        )
        .file(
            "d.toml",
            shipped_design("y7-observer-lmi.toml")
                .replace("observer_decay = 20.0", "observer_decay = 1e300"),
        )
        .says("controller.observer_decay")
        .says("expected at most 1 / control_period = 10000 1/s")
        .leaves_no("s"),
        Case::new(
            "plan-observer-region-outside-workspace",
            "simulate {dir}/d.toml --out {dir}/s",
            2,
        )
        .file(
            "d.toml",
            shipped_design("y7-observer-lmi.toml")
                .replace("observer_region = 0.06", "observer_region = 0.5"),
        )
        .says("controller.observer_region")
        .says("expected a smaller observer_region")
        .leaves_no("s"),
        Case::new(
            "plan-observer-decay-without-lmi",
            "simulate {dir}/d.toml --out {dir}/s",
            2,
        )
        .file(
            "d.toml",
            shipped_design("y7-observer.toml").replace(
                "observer = \"lqe-nominal\"",
                "observer = \"lqe-nominal\"\nobserver_decay = 20.0",
            ),
        )
        .says("controller.observer_decay")
        .says("observer = \"lmi\"")
        .leaves_no("s"),
        Case::new(
            "plan-crank-law-without-crank-task",
            "simulate {dir}/d.toml --out {dir}/s",
            2,
        )
        .file(
            "d.toml",
            shipped_design("t3-crank.toml").replace("kind = \"crank\"", "kind = \"set-point\""),
        )
        .says("controller.law")
        .says("kind = \"crank\""),
        Case::new(
            "plan-crank-unknown-feedback",
            "simulate {dir}/d.toml --out {dir}/s",
            2,
        )
        .file(
            "d.toml",
            shipped_design("t3-crank.toml").replace("feedback = \"all\"", "feedback = \"some\""),
        )
        .says("task.feedback")
        .says("\"crank-angle\""),
        // A set point is checked for reachability before the run, with its distance.
        Case::new(
            "plan-tendon-set-point-unreachable",
            "simulate {dir}/d.toml --out {dir}/s",
            2,
        )
        .file(
            "d.toml",
            shipped_design("y13-step.toml")
                .replace("target = [0.01, 0.0]", "target = [0.07, 0.03]"),
        )
        .says("trajectory.target")
        .says("not reachable")
        .says("0.01414 m outside")
        .leaves_no("s"),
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
