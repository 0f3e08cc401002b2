//! The Windows and macOS binaries, built on Linux. rustup cannot fetch other targets' standard
//! libraries here, so Debian's Rust (`rustc-web`, `cargo-web`) builds std from Debian's source
//! of it (`rust-web-src`) with `-Zbuild-std`; mingw-w64 links the Windows DLLs and
//! cargo-zigbuild, with zig from PyPI, links both macOS architectures, which
//! [`crate::universal`] merges into one universal dylib per FMU. `scripts/toolchains` installs
//! all of it.
//!
//! std is built with `panic_unwind`, so the FMI layer's panic barrier (`catch_unwind`) holds in
//! these binaries as in the Linux one.

use crate::fmus::FmuSpec;
use crate::platform::Platform;
use anyhow::anyhow;
use std::path::{Path, PathBuf};
use std::process::Command;

const CARGO: &str = "/usr/bin/cargo";
const RUSTC: &str = "/usr/bin/rustc";
/// Where `rust-web-src` puts the standard library's source (`<sysroot>/lib/rustlib/src`).
const STD_SOURCE: &str = "/usr/lib/rustlib/src/rust/library/Cargo.toml";
const MINGW_LINKER: &str = "x86_64-w64-mingw32-gcc";
const WINDOWS_TARGET: &str = "x86_64-pc-windows-gnu";
/// The two macOS architectures, built as thin targets in one call and merged per FMU.
const MACOS_TARGETS: [&str; 2] = ["x86_64-apple-darwin", "aarch64-apple-darwin"];
/// The virtual environment `scripts/toolchains` makes for ziglang and cargo-zigbuild.
const TOOLCHAIN_VENV: &str = ".venv-toolchains";
const HINT: &str = "run scripts/toolchains to install the cross toolchains";

fn on_path(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|dir| dir.join(name))
        .find(|p| p.is_file())
}

/// cargo-zigbuild on PATH, or in the toolchain venv of this workspace.
fn zigbuild() -> Option<PathBuf> {
    on_path("cargo-zigbuild").or_else(|| {
        let venv = crate::dist::workspace_root()
            .join(TOOLCHAIN_VENV)
            .join("bin/cargo-zigbuild");
        venv.is_file().then_some(venv)
    })
}

/// Why `platform` cannot be built on this machine, or `None` when it can.
pub fn missing(platform: Platform) -> Option<String> {
    let mut absent = Vec::new();
    if platform != Platform::Linux64 {
        for file in [CARGO, RUSTC, STD_SOURCE] {
            if !Path::new(file).is_file() {
                absent.push(file.to_owned());
            }
        }
    }
    match platform {
        Platform::Linux64 => {}
        Platform::Win64 => {
            if on_path(MINGW_LINKER).is_none() {
                absent.push(MINGW_LINKER.to_owned());
            }
        }
        Platform::Darwin64 => match zigbuild() {
            None => absent.push("cargo-zigbuild".into()),
            Some(z) => {
                let dir = z.parent().unwrap_or(Path::new("."));
                if on_path("zig").is_none() && !dir.join("python-zig").is_file() {
                    absent.push("zig (PyPI ziglang)".into());
                }
            }
        },
    }
    (!absent.is_empty()).then(|| format!("it needs {} ({HINT})", absent.join(", ")))
}

/// The target directory cargo writes to.
pub fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| crate::dist::workspace_root().join("target"))
}

/// Builds the binaries of `specs` for `platform` (not linux64) in one cargo call; returns
/// each one's path, in the order of `specs`.
pub fn build(platform: Platform, specs: &[&FmuSpec]) -> anyhow::Result<Vec<PathBuf>> {
    if let Some(why) = missing(platform) {
        return Err(anyhow!("cannot build {platform}: {why}"));
    }
    let (mut cmd, targets): (Command, &[&str]) = match platform {
        Platform::Linux64 => return Err(anyhow!("linux64 is built by the host toolchain")),
        Platform::Win64 => {
            let mut cmd = Command::new(CARGO);
            cmd.env("CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER", MINGW_LINKER);
            (cmd, &[WINDOWS_TARGET])
        }
        Platform::Darwin64 => {
            let zigbuild = zigbuild().expect("checked by missing()");
            // cargo-zigbuild runs `python3 -m ziglang` when zig is not on PATH: the venv's.
            let mut path = vec![zigbuild.parent().unwrap_or(Path::new(".")).to_owned()];
            path.extend(std::env::split_paths(
                &std::env::var_os("PATH").unwrap_or_default(),
            ));
            let path = std::env::join_paths(path).map_err(|e| anyhow!("PATH: {e}"))?;
            let mut cmd = Command::new(&zigbuild);
            cmd.env("PATH", path);
            // zig would otherwise declare its own default (macOS 15) as the minimum.
            let (major, minor) = crate::binary_check::MACOS_MIN;
            cmd.env("MACOSX_DEPLOYMENT_TARGET", format!("{major}.{minor}"));
            // rustc strips Mach-O files with rust-objcopy, which Debian's Rust lacks; with
            // no debug info there is nothing to strip.
            cmd.env("CARGO_PROFILE_RELEASE_STRIP", "false");
            // The dylib's install name would otherwise be its path in target/.
            for arch in ["AARCH64", "X86_64"] {
                cmd.env(
                    format!("CARGO_TARGET_{arch}_APPLE_DARWIN_RUSTFLAGS"),
                    "-Zosx-rpath-install-name",
                );
            }
            (cmd, &MACOS_TARGETS)
        }
    };
    cmd.current_dir(crate::dist::workspace_root())
        .env("CARGO", CARGO)
        .env("RUSTC", RUSTC)
        // -Zbuild-std is unstable: Debian's stable toolchain allows it with this.
        .env("RUSTC_BOOTSTRAP", "1")
        // The Linux binary keeps line tables for backtraces; these would only grow (the DLLs
        // 4x) and take longer to build.
        .env("CARGO_PROFILE_RELEASE_DEBUG", "false")
        .args(["build", "--release", "-Zbuild-std=std,panic_unwind"]);
    for target in targets {
        cmd.args(["--target", target]);
    }
    for spec in specs {
        if spec.example {
            return Err(anyhow!(
                "{} is a cargo example, built for linux64 only",
                spec.description.model_identifier()
            ));
        }
        cmd.args(spec.cargo_args);
    }
    let status = cmd
        .status()
        .map_err(|e| anyhow!("cannot run {:?}: {e}", cmd.get_program()))?;
    if !status.success() {
        return Err(anyhow!(
            "building the {platform} binaries failed ({status})"
        ));
    }
    let built = |target: &str, spec: &FmuSpec| {
        target_dir()
            .join(target)
            .join("release")
            .join(platform.cargo_file_name(spec.description.model_identifier()))
    };
    if targets.len() == 1 {
        return Ok(specs.iter().map(|s| built(targets[0], s)).collect());
    }
    let dir = target_dir().join("universal-apple-darwin").join("release");
    std::fs::create_dir_all(&dir).map_err(|e| anyhow!("cannot create {}: {e}", dir.display()))?;
    specs
        .iter()
        .map(|s| {
            let thin: Vec<PathBuf> = targets.iter().map(|t| built(t, s)).collect();
            let thin: Vec<&Path> = thin.iter().map(PathBuf::as_path).collect();
            let fat = dir.join(platform.cargo_file_name(s.description.model_identifier()));
            crate::universal::merge_files(&thin, &fat)?;
            Ok(fat)
        })
        .collect()
}
