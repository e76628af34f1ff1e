//! A setup's review: which scenarios to run for it, their runs and checks, and the
//! paper-vs-ours rows they give.

use agon_synth::Reference;
use serde::Serialize;

use crate::closed_loop::{check_run, LoopCheck};
use crate::error::Result;
use crate::experiments::{y1_comparison, PaperComparison, Y1_SETTLE_BAND};
use crate::run::{run_closed_loop, ClosedLoopRun};
use crate::setup::Setup;

/// One simulated scenario of a setup: the run and its checks.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scenario {
    /// File-name prefix of its figures (empty for the main scenario).
    pub slug: String,
    /// Heading.
    pub title: String,
    /// What differs from the setup and why it is shown.
    pub note: String,
    /// The run.
    pub run: ClosedLoopRun,
    /// Its checks.
    pub check: LoopCheck,
    /// The law's Lyapunov function along the run ([`crate::lyapunov_series`]).
    #[serde(skip)]
    pub lyapunov: crate::LyapunovSeries,
}

/// The runs of a setup and what they show.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Review {
    /// The setup's own run; its checks decide the exit status.
    pub main: Scenario,
    /// Further runs shown for comparison (e.g. the paper's start).
    pub extra: Vec<Scenario>,
    /// Paper-vs-ours rows.
    pub comparisons: Vec<PaperComparison>,
}

impl Review {
    /// Whether every property of the setup's own run holds.
    pub fn all_hold(&self) -> bool {
        self.main.check.all_hold()
    }
}

/// Runs `setup` (its law, allocation and integrator on its plant) and checks
/// torques, tensions, voltages and completion.
///
/// When the reference is a circle and the setup starts elsewhere than its centre,
/// the same setup is also run from rest at the centre: the 4 cm step that the
/// thesis's "converges in about 60 ms" implies ([Y97] 5.2, experiment Y1).
///
/// # Errors
/// The errors of [`run_closed_loop`], each with its source.
pub fn review(setup: &Setup) -> Result<Review> {
    let main_run = run_closed_loop(setup)?;
    let main = Scenario {
        slug: String::new(),
        title: "Design run".into(),
        note: format!(
            "The design as written: start at q0 = ({}, {}) m, qd0 = ({}, {}) m/s.",
            setup.q0[0], setup.q0[1], setup.qd0[0], setup.qd0[1]
        ),
        check: check_run(&main_run, Y1_SETTLE_BAND),
        lyapunov: crate::lyapunov_series(setup, &main_run)?,
        run: main_run,
    };
    let mut extra = Vec::new();
    if let Reference::Circle { center, .. } = setup.reference {
        let at_centre = (setup.q0[0] - center[0]).hypot(setup.q0[1] - center[1]) < 1e-12;
        if !at_centre {
            let mut step = setup.clone();
            step.q0 = center.to_vec();
            step.qd0 = vec![0.0; 2];
            let r = run_closed_loop(&step)?;
            extra.push(Scenario {
                slug: "step-start".into(),
                title: "Start at rest at the circle's centre (a radial step)".into(),
                note: "The thesis does not say where the workpiece starts; from the centre the first instant is a step of one radius, which is what its 60 ms convergence suggests. Shown to compare the transient and what the allocation does to the torques.".into(),
                check: check_run(&r, Y1_SETTLE_BAND),
                lyapunov: crate::lyapunov_series(&step, &r)?,
                run: r,
            });
        }
    }
    // Y1 is a circle experiment: a set point or another reference has no row of it.
    let comparisons = if matches!(setup.reference, Reference::Circle { .. }) {
        y1_comparison(&main.check, extra.first().map(|s| &s.check))
    } else {
        Vec::new()
    };
    Ok(Review {
        main,
        extra,
        comparisons,
    })
}
