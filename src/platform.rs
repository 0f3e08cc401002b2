//! The FMI 2.0 platforms an FMU carries a binary for: `binaries/<folder>/<modelIdentifier>.<ext>`.

use std::fmt;

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, clap::ValueEnum)]
pub enum Platform {
    /// Linux, x86-64: built by the host toolchain.
    Linux64,
    /// Windows, x86-64.
    Win64,
    /// macOS: one universal binary with x86-64 and arm64 in it (FMI 2.0 names one folder).
    Darwin64,
}

impl Platform {
    pub const ALL: [Platform; 3] = [Platform::Linux64, Platform::Win64, Platform::Darwin64];

    /// The folder under `binaries/` that FMI 2.0 names.
    pub fn folder(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
            Platform::Darwin64 => "darwin64",
        }
    }

    pub fn extension(self) -> &'static str {
        match self {
            Platform::Linux64 => "so",
            Platform::Win64 => "dll",
            Platform::Darwin64 => "dylib",
        }
    }

    /// The binary's path inside the .fmu.
    pub fn archive_path(self, model_identifier: &str) -> String {
        format!(
            "binaries/{}/{model_identifier}.{}",
            self.folder(),
            self.extension()
        )
    }

    /// The file name cargo gives the cdylib `lib` on this platform.
    pub fn cargo_file_name(self, lib: &str) -> String {
        match self {
            Platform::Win64 => format!("{lib}.dll"),
            _ => format!("lib{lib}.{}", self.extension()),
        }
    }

    /// The platform of an archive entry `binaries/<folder>/...`, if it is one of ours.
    pub fn of_archive_path(path: &str) -> Option<Platform> {
        let folder = path.strip_prefix("binaries/")?.split('/').next()?;
        Platform::ALL.into_iter().find(|p| p.folder() == folder)
    }
}

impl fmt::Display for Platform {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.folder())
    }
}

#[cfg(test)]
mod tests {
    use super::Platform;
    use clap::ValueEnum;

    #[test]
    fn command_line_names_are_the_fmi_folders() {
        for p in Platform::ALL {
            let name = p.to_possible_value().unwrap().get_name().to_owned();
            assert_eq!(name, p.folder());
            assert_eq!(Platform::from_str(&name, false), Ok(p));
        }
    }

    #[test]
    fn archive_paths_round_trip() {
        for p in Platform::ALL {
            let path = p.archive_path("FWMAVPlant");
            assert_eq!(Platform::of_archive_path(&path), Some(p), "{path}");
        }
        assert_eq!(
            Platform::archive_path(Platform::Darwin64, "X"),
            "binaries/darwin64/X.dylib"
        );
        assert_eq!(Platform::of_archive_path("binaries/win32/X.dll"), None);
        assert_eq!(Platform::of_archive_path("resources/x"), None);
    }
}
