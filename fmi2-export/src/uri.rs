//! fmuResourceLocation is a URI, not a path, and masters on different systems write it in
//! different forms: `file:///C:/dir`, `file:/C:/dir`, `file://localhost/dir`,
//! `file://server/share/dir` (a Windows share), percent-encoded, sometimes with backslashes.
//! The binary turns it into a path by the rules of the system it runs on, which are
//! [`PathRules::HOST`]; both rule sets are plain functions so that one machine tests both.

use std::fmt;
use std::path::PathBuf;

/// Which system's rules turn a file URI into a local path.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PathRules {
    /// Linux and macOS: one root, `/` separates, `\` is an ordinary character, no network hosts.
    Posix,
    /// Windows: drive letters, `\\server\share` for a host, `/` and `\` both separate.
    Windows,
}

impl PathRules {
    /// The rules of the system this binary was built for.
    pub const HOST: PathRules = if cfg!(windows) {
        PathRules::Windows
    } else {
        PathRules::Posix
    };
}

/// Why a string is not a usable `file:` URI.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum UriError {
    NotFileUri,
    /// A host other than `localhost` where the rules have no way to reach one.
    RemoteHost(String),
    /// `file://server` with no share after the host.
    NoShare,
    NotAbsolute,
    NotUtf8,
    NulByte,
}

impl fmt::Display for UriError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            UriError::NotFileUri => write!(f, "is not a file: URI"),
            UriError::RemoteHost(host) => {
                write!(f, "names the host {host:?}, which this system cannot open")
            }
            UriError::NoShare => write!(f, "names a host but no share on it"),
            UriError::NotAbsolute => write!(f, "does not hold an absolute path"),
            UriError::NotUtf8 => write!(f, "does not decode to UTF-8"),
            UriError::NulByte => write!(f, "decodes to a path with a NUL byte"),
        }
    }
}

impl std::error::Error for UriError {}

/// The local directory a `file:` URI names, by the rules of this system.
pub fn file_uri_to_path(uri: &str) -> Result<PathBuf, UriError> {
    file_uri_to_local(uri, PathRules::HOST).map(PathBuf::from)
}

/// The path a `file:` URI names under `rules`, written as that system writes paths.
pub fn file_uri_to_local(uri: &str, rules: PathRules) -> Result<String, UriError> {
    let scheme = uri.get(..5).filter(|s| s.eq_ignore_ascii_case("file:"));
    if scheme.is_none() {
        return Err(UriError::NotFileUri);
    }
    let rest = &uri[5..];
    match rules {
        PathRules::Posix => posix_path(rest),
        PathRules::Windows => windows_path(&rest.replace('\\', "/")),
    }
}

/// Splits `//authority/path` into its host and path; `None` when there is no authority.
fn authority(rest: &str) -> Option<(&str, &str)> {
    rest.strip_prefix("//").map(split_host)
}

/// `host/path` into `host` and `/path`.
fn split_host(s: &str) -> (&str, &str) {
    s.split_at(s.find('/').unwrap_or(s.len()))
}

fn is_localhost(host: &str) -> bool {
    host.is_empty() || host.eq_ignore_ascii_case("localhost")
}

fn posix_path(rest: &str) -> Result<String, UriError> {
    let path = match authority(rest) {
        Some((host, path)) if is_localhost(host) => path,
        Some((host, _)) => return Err(UriError::RemoteHost(percent_decode(host)?)),
        None => rest,
    };
    if !path.starts_with('/') {
        return Err(UriError::NotAbsolute);
    }
    percent_decode(path)
}

