//! The committed modelDescription/ files are exactly what the variable tables generate.

#[test]
fn committed_descriptions_match_the_code() {
    let dir = fwmav::dist::workspace_root().join("modelDescription");
    for (name, generated) in fwmav::describe::generated() {
        let committed = std::fs::read_to_string(dir.join(&name)).unwrap_or_default();
        assert!(
            committed == generated,
            "modelDescription/{name} differs from the code: run `cargo run --release -- describe` and commit"
        );
    }
}

#[test]
fn every_shipped_fmu_declares_a_co_simulation_interface_with_a_stable_guid() {
    for spec in fwmav::fmus::shipped() {
        let d = &spec.description;
        let again = fmi2_export::Description::new(d.info.clone()).unwrap();
        assert_eq!(
            d.guid, again.guid,
            "the GUID is a function of the description"
        );
        let xml = d.xml();
        assert!(xml.contains(&format!("modelIdentifier=\"{}\"", d.model_identifier())));
        assert!(xml.contains("stepSize=\"0.01\""));
        assert!(!xml.contains("<Derivatives"));
    }
}
