//! `fwmav paper`.

use anyhow::anyhow;
use fwmav::dist;
use fwmav::paper::{self, Column, PlantKind, ReferenceSource};
use mav_control::{Law, Plumbing};
use std::path::PathBuf;

/// Run the paper's closed-loop experiment on the packaged FMUs (building them if needed).
#[derive(clap::Args)]
pub struct Args {
    /// Directory for rmse.csv, runs/*.csv and the plots.
    #[arg(long, default_value = "results/paper")]
    out: PathBuf,
    /// Only this paper reference (1 constant, 2 sine, 3 square, 4-6 steps).
    #[arg(long, value_parser = clap::value_parser!(u8).range(1..=6))]
    reference: Option<u8>,
    /// An external reference instead: a CSV file of `t,z` rows (s, m), interpolated linearly.
    #[arg(long, conflicts_with = "reference")]
    reference_csv: Option<PathBuf>,
    /// Only this law (adaptive_fuzzy, pid, fixed_fuzzy, adrc, paper_fuzzy).
    #[arg(long, value_parser = Law::from_slug)]
    law: Option<Law>,
    /// Only this plumbing (plain, shared).
    #[arg(long, value_parser = Plumbing::from_slug)]
    plumbing: Option<Plumbing>,
    /// Fly this many of each law's seeded tunes (1 = the shipped gains only, no seed
    /// spread; default: all).
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..))]
    seeds: Option<u16>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Only this plant.
    #[arg(long, value_enum)]
    plant: Option<PlantKind>,
    /// Length of every run, s.
    #[arg(long, default_value_t = 40.0)]
    duration: f64,
    /// Skip the PNG plots.
    #[arg(long)]
    no_plots: bool,
    /// Directory of the packaged FMUs.
    #[arg(long, default_value = "dist")]
    dist: PathBuf,
}

impl Args {
    pub fn run(self) -> anyhow::Result<()> {
        if !(self.duration.is_finite() && self.duration >= paper::STEP) {
            return Err(anyhow!(
                "--duration {} must be at least one step ({} s)",
                self.duration,
                paper::STEP
            ));
        }
        let references = match (self.reference, &self.reference_csv) {
            (_, Some(csv)) => vec![ReferenceSource::from_csv(csv)?],
            (Some(k), None) => vec![ReferenceSource::Paper(k as usize)],
            (None, None) => (1..=6).map(ReferenceSource::Paper).collect(),
        };
        let columns = self.columns()?;
        let jobs = super::jobs_or_cores(self.jobs)?;
        dist::ensure(&self.dist)?;
        let setup = paper::Setup {
            dist: self.dist,
            duration: self.duration,
        };
        let opts = paper::Options {
            out: self.out,
            references,
            columns,
            plants: self.plant.map_or(PlantKind::ALL.to_vec(), |p| vec![p]),
            ranks: self.seeds.map_or(usize::MAX, usize::from),
            plots: !self.no_plots,
            jobs,
        };
        paper::run(&setup, &opts)
    }

    /// The table's columns that --law and --plumbing leave; none is an error.
    fn columns(&self) -> anyhow::Result<Vec<Column>> {
        let columns: Vec<Column> = Column::ALL
            .into_iter()
            .filter(|c| self.law.is_none_or(|l| c.law == l))
            .filter(|c| self.plumbing.is_none_or(|p| c.plumbing == p))
            .collect();
        if columns.is_empty() {
            return Err(anyhow!(
                "the paper table has no column for {} on {}: its columns are {}",
                self.law.map_or("any law".into(), |l| l.to_string()),
                self.plumbing
                    .map_or("any plumbing".into(), |p| p.to_string()),
                Column::ALL
                    .map(|c| format!("{}/{}", c.law, c.plumbing))
                    .join(", ")
            ));
        }
        Ok(columns)
    }
}
