//! `posekit`: the command line tool of the posekit library.
//!
//! Exit codes: 0 on success (warnings included), 1 for an I/O error (a file that cannot be
//! read or written), 2 for bad input data or a bad command line.

mod convert;
mod eval;
mod info;
mod interrupt;
mod out;
mod pgo;
mod plot;
mod table;
mod traj;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// posekit: rotations and poses in 3D, converted exactly; trajectories evaluated.
#[derive(Debug, Parser)]
#[command(name = "posekit", version, propagate_version = true, after_help = EXIT_CODES)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

const EXIT_CODES: &str = "\
Exit status: 0 on success (also with warnings), 1 if a file cannot be read or written,
2 for bad input data (the message names the file and line) or a bad command line.";

/// The subcommands.
#[derive(Debug, Subcommand)]
enum Command {
    /// Convert rotations between representations, or poses between file formats (TUM,
    /// KITTI, g2o, pose:REPR tables), one per line.
    Convert(convert::ConvertArgs),
    /// Trajectory error of estimates against a reference: evo's evo_ape / evo_rpe, the
    /// KITTI odometry metric.
    Eval(eval::EvalArgs),
    /// What a pose file holds: format, counts, time span; g2o: connectivity, objectives.
    Info(info::InfoArgs),
    /// Optimize a pose graph (g2o): costs, iterations and time per phase, the optimized
    /// graph, a picture of the trajectory before and after.
    Pgo(pgo::PgoArgs),
    /// Compare the results files of several `posekit eval` runs, as evo's evo_res.
    Res(eval::res::ResArgs),
}

/// Why a command failed; decides the exit code.
#[derive(Debug)]
pub enum Failure {
    /// Bad input data (exit code 2, like a bad command line).
    Input(String),
    /// A file or stream that could not be read or written (exit code 1).
    Io(String),
    /// Standard output was closed by its reader (`posekit … | head`): stop quietly.
    BrokenPipe,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    interrupt::install();
    let result = match &cli.command {
        Command::Convert(args) => convert::run(args),
        Command::Eval(args) => eval::run(args),
        Command::Info(args) => info::run(args),
        Command::Pgo(args) => pgo::run(args),
        Command::Res(args) => eval::res::run(args),
    };
    match result {
        Ok(()) | Err(Failure::BrokenPipe) => ExitCode::SUCCESS,
        Err(Failure::Input(message)) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
        Err(Failure::Io(message)) => {
            eprintln!("error: {message}");
            ExitCode::from(1)
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn cli_is_well_formed() {
        use clap::CommandFactory;
        super::Cli::command().debug_assert();
    }
}
