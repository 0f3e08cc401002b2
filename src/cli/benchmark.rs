//! `fwmav benchmark`.

use fwmav::{benchmark, dist};
use std::path::PathBuf;

/// Fly every law on every plumbing through the same seeded Monte-Carlo scenarios on both
/// plants and report the statistics (see docs/results.md).
#[derive(clap::Args)]
pub struct Args {
    /// Directory for spec.toml, runs.csv, summary.csv, pairs.csv and the plots.
    #[arg(long, default_value = "results/benchmark")]
    out: PathBuf,
    /// Scenarios per plant.
    #[arg(long, default_value_t = 200, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    scenarios: u32,
    /// Seed of the scenarios.
    #[arg(long, default_value_t = 2026)]
    seed: u64,
    /// Worker threads (default: all cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Skip the box plots.
    #[arg(long)]
    no_plots: bool,
    /// Skip the table of RMSE against the communication step.
    #[arg(long)]
    no_steps: bool,
    /// Directory of the packaged FMUs.
    #[arg(long, default_value = "dist")]
    dist: PathBuf,
}

impl Args {
    pub fn run(self) -> anyhow::Result<()> {
        let jobs = super::jobs_or_cores(self.jobs)?;
        dist::ensure(&self.dist)?;
        let opts = benchmark::Options {
            out: self.out,
            scenarios: self.scenarios as usize,
            seed: self.seed,
            jobs,
            plots: !self.no_plots,
            progress: super::progress(),
            steps: !self.no_steps,
        };
        benchmark::run(&self.dist, &opts)
    }
}
