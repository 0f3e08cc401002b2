//! The `fwmav` subcommands: each module holds one's arguments and what it does with them,
//! on top of the library (`fwmav::paper`, `fwmav::sweep`, ...).

pub mod benchmark;
pub mod describe;
pub mod dist;
pub mod identify;
pub mod log;
pub mod paper;
pub mod sweep;

/// `--jobs`, or every core.
fn jobs_or_cores(jobs: Option<usize>) -> anyhow::Result<usize> {
    match jobs {
        Some(0) => Err(anyhow::anyhow!("--jobs must be at least 1")),
        Some(n) => Ok(n),
        None => Ok(std::thread::available_parallelism().map_or(1, |n| n.get())),
    }
}

/// Whether to draw progress bars: only for a person at a terminal.
fn progress() -> bool {
    std::io::IsTerminal::is_terminal(&std::io::stderr())
}
