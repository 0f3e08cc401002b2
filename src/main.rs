//! `fwmav`: builds and packages the FMUs, and runs the project's experiments on them.

use anyhow::anyhow;
use clap::{Parser, Subcommand};
use fwmav::paper::{self, Column, PlantKind, ReferenceSource};
use fwmav::platform::Platform;
use fwmav::{describe, dist, identify};
use mav_control::{Law, Plumbing};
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
    /// Build the binaries and write dist/FWMAVPlant.fmu and dist/FWMAVController.fmu.
    Dist {
        /// Directory for the .fmu files.
        #[arg(long, default_value = "dist")]
        out: PathBuf,
        /// Also package the layer's test FMU FWMAVTrivial.fmu (linux64 only; for tests and
        /// benchmarks).
        #[arg(long)]
        trivial: bool,
        /// Platforms to build, comma-separated [default: every one whose toolchain is here;
        /// scripts/toolchains installs those of win64 and darwin64].
        #[arg(long, value_delimiter = ',', value_enum)]
        platforms: Option<Vec<Platform>>,
    },
    /// Run the paper's closed-loop experiment on the packaged FMUs (building them if needed).
    Paper {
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
    },
    /// Identify the Takagi-Sugeno fuzzy model of the plant from simulated data (the paper's
    /// first half) and write results/identification/.
    Identify {
        /// A TOML file of settings (see `fwmav identify --print-config`); defaults otherwise.
        #[arg(long)]
        config: Option<PathBuf>,
        /// Print the default settings as TOML and exit.
        #[arg(long)]
        print_config: bool,
        #[arg(long, default_value = "results/identification")]
        out: PathBuf,
        /// Also write the TS model as the plant FMU's default (fmu-plant/resources/).
        #[arg(long)]
        install: bool,
        #[arg(long)]
        no_plots: bool,
    },
    /// Run a sweep of closed-loop runs from a TOML spec, in parallel, resumable.
    Sweep {
        /// The spec (see examples/*.toml and docs/sweeps.md).
        spec: PathBuf,
        #[arg(long)]
        out: PathBuf,
        /// Worker threads (default: all cores).
        #[arg(long)]
        jobs: Option<usize>,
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
    },
    /// Fly every law on every plumbing through the same seeded Monte-Carlo scenarios on both
    /// plants and report the statistics (see docs/results.md).
    Benchmark {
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
    },
    /// Write modelDescription/<id>.xml and <id>.h and docs/interface.md from the variable
    /// tables (or --check them).
    Describe {
        /// The workspace root, which holds modelDescription/ and docs/.
        #[arg(long, default_value = ".")]
        root: PathBuf,
        /// Exit non-zero if the files differ from what the code generates, instead of writing.
        #[arg(long)]
        check: bool,
    },
}

/// Prints the FMUs' warnings and errors, which reach fwmav through the fmi crate's logger; what
/// the master holds goes into the error of the call it explains instead (or comes back later).
struct StderrLog;

impl log::Log for StderrLog {
    fn enabled(&self, m: &log::Metadata) -> bool {
        m.level() <= log::Level::Warn
    }
    fn log(&self, record: &log::Record) {
        if fwmav::master::hold(record) {
            return;
        }
        if self.enabled(record.metadata()) {
            eprintln!(
                "fwmav: {}: {}",
                record.level().as_str().to_lowercase(),
                record.args()
            );
        }
    }
    fn flush(&self) {}
}

static LOGGER: StderrLog = StderrLog;

/// `--jobs`, or every core.
fn jobs_or_cores(jobs: Option<usize>) -> anyhow::Result<usize> {
    match jobs {
        Some(0) => Err(anyhow!("--jobs must be at least 1")),
        Some(n) => Ok(n),
        None => Ok(std::thread::available_parallelism().map_or(1, |n| n.get())),
    }
}

