//! fmuResourceLocation is a URI (`file:///dir`, `file:/dir`, `file://localhost/dir`,
//! percent-encoded), not a path.

use std::path::PathBuf;

/// The local directory a `file:` URI names.
pub fn file_uri_to_path(uri: &str) -> Result<PathBuf, String> {
    let rest = uri
        .strip_prefix("file:")
        .ok_or_else(|| format!("{uri:?} is not a file: URI"))?;
    let path = if let Some(authority_and_path) = rest.strip_prefix("//") {
        let slash = authority_and_path
            .find('/')
            .unwrap_or(authority_and_path.len());
        let (host, path) = authority_and_path.split_at(slash);
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return Err(format!("{uri:?} names the remote host {host:?}"));
        }
        path
    } else {
        rest
    };
    if !path.starts_with('/') {
        return Err(format!("{uri:?} does not hold an absolute path"));
    }
    Ok(PathBuf::from(percent_decode(path)?))
}

fn percent_decode(s: &str) -> Result<String, String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes
                .get(i + 1..i + 3)
                .and_then(|h| std::str::from_utf8(h).ok())
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| format!("bad percent-escape in {s:?}"))?;
            out.push(hex);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| format!("{s:?} does not decode to UTF-8"))
}

#[cfg(test)]
mod tests {
    use super::file_uri_to_path;
    use std::path::Path;

    #[test]
    fn accepts_the_forms_masters_send() {
        for uri in [
            "file:///tmp/fmu%20x/resources",
            "file:/tmp/fmu%20x/resources",
            "file://localhost/tmp/fmu%20x/resources",
        ] {
            assert_eq!(
                file_uri_to_path(uri).unwrap(),
                Path::new("/tmp/fmu x/resources"),
                "{uri}"
            );
        }
    }

    #[test]
    fn refuses_what_is_not_a_local_file_uri() {
        for uri in [
            "/tmp/x",
            "http://host/x",
            "file://otherhost/x",
            "file:relative",
            "file:///bad%zz",
        ] {
            assert!(file_uri_to_path(uri).is_err(), "{uri}");
        }
    }
}
