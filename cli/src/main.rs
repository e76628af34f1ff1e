//! `agon`: design, verify and report controllers for natural mechanical systems.
//!
//! A thin front end: it parses arguments, loads design files, calls the library
//! crates and maps outcomes to exit codes (0 = all checked holds, 1 = a property
//! fails, 2 = bad input or internal error, 3 = `agon report` wrote its folder but a
//! stage of it failed).

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod commands;

/// Exit code for bad input or an internal error.
const EXIT_BAD_INPUT: u8 = 2;

/// Exit code of `agon report` when a stage failed: the folder was written, with the
/// failed stage's section saying why.
const EXIT_STAGE_FAILED: u8 = 3;

#[derive(Debug, Parser)]
#[command(
    name = "agon",
    version,
    about = "Design, verify and report controllers for robot arms and tendon-driven positioners"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Inspect models.
    Plant {
        #[command(subcommand)]
        command: PlantCommand,
    },
    /// Run a design (default: the built-in thesis rig) and write a report folder.
    Report(commands::report::ReportArgs),
    /// Every experiment row of the papers from the shipped designs: paper vs ours
    /// (exit 1 when a row does not come out as expected).
    Reproduce(commands::reproduce::ReproduceArgs),
    /// Write a commented design file to start from (a shipped design, by name).
    Init(commands::init::InitArgs),
    /// Run a design's closed loop (default: the built-in thesis rig) and write its
    /// samples (timeseries.csv), summary (summary.json) and figures.
    Simulate(commands::simulate::SimulateArgs),
    /// Observer gain tables.
    Observer(commands::observer::ObserverArgs),
    /// Solve A^T X + X A - (X B + S) R^-1 (B^T X + S^T) + Q = 0 (or the G form).
    Care(commands::linear::LinearArgs),
    /// Solve the discrete-time algebraic Riccati equation.
    Dare(commands::linear::LinearArgs),
    /// Continuous-time LQR gain K (u = -K x).
    Lqr(commands::linear::LinearArgs),
    /// Discrete-time LQR gain.
    Dlqr(commands::linear::LinearArgs),
    /// Continuous-time Kalman-Bucy estimator gain L.
    Lqe(commands::linear::LinearArgs),
    /// Discrete-time Kalman predictor gain L.
    Dlqe(commands::linear::LinearArgs),
    /// Pole placement: K with eig(A - B K) = poles.
    Place(commands::linear::LinearArgs),
    /// Linear matrix inequalities from a JSON file, solved by Clarabel (exit 1 when not
    /// shown feasible, e.g. infeasible).
    Lmi(commands::lmi::LmiArgs),
    /// Static torque allocation r W(q) T = w with T_min <= T <= T_max (one case or a timed batch).
    Allocate(commands::allocate::AllocateArgs),
    /// The wrench-feasible workspace of a design: CSV grid and PNG map.
    Workspace(commands::workspace::WorkspaceArgs),
    /// Check properties (mass matrix, skew symmetry, identities, Lyapunov decrease,
    /// torque, tension and voltage bounds, feasibility) over sampled regions; exit 1 with a
    /// counterexample when one fails.
    Verify(commands::verify::VerifyArgs),
    /// Gain tables.
    Gains {
        #[command(subcommand)]
        command: commands::gains::GainsCommand,
    },
}

#[derive(Debug, Subcommand)]
enum PlantCommand {
    /// Print M, C, g, Mdot, h and J of a model at one state.
    Eval(commands::plant_eval::EvalArgs),
}

/// An outcome of a command: success, or a failed property (exit 1).
#[derive(Debug)]
pub enum Outcome {
    /// Everything checked holds.
    Ok,
    /// A property fails; the counterexample was printed.
    PropertyFails,
    /// A stage of a report failed (exit 3); the report says which and why.
    StageFailed,
}

/// The argument list with every `--flag -3` (a value that is a negative number or a
/// list starting with one, e.g. `--q -0.1,0`) joined into `--flag=-3`, so that clap
/// reads it as the flag's value rather than as an unknown flag. agon has no short
/// flags made of digits, so nothing else is affected.
fn join_negative_values(args: Vec<std::ffi::OsString>) -> Vec<std::ffi::OsString> {
    let mut out: Vec<std::ffi::OsString> = Vec::with_capacity(args.len());
    let mut it = args.into_iter().peekable();
    while let Some(a) = it.next() {
        let is_long = a
            .to_str()
            .is_some_and(|s| s.starts_with("--") && s.len() > 2 && !s.contains('='));
        let next_negative = it.peek().and_then(|n| n.to_str()).is_some_and(|n| {
            let mut c = n.chars();
            c.next() == Some('-') && c.next().is_some_and(|d| d.is_ascii_digit() || d == '.')
        });
        if is_long && next_negative {
            let mut joined = a;
            joined.push("=");
            if let Some(v) = it.next() {
                joined.push(v);
            }
            out.push(joined);
        } else {
            out.push(a);
        }
    }
    out
}

