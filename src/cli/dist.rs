//! `fwmav dist`.

use fwmav::platform::Platform;
use std::path::PathBuf;

/// Build the binaries and write dist/FWMAVPlant.fmu and dist/FWMAVController.fmu.
#[derive(clap::Args)]
pub struct Args {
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
}

impl Args {
    pub fn run(self) -> anyhow::Result<()> {
        fwmav::dist::run(&self.out, self.trivial, self.platforms.as_deref())
    }
}
