//! Command-line front end. Each subcommand lives in its own file; this file parses arguments
//! and turns errors into messages and exit codes.

mod check;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Certified nonprehensile two-palm manipulation.
///
/// twopalm reads a task (a convex part, the friction at each palm, a start and a goal resting
/// edge) and decides everything about it in exact arithmetic. Lengths are millimetres and angles
/// degrees.
#[derive(Debug, Parser)]
#[command(name = "twopalm", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Validate a task file and describe its part: area, centroid, and which edges it can rest
    /// on, with each edge's tipping margin.
    Check {
        /// The task file (JSON), e.g. fixtures/figure4.json.
        task: PathBuf,
        /// Print the report as JSON instead of text.
        #[arg(long)]
        json: bool,
    },
}

/// Runs the command line and returns the process exit code: 0 on success, 1 when the input is
/// bad or the work fails, 2 on a usage error.
pub(crate) fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Check { task, json } => check::run(&task, json),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}
