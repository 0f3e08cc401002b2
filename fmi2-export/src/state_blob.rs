//! The serialized FMU state: a header that says whose state it is, then a checksummed JSON
//! payload. A blob that is truncated, damaged, or from another FMU or version is refused.
//!
//! Layout (little endian): magic `FMI2STAT`, format version u32, identifier length u16 and
//! bytes, GUID length u16 and bytes, payload length u64, CRC-32 of the payload u32, payload.

const MAGIC: &[u8; 8] = b"FMI2STAT";
const FORMAT_VERSION: u32 = 1;

/// The blob of `payload` (the JSON of a [`crate::Snapshot`]) for this FMU and GUID.
pub fn encode(model_identifier: &str, guid: &str, payload: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(64 + payload.len());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    for field in [model_identifier, guid] {
        let len = u16::try_from(field.len()).expect("identifier and GUID are short");
        out.extend_from_slice(&len.to_le_bytes());
        out.extend_from_slice(field.as_bytes());
    }
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&crc32fast::hash(payload).to_le_bytes());
    out.extend_from_slice(payload);
    out
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        let end = end.ok_or_else(|| {
            format!(
                "serialized state is truncated: {} bytes, ended inside the {what}",
                self.bytes.len()
            )
        })?;
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }
    fn array<const N: usize>(&mut self, what: &str) -> Result<[u8; N], String> {
        Ok(self
            .take(N, what)?
            .try_into()
            .expect("take returned N bytes"))
    }
    fn text(&mut self, what: &str) -> Result<&'a str, String> {
        let len = u16::from_le_bytes(self.array(what)?) as usize;
        std::str::from_utf8(self.take(len, what)?).map_err(|_| format!("the {what} is not UTF-8"))
    }
}

/// The payload of a blob written by [`encode`] for this FMU and GUID.
pub fn decode<'a>(bytes: &'a [u8], model_identifier: &str, guid: &str) -> Result<&'a [u8], String> {
    let mut r = Reader { bytes, at: 0 };
    if r.take(MAGIC.len(), "header")? != MAGIC {
        return Err("not a serialized FMU state of this layer (bad magic)".into());
    }
    let version = u32::from_le_bytes(r.array("header")?);
    if version != FORMAT_VERSION {
        return Err(format!(
            "serialized state format {version} is not supported (this FMU reads format {FORMAT_VERSION})"
        ));
    }
    let id = r.text("model identifier")?;
    if id != model_identifier {
        return Err(format!(
            "serialized state belongs to FMU {id:?}, not {model_identifier:?}"
        ));
    }
    let their_guid = r.text("GUID")?;
    if their_guid != guid {
        return Err(format!(
            "serialized state comes from another version of {id} (GUID {their_guid}, this FMU is {guid})"
        ));
    }
    let len = u64::from_le_bytes(r.array("payload length")?);
    let crc = u32::from_le_bytes(r.array("checksum")?);
    let len = usize::try_from(len).map_err(|_| "payload length does not fit".to_string())?;
    let payload = r.take(len, "payload")?;
    if r.at != bytes.len() {
        return Err(format!(
            "serialized state has {} unexpected trailing bytes",
            bytes.len() - r.at
        ));
    }
    if crc32fast::hash(payload) != crc {
        return Err("serialized state is damaged (checksum mismatch)".into());
    }
    Ok(payload)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_every_damage_is_refused() {
        let blob = encode("M", "{g}", b"{\"x\":1}");
        assert_eq!(decode(&blob, "M", "{g}").unwrap(), b"{\"x\":1}");
        for cut in 0..blob.len() {
            assert!(
                decode(&blob[..cut], "M", "{g}").is_err(),
                "truncated at {cut}"
            );
        }
        for i in 0..blob.len() {
            let mut bad = blob.clone();
            bad[i] ^= 0x40;
            assert!(decode(&bad, "M", "{g}").is_err(), "flipped byte {i}");
        }
        assert!(decode(&blob, "Other", "{g}")
            .unwrap_err()
            .contains("belongs to FMU"));
        assert!(decode(&blob, "M", "{h}")
            .unwrap_err()
            .contains("another version"));
    }
}
