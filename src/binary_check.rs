//! What a master on each platform needs of an FMU binary, checked from its bytes: the right
//! format and architectures, every FMI 2.0 function exported, and only libraries that every
//! machine of that platform has (the macOS binaries cannot be run here, so this is their test).

use crate::platform::Platform;
use anyhow::anyhow;
use object::read::macho::{FatArch, MachOFatFile32, MachOFatFile64};
use object::{Architecture, FileKind, Object};
use std::collections::BTreeSet;

/// One architecture's code in a binary: what it exports and which libraries it loads.
#[derive(Debug)]
pub struct Slice {
    pub architecture: Architecture,
    pub format: object::BinaryFormat,
    /// Exported symbol names, without the leading `_` Mach-O adds.
    pub exports: BTreeSet<String>,
    /// Libraries the loader must find: DT_NEEDED, DLL imports or dylib load commands.
    pub libraries: BTreeSet<String>,
    /// Mach-O: the binary carries a code signature (arm64 macOS loads nothing unsigned).
    pub code_signature: bool,
    /// Mach-O: the oldest macOS it declares it runs on, as (major, minor).
    pub macos_min: Option<(u32, u32)>,
}

/// The oldest macOS the darwin64 binaries must load on: 11 (Big Sur) is the first with arm64.
pub const MACOS_MIN: (u32, u32) = (11, 0);

/// Every architecture held by a binary (more than one only in a universal Mach-O file).
pub fn inspect(bytes: &[u8]) -> anyhow::Result<Vec<Slice>> {
    let kind = FileKind::parse(bytes).map_err(|e| anyhow!("not an object file: {e}"))?;
    match kind {
        FileKind::MachOFat32 => fat_slices(MachOFatFile32::parse(bytes), bytes),
        FileKind::MachOFat64 => fat_slices(MachOFatFile64::parse(bytes), bytes),
        _ => Ok(vec![slice(bytes)?]),
    }
}

fn fat_slices<A: FatArch>(
    fat: object::Result<object::read::macho::MachOFatFile<'_, A>>,
    bytes: &[u8],
) -> anyhow::Result<Vec<Slice>> {
    let fat = fat.map_err(|e| anyhow!("bad universal Mach-O header: {e}"))?;
    fat.arches()
        .iter()
        .map(|arch| {
            slice(
                arch.data(bytes)
                    .map_err(|e| anyhow!("bad fat slice: {e}"))?,
            )
        })
        .collect()
}

fn slice(bytes: &[u8]) -> anyhow::Result<Slice> {
    let file = object::File::parse(bytes).map_err(|e| anyhow!("cannot parse: {e}"))?;
    let bad = |e: object::Error| anyhow!("cannot read the {:?} file: {e}", file.format());
    let macho = file.format() == object::BinaryFormat::MachO;
    let exports = file
        .exports()
        .map_err(bad)?
        .iter()
        .map(|e| {
            let name = String::from_utf8_lossy(e.name());
            let name = if macho {
                name.strip_prefix('_').unwrap_or(&name)
            } else {
                &name
            };
            name.to_owned()
        })
        .collect();
    let (libraries, code_signature, macos_min) = match &file {
        object::File::Elf64(elf) => (needed(elf)?, false, None),
        object::File::MachO64(m) => dylibs(m)?,
        other => (
            other
                .imports()
                .map_err(bad)?
                .iter()
                .map(|i| String::from_utf8_lossy(i.library()).into_owned())
                .collect(),
            false,
            None,
        ),
    };
    Ok(Slice {
        architecture: file.architecture(),
        format: file.format(),
        exports,
        libraries,
        code_signature,
        macos_min,
    })
}

/// An ELF file's DT_NEEDED entries.
fn needed(elf: &object::read::elf::ElfFile64<'_>) -> anyhow::Result<BTreeSet<String>> {
    use object::read::elf::Dyn;
    let endian = elf.endian();
    let sections = elf.elf_section_table();
    let Some((entries, strings_index)) = sections
        .dynamic(endian, elf.data())
        .map_err(|e| anyhow!("bad ELF dynamic section: {e}"))?
    else {
        return Ok(BTreeSet::new());
    };
    let strings = sections
        .strings(endian, elf.data(), strings_index)
        .map_err(|e| anyhow!("bad ELF string table: {e}"))?;
    entries
        .iter()
        .filter(|d| d.d_tag(endian) == u64::from(object::elf::DT_NEEDED))
        .map(|d| {
            d.string(endian, strings)
                .map(|s| String::from_utf8_lossy(s).into_owned())
                .map_err(|e| anyhow!("bad DT_NEEDED entry: {e}"))
        })
        .collect()
}

type MachOFacts = (BTreeSet<String>, bool, Option<(u32, u32)>);

/// A Mach-O file's loaded dylibs, whether it is code-signed, and its minimum macOS.
fn dylibs(
    m: &object::read::macho::MachOFile64<'_, object::Endianness>,
) -> anyhow::Result<MachOFacts> {
    use object::read::macho::LoadCommandVariant;
    let bad = |e: object::Error| anyhow!("bad Mach-O load command: {e}");
    let endian = m.endian();
    let mut commands = m.macho_load_commands().map_err(bad)?;
    let (mut libraries, mut signed, mut min) = (BTreeSet::new(), false, None);
    // X.Y.Z is stored in nibbles xxxx.yy.zz.
    let version = |v: u32| (v >> 16, (v >> 8) & 0xff);
    while let Some(command) = commands.next().map_err(bad)? {
        signed |= command.cmd() == object::macho::LC_CODE_SIGNATURE;
        match command.variant().map_err(bad)? {
            LoadCommandVariant::Dylib(dylib) => {
                let name = command.string(endian, dylib.dylib.name).map_err(bad)?;
                libraries.insert(String::from_utf8_lossy(name).into_owned());
            }
            LoadCommandVariant::BuildVersion(b)
                if b.platform.get(endian) == object::macho::PLATFORM_MACOS =>
            {
                min = Some(version(b.minos.get(endian)));
            }
            LoadCommandVariant::VersionMin(v)
                if command.cmd() == object::macho::LC_VERSION_MIN_MACOSX =>
            {
                min = Some(version(v.version.get(endian)));
            }
            _ => {}
        }
    }
    Ok((libraries, signed, min))
}

