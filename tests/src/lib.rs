//! Workspace-level integration tests live in `tests/tests/`; this crate holds what
//! they share: [`cli`], a harness that runs the `agon` binary on bad or edge input
//! and checks the exit-code and message contract of the README; and [`report_check`],
//! which checks a written report folder (figures, tables) as a reviewer receives it.

pub mod cli;
pub mod report_check;
