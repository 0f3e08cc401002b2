//! For the integration tests that read dist/: the packaged FMU, once it is known to be built
//! from this source.

use std::io::Read;
use std::path::PathBuf;

/// dist/<id>.fmu, after checking that it exists and that its modelDescription.xml carries the
/// GUID this source generates for it (the GUID changes with any change of the interface).
pub fn packaged(id: &str) -> PathBuf {
    let path = fwmav::dist::workspace_root()
        .join("dist")
        .join(format!("{id}.fmu"));
    assert!(
        path.exists(),
        "{} is missing: run `cargo run --release -- dist`",
        path.display()
    );
    let want = fwmav::fmus::shipped()
        .into_iter()
        .chain([fwmav::fmus::trivial()])
        .find(|s| s.description.model_identifier() == id)
        .unwrap_or_else(|| panic!("{id} is not an FMU of this project"))
        .description
        .guid;
    let mut xml = String::new();
    zip::ZipArchive::new(std::fs::File::open(&path).unwrap())
        .and_then(|mut z| {
            z.by_name("modelDescription.xml")?
                .read_to_string(&mut xml)
                .map_err(zip::result::ZipError::Io)
        })
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let got = xml
        .split_once("guid=\"")
        .and_then(|(_, rest)| rest.split_once('"'))
        .map(|(guid, _)| guid)
        .unwrap_or_else(|| panic!("{}: no guid in modelDescription.xml", path.display()));
    assert!(
        got == want,
        "dist/ is stale: run cargo run --release -- dist ({id}.fmu has GUID {got}, the source generates {want})"
    );
    path
}
