//! `fwmav sweep`.

use fwmav::sweep::{self, spec::Spec};
use fwmav::{dist, fmus};
use std::path::PathBuf;

/// Run a sweep of closed-loop runs from a TOML spec, in parallel, resumable.
#[derive(clap::Args)]
pub struct Args {
    /// The spec (see examples/*.toml and docs/sweeps.md).
    spec: PathBuf,
    /// Directory for runs.csv, summary.csv and the plots.
    #[arg(long)]
    out: PathBuf,
    /// Worker threads (default: all cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Skip the PNG plots.
    #[arg(long)]
    no_plots: bool,
    /// Directory of the packaged FMUs.
    #[arg(long, default_value = "dist")]
    dist: PathBuf,
    /// Use the .fmu files in --dist as they are: do not build or repackage them (a
    /// machine without the sources, such as a cluster worker).
    #[arg(long)]
    no_build: bool,
    /// Only these runs: positions in the spec's expansion order from 0, as `0-9,20`.
    /// They are added to runs.csv as usual, and no summary is written (see --summarize).
    #[arg(long, value_name = "LIST", conflicts_with_all = ["plan", "summarize"])]
    runs: Option<String>,
    /// Print (JSON lines) the runs still to do and what they need, after preparing
    /// runs.csv to take them as a run would; run nothing.
    #[arg(long, conflicts_with = "summarize")]
    plan: bool,
    /// Run nothing: write summary.csv (and the plots) from runs.csv, which must hold
    /// every run of the spec.
    #[arg(long)]
    summarize: bool,
}

impl Args {
    pub fn run(self) -> anyhow::Result<()> {
        let shipped = fmus::plant_and_controller();
        let spec = Spec::load(
            &self.spec,
            &shipped.plant.description,
            &shipped.controller.description,
        )?;
        if self.plan {
            return sweep::plan(&spec, &self.out);
        }
        if self.summarize {
            return sweep::finish(&spec, &self.out, !self.no_plots);
        }
        let runs = self
            .runs
            .map(|list| sweep::parse_runs(&list, spec.runs.len()))
            .transpose()?;
        if !self.no_build {
            dist::ensure(&self.dist)?;
        }
        let jobs = super::jobs_or_cores(self.jobs)?;
        let opts = sweep::Options {
            out: self.out,
            jobs,
            plots: !self.no_plots,
            progress: super::progress(),
            runs,
            summarize: true,
        };
        sweep::run(&spec, &self.dist, &opts)
    }
}