/// The architectures a platform's binary must hold.
fn architectures(platform: Platform) -> &'static [Architecture] {
    match platform {
        Platform::Linux64 | Platform::Win64 => &[Architecture::X86_64],
        Platform::Darwin64 => &[Architecture::X86_64, Architecture::Aarch64],
    }
}

fn format(platform: Platform) -> object::BinaryFormat {
    match platform {
        Platform::Linux64 => object::BinaryFormat::Elf,
        Platform::Win64 => object::BinaryFormat::Pe,
        Platform::Darwin64 => object::BinaryFormat::MachO,
    }
}

/// Whether every machine of the platform has this library: the C runtime and the system's own
/// DLLs or frameworks, never a toolchain's runtime (libgcc_s_seh-1.dll, libwinpthread-1.dll) or
/// a library from a package manager.
fn is_system_library(platform: Platform, name: &str) -> bool {
    match platform {
        Platform::Linux64 => [
            "libc.so.6",
            "libm.so.6",
            "libgcc_s.so.1",
            "libpthread.so.0",
            "libdl.so.2",
            "librt.so.1",
            "ld-linux-x86-64.so.2",
        ]
        .contains(&name),
        Platform::Win64 => {
            let lower = name.to_ascii_lowercase();
            lower.starts_with("api-ms-win-core-")
                || [
                    "kernel32.dll",
                    "ntdll.dll",
                    "msvcrt.dll",
                    "userenv.dll",
                    "ws2_32.dll",
                    "advapi32.dll",
                    "bcryptprimitives.dll",
                ]
                .contains(&lower.as_str())
        }
        Platform::Darwin64 => {
            name.starts_with("/usr/lib/") || name.starts_with("/System/Library/Frameworks/")
        }
    }
}

/// Checks a binary for `platform`; returns its slices, or every problem found.
pub fn check(platform: Platform, bytes: &[u8]) -> anyhow::Result<Vec<Slice>> {
    let slices = inspect(bytes)?;
    let mut problems = Vec::new();
    let held: Vec<Architecture> = slices.iter().map(|s| s.architecture).collect();
    for want in architectures(platform) {
        if !held.contains(want) {
            problems.push(format!("no {want:?} code (holds {held:?})"));
        }
    }
    for s in &slices {
        let arch = s.architecture;
        if s.format != format(platform) {
            problems.push(format!(
                "{arch:?}: a {:?} file, not {:?}",
                s.format,
                format(platform)
            ));
        }
        let missing: Vec<&str> = fmi2_export::abi::FUNCTIONS
            .iter()
            .copied()
            .filter(|f| !s.exports.contains(*f))
            .collect();
        if !missing.is_empty() {
            problems.push(format!("{arch:?}: does not export {}", missing.join(", ")));
        }
        let foreign: Vec<&str> = s
            .libraries
            .iter()
            .map(String::as_str)
            .filter(|l| !is_system_library(platform, l))
            .collect();
        if !foreign.is_empty() {
            problems.push(format!(
                "{arch:?}: links libraries a {platform} machine may not have: {}",
                foreign.join(", ")
            ));
        }
        if platform == Platform::Darwin64 && arch == Architecture::Aarch64 && !s.code_signature {
            problems.push("Aarch64: no code signature (arm64 macOS refuses to load it)".into());
        }
        if platform == Platform::Darwin64 {
            match s.macos_min {
                Some(min) if min <= MACOS_MIN => {}
                Some((major, minor)) => problems.push(format!(
                    "{arch:?}: needs macOS {major}.{minor}, newer than {}.{}",
                    MACOS_MIN.0, MACOS_MIN.1
                )),
                None => problems.push(format!("{arch:?}: declares no minimum macOS")),
            }
        }
    }
    if problems.is_empty() {
        Ok(slices)
    } else {
        Err(anyhow!(problems.join("; ")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn system_libraries_by_platform() {
        assert!(is_system_library(Platform::Win64, "KERNEL32.dll"));
        assert!(is_system_library(
            Platform::Win64,
            "api-ms-win-core-synch-l1-2-0.dll"
        ));
        assert!(!is_system_library(Platform::Win64, "libgcc_s_seh-1.dll"));
        assert!(!is_system_library(Platform::Win64, "libwinpthread-1.dll"));
        assert!(is_system_library(
            Platform::Darwin64,
            "/usr/lib/libSystem.B.dylib"
        ));
        assert!(!is_system_library(
            Platform::Darwin64,
            "/opt/homebrew/lib/libgcc_s.1.dylib"
        ));
        assert!(!is_system_library(Platform::Darwin64, "@rpath/libx.dylib"));
        assert!(is_system_library(Platform::Linux64, "libc.so.6"));
        assert!(!is_system_library(Platform::Linux64, "libstdc++.so.6"));
    }

    #[test]
    fn garbage_is_not_a_binary() {
        assert!(check(Platform::Linux64, b"not a binary at all").is_err());
        assert!(inspect(&[]).is_err());
    }
}