fn windows_path(rest: &str) -> Result<String, UriError> {
    let (host, path) = match authority(rest) {
        // `file:////server/share`, the old way to write a share, has an empty authority.
        Some((host, path)) if is_localhost(host) => match path.strip_prefix("//") {
            Some(unc) => split_host(unc),
            None => ("", path),
        },
        Some(host_and_path) => host_and_path,
        None => ("", rest),
    };
    // `file://C:/dir`: a drive letter where the host belongs, as some masters write it.
    let (host, path) = match drive_letter(host) {
        Some(_) => ("", format!("/{host}{path}")),
        None => (host, path.to_owned()),
    };
    let path = percent_decode(&path)?;
    if !host.is_empty() {
        let host = percent_decode(host)?;
        if path.trim_matches('/').is_empty() {
            return Err(UriError::NoShare);
        }
        return Ok(format!(r"\\{host}{}", path.replace('/', r"\")));
    }
    // `/C:/dir`, `/C|/dir` (the old form), and `C:/dir` from `file:C:/dir`.
    let unrooted = path.strip_prefix('/').unwrap_or(&path);
    if let Some(drive) = drive_letter(unrooted.get(..2).unwrap_or("")) {
        let tail = &unrooted[2..];
        if !(tail.is_empty() || tail.starts_with('/')) {
            return Err(UriError::NotAbsolute);
        }
        let tail = if tail.is_empty() { "/" } else { tail };
        return Ok(format!("{drive}:{}", tail.replace('/', r"\")));
    }
    if !path.starts_with('/') {
        return Err(UriError::NotAbsolute);
    }
    // Rooted on the current drive, as Windows reads `\dir`.
    Ok(path.replace('/', r"\"))
}

/// The letter of `C:` or `C|`.
fn drive_letter(s: &str) -> Option<char> {
    let mut chars = s.chars();
    match (chars.next(), chars.next(), chars.next()) {
        (Some(letter), Some(':' | '|'), None) if letter.is_ascii_alphabetic() => {
            Some(letter.to_ascii_uppercase())
        }
        _ => None,
    }
}

/// Decodes `%XX` escapes. A `%` not followed by two hex digits stays as it is, as URL parsers
/// do, so that a master that pastes a path such as `C:/100%/fmu` unencoded is still understood.
fn percent_decode(s: &str) -> Result<String, UriError> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let escaped = (bytes[i] == b'%')
            .then(|| bytes.get(i + 1..i + 3))
            .flatten()
            .filter(|h| h.iter().all(u8::is_ascii_hexdigit))
            .and_then(|h| u8::from_str_radix(std::str::from_utf8(h).ok()?, 16).ok());
        match escaped {
            Some(byte) => {
                out.push(byte);
                i += 3;
            }
            None => {
                out.push(bytes[i]);
                i += 1;
            }
        }
    }
    if out.contains(&0) {
        return Err(UriError::NulByte);
    }
    String::from_utf8(out).map_err(|_| UriError::NotUtf8)
}

#[cfg(test)]
mod tests {
    use super::{file_uri_to_local, PathRules, UriError};

    /// A URI, and what it names on Windows and on Linux or macOS.
    type Form = (
        &'static str,
        Result<&'static str, UriError>,
        Result<&'static str, UriError>,
    );

    /// Each form a master may send.
    const FORMS: &[Form] = &[
        // Three slashes, the standard form.
        (
            "file:///C:/fmu/resources",
            Ok(r"C:\fmu\resources"),
            Ok("/C:/fmu/resources"),
        ),
        (
            "file:///tmp/fmu%20x/resources/",
            Ok(r"\tmp\fmu x\resources\"),
            Ok("/tmp/fmu x/resources/"),
        ),
        // One slash.
        (
            "file:/C:/fmu/resources",
            Ok(r"C:\fmu\resources"),
            Ok("/C:/fmu/resources"),
        ),
        (
            "file:/tmp/fmu/resources",
            Ok(r"\tmp\fmu\resources"),
            Ok("/tmp/fmu/resources"),
        ),
        // localhost, in any case.
        (
            "file://localhost/D:/fmu/resources",
            Ok(r"D:\fmu\resources"),
            Ok("/D:/fmu/resources"),
        ),
        ("FILE://LocalHost/tmp/fmu", Ok(r"\tmp\fmu"), Ok("/tmp/fmu")),
        // A lower-case drive letter, the old `|` form, an encoded colon, a bare drive.
        ("file:///c:/fmu", Ok(r"C:\fmu"), Ok("/c:/fmu")),
        ("file:///C|/fmu", Ok(r"C:\fmu"), Ok("/C|/fmu")),
        ("file:///C%3A/fmu", Ok(r"C:\fmu"), Ok("/C:/fmu")),
        ("file:///C:", Ok(r"C:\"), Ok("/C:")),
        ("file:C:/fmu", Ok(r"C:\fmu"), Err(UriError::NotAbsolute)),
        (
            "file://C:/fmu",
            Ok(r"C:\fmu"),
            Err(UriError::RemoteHost(String::new())),
        ),
        ("file:///C:fmu", Err(UriError::NotAbsolute), Ok("/C:fmu")),
        // Windows shares: a host, and the old four-slash form.
        (
            "file://server/share/fmu%20x/resources",
            Ok(r"\\server\share\fmu x\resources"),
            Err(UriError::RemoteHost(String::new())),
        ),
        (
            "file:////server/share/fmu",
            Ok(r"\\server\share\fmu"),
            Ok("//server/share/fmu"),
        ),
        (
            "file://server/",
            Err(UriError::NoShare),
            Err(UriError::RemoteHost(String::new())),
        ),
        // Backslashes, as a master that glues a Windows path onto `file:///` sends them.
        (
            r"file:///Z:\tmp\fmu%20x\resources",
            Ok(r"Z:\tmp\fmu x\resources"),
            Ok(r"/Z:\tmp\fmu x\resources"),
        ),
        (
            r"file:\\server\share\fmu",
            Ok(r"\\server\share\fmu"),
            Err(UriError::NotAbsolute),
        ),
        (r"file:///tmp/a\b", Ok(r"\tmp\a\b"), Ok(r"/tmp/a\b")),
        // Percent-encoding: a space, a percent sign, UTF-8, lower-case hex.
        (
            "file:///C:/a%20b%25c/%C3%A9t%c3%a9",
            Ok(r"C:\a b%c\été"),
            Ok("/C:/a b%c/été"),
        ),
        // Not a local file URI, or not decodable.
        (
            "/tmp/x",
            Err(UriError::NotFileUri),
            Err(UriError::NotFileUri),
        ),
        ("C:/x", Err(UriError::NotFileUri), Err(UriError::NotFileUri)),
        (
            "http://host/x",
            Err(UriError::NotFileUri),
            Err(UriError::NotFileUri),
        ),
        (
            "file:relative/x",
            Err(UriError::NotAbsolute),
            Err(UriError::NotAbsolute),
        ),
        (
            "file:///a%FF",
            Err(UriError::NotUtf8),
            Err(UriError::NotUtf8),
        ),
        (
            "file:///a%00b",
            Err(UriError::NulByte),
            Err(UriError::NulByte),
        ),
        ("", Err(UriError::NotFileUri), Err(UriError::NotFileUri)),
    ];

    /// Remote-host errors carry the host; the table leaves it out to stay readable.
    fn without_host(r: Result<String, UriError>) -> Result<String, UriError> {
        r.map_err(|e| match e {
            UriError::RemoteHost(_) => UriError::RemoteHost(String::new()),
            other => other,
        })
    }

    #[test]
    fn every_form_on_windows() {
        for (uri, windows, _) in FORMS {
            let got = without_host(file_uri_to_local(uri, PathRules::Windows));
            assert_eq!(got.as_deref(), windows.as_deref(), "{uri}");
        }
    }

    #[test]
    fn every_form_on_posix() {
        for (uri, _, posix) in FORMS {
            let got = without_host(file_uri_to_local(uri, PathRules::Posix));
            assert_eq!(got.as_deref(), posix.as_deref(), "{uri}");
        }
    }

    #[test]
    fn a_refused_host_is_named() {
        let e = file_uri_to_local("file://fileserver/share/x", PathRules::Posix).unwrap_err();
        assert_eq!(e, UriError::RemoteHost("fileserver".into()));
        assert!(e.to_string().contains("\"fileserver\""), "{e}");
    }

    #[test]
    fn the_host_rules_are_this_system_s() {
        let expected = if cfg!(windows) {
            PathRules::Windows
        } else {
            PathRules::Posix
        };
        assert_eq!(PathRules::HOST, expected);
        assert_eq!(
            super::file_uri_to_path("file:///x/y").unwrap(),
            std::path::PathBuf::from(file_uri_to_local("file:///x/y", expected).unwrap())
        );
    }
}
