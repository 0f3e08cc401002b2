//! `fwmav identify`.

use fwmav::identify::{self, config::Config};
use std::path::PathBuf;

/// Identify the Takagi-Sugeno fuzzy model of the plant from simulated data (the paper's
/// first half) and write results/identification/.
#[derive(clap::Args)]
pub struct Args {
    /// A TOML file of settings (see `fwmav identify --print-config`); defaults otherwise.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Print the default settings as TOML and exit.
    #[arg(long)]
    print_config: bool,
    /// Directory for the metrics, the models and the plots.
    #[arg(long, default_value = "results/identification")]
    out: PathBuf,
    /// Also write the TS model as the plant FMU's default (fmu-plant/resources/). The shipped
    /// one is `--config examples/identify/products.toml --install`.
    #[arg(long)]
    install: bool,
    /// Skip the PNG plots.
    #[arg(long)]
    no_plots: bool,
}

impl Args {
    pub fn run(self) -> anyhow::Result<()> {
        if self.print_config {
            print!("{}", toml::to_string(&Config::default())?);
            return Ok(());
        }
        let config = match &self.config {
            Some(path) => Config::load(path)?,
            None => Config::default(),
        };
        identify::run(&config, &self.out, self.install, !self.no_plots)
    }
}
