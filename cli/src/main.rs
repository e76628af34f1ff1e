//! `agon`: design, verify and report controllers for natural mechanical systems.
//!
//! A thin front end: it parses arguments, loads design files, calls the library
//! crates and maps outcomes to exit codes (0 = all checked holds, 1 = a property
//! fails, 2 = bad input or internal error).

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod commands;

/// Exit code for bad input or an internal error.
const EXIT_BAD_INPUT: u8 = 2;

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
    /// Static torque allocation r W(q) T = w with T_min <= T <= T_max (one case or a timed batch).
    Allocate(commands::allocate::AllocateArgs),
    /// The wrench-feasible workspace of a design: CSV grid and PNG map.
    Workspace(commands::workspace::WorkspaceArgs),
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
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { EXIT_BAD_INPUT } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let result = match cli.command {
        Command::Plant {
            command: PlantCommand::Eval(args),
        } => commands::plant_eval::run(&args),
        Command::Report(args) => commands::report::run(&args),
        Command::Gains { command } => commands::gains::run(&command),
        Command::Observer(args) => commands::observer::run(&args),
        Command::Allocate(args) => commands::allocate::run(&args),
        Command::Workspace(args) => commands::workspace::run(&args),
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
        Err(e) => {
            eprintln!("agon: error: {e:#}");
            ExitCode::from(EXIT_BAD_INPUT)
        }
    }
}
