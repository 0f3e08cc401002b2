//! Every binary in the packaged FMUs passes the platform check `fwmav dist` applies before it
//! packages them, and the check refuses what a master on the platform could not load.

mod common;

use fwmav::binary_check;
use fwmav::platform::Platform;
use std::io::Read;

const HINT: &str = "run scripts/toolchains, then `cargo run --release -- dist`";

/// The binary of every platform in dist/<id>.fmu.
fn binaries(id: &str) -> Vec<(Platform, Vec<u8>)> {
    let path = common::packaged(id);
    let file =
        std::fs::File::open(&path).unwrap_or_else(|e| panic!("{}: {e}: {HINT}", path.display()));
    let mut zip = zip::ZipArchive::new(file).unwrap();
    Platform::ALL
        .into_iter()
        .map(|p| {
            let name = p.archive_path(id);
            let mut entry = zip
                .by_name(&name)
                .unwrap_or_else(|_| panic!("{id}.fmu has no {name}: {HINT}"));
            let mut bytes = Vec::new();
            entry.read_to_end(&mut bytes).unwrap();
            (p, bytes)
        })
        .collect()
}

fn shipped_ids() -> Vec<String> {
    fwmav::fmus::shipped()
        .iter()
        .map(|s| s.description.model_identifier().to_owned())
        .collect()
}

#[test]
fn every_shipped_binary_passes_its_platform_check() {
    for id in shipped_ids() {
        for (platform, bytes) in binaries(&id) {
            let slices = binary_check::check(platform, &bytes)
                .unwrap_or_else(|e| panic!("{id} {platform}: {e}"));
            for s in &slices {
                let libraries: Vec<&str> = s.libraries.iter().map(String::as_str).collect();
                println!(
                    "{id} {platform} {:?}: {} exports, links {}",
                    s.architecture,
                    s.exports.len(),
                    libraries.join(" ")
                );
            }
            let expected = if platform == Platform::Darwin64 { 2 } else { 1 };
            assert_eq!(slices.len(), expected, "{id} {platform}");
        }
    }
}

#[test]
fn a_binary_for_another_platform_is_refused() {
    let id = &shipped_ids()[0];
    let all = binaries(id);
    for (built_for, bytes) in &all {
        for other in Platform::ALL.into_iter().filter(|p| p != built_for) {
            let e = binary_check::check(other, bytes)
                .expect_err(&format!("{built_for} binary passed as {other}"))
                .to_string();
            assert!(e.contains("not"), "{built_for} as {other}: {e}");
        }
    }
}

#[test]
fn one_macos_architecture_alone_is_refused() {
    use object::read::macho::{FatArch, MachOFatFile32};
    let id = &shipped_ids()[0];
    let (_, fat) = binaries(id)
        .into_iter()
        .find(|(p, _)| *p == Platform::Darwin64)
        .unwrap();
    let arches = MachOFatFile32::parse(&*fat)
        .expect("a universal binary")
        .arches();
    assert_eq!(arches.len(), 2);
    for arch in arches {
        let thin = arch.data(&*fat).unwrap();
        let e = binary_check::check(Platform::Darwin64, thin)
            .expect_err("one architecture")
            .to_string();
        assert!(e.contains(" code (holds ["), "{e}");
    }
}

/// The arm64 slice of the first shipped FMU's universal dylib.
fn arm64_slice() -> Vec<u8> {
    use object::read::macho::{FatArch, MachOFatFile32};
    let id = &shipped_ids()[0];
    let (_, fat) = binaries(id)
        .into_iter()
        .find(|(p, _)| *p == Platform::Darwin64)
        .unwrap();
    MachOFatFile32::parse(&*fat)
        .unwrap()
        .arches()
        .iter()
        .find(|a| a.architecture() == object::Architecture::Aarch64)
        .unwrap()
        .data(&*fat)
        .unwrap()
        .to_vec()
}

#[test]
fn a_slice_that_needs_a_newer_macos_is_refused() {
    let arm = arm64_slice();
    let declared = binary_check::inspect(&arm).unwrap()[0].macos_min;
    assert_eq!(declared, Some(binary_check::MACOS_MIN));
    // LC_BUILD_VERSION (0x32): platform at +8, minos at +12, as xxxx.yy.zz.
    let mut newer = arm.clone();
    let at = find_load_command(&newer, 0x32).expect("an LC_BUILD_VERSION command");
    newer[at + 12..at + 16].copy_from_slice(&0x000f_0000u32.to_le_bytes());
    let e = binary_check::check(Platform::Darwin64, &newer)
        .unwrap_err()
        .to_string();
    assert!(e.contains("needs macOS 15.0"), "{e}");
}

#[test]
fn an_unsigned_arm64_slice_is_refused() {
    let arm = &arm64_slice()[..];
    assert!(binary_check::inspect(arm).unwrap()[0].code_signature);
    let alone = binary_check::check(Platform::Darwin64, arm)
        .unwrap_err()
        .to_string();
    assert!(!alone.contains("code signature"), "{alone}");
    // Renaming the load command (LC_CODE_SIGNATURE = 0x1d, little-endian) unsigns the slice.
    let mut unsigned = arm.to_vec();
    let at = find_load_command(&unsigned, 0x1d).expect("an LC_CODE_SIGNATURE command");
    unsigned[at..at + 4].copy_from_slice(&0x7fff_fffeu32.to_le_bytes());
    let e = binary_check::check(Platform::Darwin64, &unsigned)
        .unwrap_err()
        .to_string();
    assert!(e.contains("no code signature"), "{e}");
}

/// The offset of the first load command `cmd` of a 64-bit little-endian Mach-O file.
fn find_load_command(macho: &[u8], cmd: u32) -> Option<usize> {
    let word = |at: usize| u32::from_le_bytes(macho[at..at + 4].try_into().unwrap());
    let mut at = 32; // after mach_header_64
    for _ in 0..word(16) {
        if word(at) == cmd {
            return Some(at);
        }
        at += word(at + 4) as usize;
    }
    None
}