/// A clap error as the README's one line (without the `agon: error: ` prefix): the
/// message, its tip if any, and where to look for help.
fn clap_one_line(e: &clap::Error) -> String {
    use clap::error::ErrorKind;
    if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
        return "a command is required (plant, report, observer, care, dare, lqr, dlqr, lqe, dlqe, place, lmi, allocate, workspace, verify, gains); see agon --help".into();
    }
    let text = e.to_string();
    let mut lines = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .peekable();
    let mut first = lines
        .next()
        .unwrap_or("invalid arguments")
        .trim_start_matches("error: ")
        .to_string();
    if first.ends_with(':') {
        // "the following required arguments were not provided:" and its list.
        let mut items = Vec::new();
        while let Some(l) = lines.next_if(|l| !l.starts_with("Usage:") && !l.starts_with("tip:")) {
            items.push(l);
        }
        first.push(' ');
        first.push_str(&items.join(", "));
    }
    let tip = lines
        .find_map(|l| l.strip_prefix("tip: "))
        .map(|t| format!(" ({t})"))
        .unwrap_or_default();
    format!("{first}{tip}; see agon --help")
}

/// An error and its causes on one line, each cause once: a cause whose text the
/// message already contains is not repeated, and ` (os error N)` is dropped.
fn one_line(e: &anyhow::Error) -> String {
    let mut msg = String::new();
    for cause in e.chain() {
        let c = cause.to_string();
        if msg.contains(&c) {
            continue;
        }
        if !msg.is_empty() {
            msg.push_str(": ");
        }
        msg.push_str(&c);
    }
    while let Some(i) = msg.find(" (os error ") {
        let end = msg[i..].find(')').map_or(msg.len(), |j| i + j + 1);
        msg.replace_range(i..end, "");
    }
    msg.replace(['\n', '\r'], " ")
}

/// On SIGINT, SIGTERM or SIGHUP: remove this run's staging folders, say so, and exit
/// with 128 + the signal number, as a shell reports a process killed by it.
fn install_signal_cleanup() {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) else {
        return;
    };
    std::thread::spawn(move || {
        if let Some(sig) = signals.forever().next() {
            agon_reports::abandon_staging();
            eprintln!("agon: interrupted by signal {sig}; no partial output was left");
            std::process::exit(128 + sig);
        }
    });
}

fn main() -> ExitCode {
    let args = join_negative_values(std::env::args_os().collect());
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help and --version: print as clap renders them, exit 0.
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            eprintln!("agon: error: {}", clap_one_line(&e));
            return ExitCode::from(EXIT_BAD_INPUT);
        }
    };
    install_signal_cleanup();
    let result = match cli.command {
        Command::Plant {
            command: PlantCommand::Eval(args),
        } => commands::plant_eval::run(&args),
        Command::Report(args) => commands::report::run(&args),
        Command::Simulate(args) => commands::simulate::run(&args),
        Command::Init(args) => commands::init::run(&args),
        Command::Reproduce(args) => commands::reproduce::run(&args),
        Command::Gains { command } => commands::gains::run(&command),
        Command::Observer(args) => commands::observer::run(&args),
        Command::Allocate(args) => commands::allocate::run(&args),
        Command::Workspace(args) => commands::workspace::run(&args),
        Command::Verify(args) => commands::verify::run(&args),
        Command::Lmi(args) => commands::lmi::run(&args),
        Command::Care(args) => commands::linear::run(commands::linear::Solver::Care, &args),
        Command::Dare(args) => commands::linear::run(commands::linear::Solver::Dare, &args),
        Command::Lqr(args) => commands::linear::run(commands::linear::Solver::Lqr, &args),
        Command::Dlqr(args) => commands::linear::run(commands::linear::Solver::Dlqr, &args),
        Command::Lqe(args) => commands::linear::run(commands::linear::Solver::Lqe, &args),
        Command::Dlqe(args) => commands::linear::run(commands::linear::Solver::Dlqe, &args),
        Command::Place(args) => commands::linear::run(commands::linear::Solver::Place, &args),
    };
    match result {
        Ok(Outcome::Ok) => ExitCode::SUCCESS,
        Ok(Outcome::PropertyFails) => ExitCode::from(1),
        Ok(Outcome::StageFailed) => ExitCode::from(EXIT_STAGE_FAILED),
        Err(e) => {
            eprintln!("agon: error: {}", one_line(&e));
            ExitCode::from(EXIT_BAD_INPUT)
        }
    }
}
