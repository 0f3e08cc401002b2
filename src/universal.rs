//! Universal ("fat") Mach-O files: one file holding a thin dylib per architecture, as
//! `lipo -create` writes them. cargo-zigbuild's own `universal2` merge was seen to pair each
//! crate's x86_64 build with the other crate's arm64 build when it built two dylibs in one
//! call (FWMAVPlant.dylib's arm64 slice was FWMAVController's), so `fwmav dist` builds the
//! two architectures as thin targets and merges each crate's pair here, by path.

use std::path::Path;

const FAT_MAGIC: u32 = 0xcafe_babe;
const MH_MAGIC_64: u32 = 0xfeed_facf;
/// log2 of the slices' alignment: 16 KiB, arm64's page size, as lipo uses.
const ALIGN_LOG2: u32 = 14;

#[derive(Debug, PartialEq)]
pub enum UniversalError {
    NotThin(String),
    Read(String, String),
    Write(String, String),
    SameCpu(i32),
    TooLarge,
}

impl std::fmt::Display for UniversalError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            UniversalError::NotThin(name) => write!(f, "{name}: not a thin 64-bit Mach-O file"),
            UniversalError::Read(name, why) => write!(f, "cannot read {name}: {why}"),
            UniversalError::Write(name, why) => write!(f, "cannot write {name}: {why}"),
            UniversalError::SameCpu(cpu) => write!(f, "two slices for CPU type {cpu:#x}"),
            UniversalError::TooLarge => write!(f, "a universal file over 4 GiB"),
        }
    }
}

impl std::error::Error for UniversalError {}

/// The CPU type and subtype of a thin 64-bit Mach-O file (little-endian, as both macOS
/// architectures are).
fn cpu(name: &str, bytes: &[u8]) -> Result<(i32, i32), UniversalError> {
    let word = |i: usize| {
        bytes
            .get(i..i + 4)
            .map(|b| u32::from_le_bytes(b.try_into().expect("four bytes")))
    };
    match (word(0), word(4), word(8)) {
        (Some(MH_MAGIC_64), Some(cpu), Some(sub)) => Ok((cpu as i32, sub as i32)),
        _ => Err(UniversalError::NotThin(name.to_string())),
    }
}

/// The universal file of the thin files `slices` (name, bytes), in their order.
pub fn merge(slices: &[(&str, &[u8])]) -> Result<Vec<u8>, UniversalError> {
    let align = 1usize << ALIGN_LOG2;
    let round_up = |n: usize| n.div_ceil(align) * align;
    let mut header = Vec::new();
    header.extend(FAT_MAGIC.to_be_bytes());
    header.extend((slices.len() as u32).to_be_bytes());
    let mut offset = round_up(8 + 20 * slices.len());
    let mut seen = Vec::new();
    let mut placed = Vec::new();
    for (name, bytes) in slices {
        let (cpu, sub) = cpu(name, bytes)?;
        if seen.contains(&cpu) {
            return Err(UniversalError::SameCpu(cpu));
        }
        seen.push(cpu);
        let field = |x: usize| u32::try_from(x).map_err(|_| UniversalError::TooLarge);
        for word in [
            cpu as u32,
            sub as u32,
            field(offset)?,
            field(bytes.len())?,
            ALIGN_LOG2,
        ] {
            header.extend(word.to_be_bytes());
        }
        placed.push((offset, *bytes));
        offset = round_up(offset + bytes.len());
    }
    let end = placed.last().map_or(header.len(), |(o, b)| o + b.len());
    let mut out = vec![0u8; end];
    out[..header.len()].copy_from_slice(&header);
    for (o, b) in placed {
        out[o..o + b.len()].copy_from_slice(b);
    }
    Ok(out)
}

/// Merges the thin files at `inputs` into `output`.
pub fn merge_files(inputs: &[&Path], output: &Path) -> Result<(), UniversalError> {
    let read = |p: &Path| {
        std::fs::read(p).map_err(|e| UniversalError::Read(p.display().to_string(), e.to_string()))
    };
    let bytes = inputs
        .iter()
        .map(|p| read(p))
        .collect::<Result<Vec<_>, _>>()?;
    let names: Vec<String> = inputs.iter().map(|p| p.display().to_string()).collect();
    let slices: Vec<(&str, &[u8])> = names
        .iter()
        .zip(&bytes)
        .map(|(n, b)| (n.as_str(), b.as_slice()))
        .collect();
    let fat = merge(&slices)?;
    std::fs::write(output, fat)
        .map_err(|e| UniversalError::Write(output.display().to_string(), e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn thin(cpu: u32, sub: u32, len: usize, fill: u8) -> Vec<u8> {
        let mut b = vec![fill; len];
        b[..4].copy_from_slice(&MH_MAGIC_64.to_le_bytes());
        b[4..8].copy_from_slice(&cpu.to_le_bytes());
        b[8..12].copy_from_slice(&sub.to_le_bytes());
        b
    }

    fn be(b: &[u8], i: usize) -> u32 {
        u32::from_be_bytes(b[i..i + 4].try_into().unwrap())
    }

    #[test]
    fn each_slice_lands_aligned_and_whole_after_a_header_that_names_it() {
        let x86 = thin(0x0100_0007, 3, 5000, 1);
        let arm = thin(0x0100_000c, 0, 70_000, 2);
        let fat = merge(&[("x86", &x86), ("arm", &arm)]).unwrap();
        assert_eq!((be(&fat, 0), be(&fat, 4)), (FAT_MAGIC, 2));
        for (i, slice) in [&x86, &arm].into_iter().enumerate() {
            let e = 8 + 20 * i;
            let (cpu, off, size) = (be(&fat, e), be(&fat, e + 8) as usize, be(&fat, e + 12));
            assert_eq!(cpu, u32::from_le_bytes(slice[4..8].try_into().unwrap()));
            assert_eq!(off % (1 << ALIGN_LOG2), 0);
            assert_eq!(size as usize, slice.len());
            assert_eq!(&fat[off..off + slice.len()], slice.as_slice());
            assert_eq!(be(&fat, e + 16), ALIGN_LOG2);
        }
    }

    #[test]
    fn a_non_mach_o_file_or_a_repeated_architecture_is_refused() {
        let x86 = thin(0x0100_0007, 3, 64, 0);
        assert_eq!(
            merge(&[("elf", b"\x7fELF............")]),
            Err(UniversalError::NotThin("elf".into()))
        );
        assert_eq!(
            merge(&[("a", &x86), ("b", &x86)]),
            Err(UniversalError::SameCpu(0x0100_0007))
        );
    }
}
