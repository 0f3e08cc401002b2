//! `fwmav`: builds and packages the FMUs, and runs the project's experiments on them. Each
//! subcommand's arguments and work are in `cli/`; this only dispatches.

mod cli;

use clap::{Parser, Subcommand};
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
    Dist(cli::dist::Args),
    Paper(cli::paper::Args),
    Identify(cli::identify::Args),
    Sweep(cli::sweep::Args),
    Benchmark(cli::benchmark::Args),
    Describe(cli::describe::Args),
}

fn main() -> ExitCode {
    // Rust ignores SIGPIPE, which turns a closed pipe into a panic at the next print.
    unsafe { libc::signal(libc::SIGPIPE, libc::SIG_DFL) };
    cli::log::install();
    let result = match Cli::parse().command {
        Command::Dist(args) => args.run(),
        Command::Paper(args) => args.run(),
        Command::Identify(args) => args.run(),
        Command::Sweep(args) => args.run(),
        Command::Benchmark(args) => args.run(),
        Command::Describe(args) => args.run(),
    };
    cli::log::report_repeats();
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            // The whole chain: what failed and, after each ':', why.
            eprintln!("fwmav: error: {error:#}");
            ExitCode::FAILURE
        }
    }
}
