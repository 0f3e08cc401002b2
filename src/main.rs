//! `fwmav`: builds and packages the FMUs, and runs the project's experiments on them.

use clap::{Parser, Subcommand};
use fwmav::{describe, dist};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "fwmav",
    version,
    about = "Four-wing flapping-wing MAV FMUs: package, identify, control"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Build the shared objects and write dist/FWMAVPlant.fmu and dist/FWMAVController.fmu.
    Dist {
        /// Directory for the .fmu files.
        #[arg(long, default_value = "dist")]
        out: PathBuf,
        /// Also package the layer's test FMU FWMAVTrivial.fmu (for tests and benchmarks).
        #[arg(long)]
        trivial: bool,
    },
    /// Write modelDescription/<id>.xml and <id>.h from the variable tables (or --check them).
    Describe {
        #[arg(long, default_value = "modelDescription")]
        out: PathBuf,
        /// Exit non-zero if the files differ from what the code generates, instead of writing.
        #[arg(long)]
        check: bool,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Dist { out, trivial } => dist::run(&out, trivial),
        Command::Describe { out, check } => describe::run(&out, check),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("fwmav: error: {message}");
            ExitCode::FAILURE
        }
    }
}