fn main() -> ExitCode {
    // Rust ignores SIGPIPE, which turns a closed pipe into a panic at the next print.
    unsafe { libc::signal(libc::SIGPIPE, libc::SIG_DFL) };
    let _ = log::set_logger(&LOGGER).map(|()| log::set_max_level(log::LevelFilter::Warn));
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Dist {
            out,
            trivial,
            platforms,
        } => dist::run(&out, trivial, platforms.as_deref()),
        Command::Describe { root, check } => describe::run(&root, check),
        Command::Benchmark {
            out,
            scenarios,
            seed,
            jobs,
            no_plots,
            no_steps,
            dist: dist_dir,
        } => (|| {
            let jobs = jobs_or_cores(jobs)?;
            dist::ensure(&dist_dir)?;
            let opts = fwmav::benchmark::Options {
                out,
                scenarios: scenarios as usize,
                seed,
                jobs,
                plots: !no_plots,
                progress: std::io::IsTerminal::is_terminal(&std::io::stderr()),
                steps: !no_steps,
            };
            fwmav::benchmark::run(&dist_dir, &opts)
        })(),
        Command::Sweep {
            spec,
            out,
            jobs,
            no_plots,
            dist: dist_dir,
            no_build,
            runs,
            plan,
            summarize,
        } => (|| {
            let shipped = fwmav::fmus::plant_and_controller();
            let spec = fwmav::sweep::spec::Spec::load(
                &spec,
                &shipped.plant.description,
                &shipped.controller.description,
            )?;
            if plan {
                return fwmav::sweep::plan(&spec, &out);
            }
            if summarize {
                return fwmav::sweep::finish(&spec, &out, !no_plots);
            }
            let runs = runs
                .map(|list| fwmav::sweep::parse_runs(&list, spec.runs.len()))
                .transpose()?;
            if !no_build {
                dist::ensure(&dist_dir)?;
            }
            let jobs = jobs_or_cores(jobs)?;
            let opts = fwmav::sweep::Options {
                out,
                jobs,
                plots: !no_plots,
                progress: std::io::IsTerminal::is_terminal(&std::io::stderr()),
                runs,
                summarize: true,
            };
            fwmav::sweep::run(&spec, &dist_dir, &opts)
        })(),
        Command::Identify {
            config,
            print_config,
            out,
            install,
            no_plots,
        } => (|| {
            if print_config {
                let text = toml::to_string(&identify::config::Config::default())?;
                print!("{text}");
                return Ok(());
            }
            let config = match config {
                Some(path) => identify::config::Config::load(&path)?,
                None => identify::config::Config::default(),
            };
            identify::run(&config, &out, install, !no_plots)
        })(),
        Command::Paper {
            out,
            reference,
            reference_csv,
            law,
            plumbing,
            seeds,
            jobs,
            plant,
            duration,
            no_plots,
            dist: dist_dir,
        } => (|| {
            if !(duration.is_finite() && duration >= paper::STEP) {
                return Err(anyhow!(
                    "--duration {duration} must be at least one step ({} s)",
                    paper::STEP
                ));
            }
            let references = match (reference, reference_csv) {
                (_, Some(csv)) => vec![ReferenceSource::from_csv(&csv)?],
                (Some(k), None) => vec![ReferenceSource::Paper(k as usize)],
                (None, None) => (1..=6).map(ReferenceSource::Paper).collect(),
            };
            let columns: Vec<Column> = Column::ALL
                .into_iter()
                .filter(|c| law.is_none_or(|l| c.law == l))
                .filter(|c| plumbing.is_none_or(|p| c.plumbing == p))
                .collect();
            if columns.is_empty() {
                return Err(anyhow!(
                    "the paper table has no column for {} on {}: its columns are {}",
                    law.map_or("any law".into(), |l| l.to_string()),
                    plumbing.map_or("any plumbing".into(), |p| p.to_string()),
                    Column::ALL
                        .map(|c| format!("{}/{}", c.law, c.plumbing))
                        .join(", ")
                ));
            }
            let jobs = jobs_or_cores(jobs)?;
            dist::ensure(&dist_dir)?;
            let setup = paper::Setup {
                dist: dist_dir,
                duration,
            };
            let opts = paper::Options {
                out,
                references,
                columns,
                plants: plant.map_or(PlantKind::ALL.to_vec(), |p| vec![p]),
                ranks: seeds.map_or(usize::MAX, usize::from),
                plots: !no_plots,
                jobs,
            };
            paper::run(&setup, &opts)
        })(),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("fwmav: error: {message:#}");
            ExitCode::FAILURE
        }
    }
}
