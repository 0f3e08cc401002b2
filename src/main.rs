//! `fwmav`: builds and packages the FMUs, and runs the project's experiments on them.

use clap::{Parser, Subcommand};
use fwmav::paper::{self, Algorithm, PlantKind, ReferenceSource};
use fwmav::platform::Platform;
use fwmav::{describe, dist, identify, master::Fmu};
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
        /// Only this controller.
        #[arg(long, value_enum)]
        controller: Option<Algorithm>,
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
        /// The spec (see examples/ and the README).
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

/// Prints the FMUs' warnings and errors, which reach fwmav through the fmi crate's logger.
struct StderrLog;

impl log::Log for StderrLog {
    fn enabled(&self, m: &log::Metadata) -> bool {
        m.level() <= log::Level::Warn
    }
    fn log(&self, record: &log::Record) {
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
        Command::Describe { out, check } => describe::run(&out, check),
        Command::Sweep {
            spec,
            out,
            jobs,
            no_plots,
            dist: dist_dir,
        } => (|| {
            let shipped = fwmav::fmus::shipped();
            let spec = fwmav::sweep::spec::Spec::load(
                &spec,
                &shipped[0].description,
                &shipped[1].description,
            )?;
            dist::ensure(&dist_dir)?;
            let jobs =
                jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
            if jobs == 0 {
                return Err("--jobs must be at least 1".into());
            }
            let opts = fwmav::sweep::Options {
                out,
                jobs,
                plots: !no_plots,
                progress: std::io::IsTerminal::is_terminal(&std::io::stderr()),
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
                let text = toml::to_string(&identify::config::Config::default())
                    .map_err(|e| e.to_string())?;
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
            controller,
            plant,
            duration,
            no_plots,
            dist: dist_dir,
        } => (|| {
            if !(duration.is_finite() && duration >= paper::STEP) {
                return Err(format!(
                    "--duration {duration} must be at least one step ({} s)",
                    paper::STEP
                ));
            }
            let references = match (reference, reference_csv) {
                (_, Some(csv)) => vec![ReferenceSource::from_csv(&csv)?],
                (Some(k), None) => vec![ReferenceSource::Paper(k as usize)],
                (None, None) => (1..=6).map(ReferenceSource::Paper).collect(),
            };
            dist::ensure(&dist_dir)?;
            let setup = paper::Setup {
                plant: Fmu::load(&dist_dir.join("FWMAVPlant.fmu"))?,
                controller: Fmu::load(&dist_dir.join("FWMAVController.fmu"))?,
                duration,
            };
            let opts = paper::Options {
                out,
                references,
                algorithms: controller.map_or(Algorithm::ALL.to_vec(), |a| vec![a]),
                plants: plant.map_or(PlantKind::ALL.to_vec(), |p| vec![p]),
                duration,
                plots: !no_plots,
            };
            paper::run(&setup, &opts)
        })(),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("fwmav: error: {message}");
            ExitCode::FAILURE
        }
    }
}
