//! `fwmav describe`.

use std::path::PathBuf;

/// Write modelDescription/<id>.xml and <id>.h and docs/interface.md from the variable
/// tables (or --check them).
#[derive(clap::Args)]
pub struct Args {
    /// The workspace root, which holds modelDescription/ and docs/.
    #[arg(long, default_value = ".")]
    root: PathBuf,
    /// Exit non-zero if the files differ from what the code generates, instead of writing.
    #[arg(long)]
    check: bool,
}

impl Args {
    pub fn run(self) -> anyhow::Result<()> {
        fwmav::describe::run(&self.root, self.check)
    }
}
