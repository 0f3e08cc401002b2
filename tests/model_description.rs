//! The committed generated files (modelDescription/ and docs/interface.md) are exactly what the
//! variable tables generate.

#[test]
fn committed_descriptions_and_interface_tables_match_the_code() {
    let root = fwmav::dist::workspace_root();
    for (name, generated) in fwmav::describe::generated() {
        let committed = std::fs::read_to_string(root.join(&name)).unwrap_or_default();
        assert!(
            committed == generated,
            "{} differs from the code: run `cargo run --release -- describe` and commit",
            name.display()
        );
    }
}

#[test]
fn the_interface_tables_list_every_variable_and_name_the_selectors_values() {
    let (_, page) = fwmav::describe::generated()
        .into_iter()
        .find(|(name, _)| name.ends_with("docs/interface.md"))
        .expect("describe generates docs/interface.md");
    for spec in fwmav::fmus::shipped() {
        for v in &spec.description.info.variables {
            assert!(
                page.contains(&format!("| `{}` |", v.name)),
                "{} is missing",
                v.name
            );
        }
    }
    for row in [
        "| `model` | 1 | identified",
        "| `law` | 1 | pid |",
        "| `reference` | 3 | square",
    ] {
        assert!(page.contains(row), "no row {row:?}");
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
