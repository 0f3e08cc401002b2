//! dist/ holds what this source packages: every FMU there carries the GUID the source
//! generates for it. The Python tests run this first (tests/python/conftest.py), so neither
//! they nor the Rust tests that load dist/ test a stale build.

mod common;

#[test]
fn every_packaged_fmu_is_built_from_this_source() {
    for spec in fwmav::fmus::shipped() {
        common::packaged(spec.description.model_identifier());
    }
    // The layer's test FMU, packaged by `dist --trivial` for the Python tests.
    let trivial = fwmav::fmus::trivial();
    let id = trivial.description.model_identifier();
    if fwmav::dist::workspace_root()
        .join(format!("dist/{id}.fmu"))
        .exists()
    {
        common::packaged(id);
    }
}
