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
fn every_shipped_fmu_declares_a_co_simulation_interface() {
    for spec in fwmav::fmus::shipped() {
        let d = &spec.description;
        let xml = d.xml();
        assert!(xml.contains(&format!("modelIdentifier=\"{}\"", d.model_identifier())));
        assert!(xml.contains(&format!("guid=\"{}\"", d.guid)));
        assert!(
            xml.contains(r#"<DefaultExperiment startTime="0" stopTime="40.0" stepSize="0.01"/>"#),
            "{}: one default experiment for both FMUs (and the SSP)",
            d.model_identifier()
        );
        assert!(!xml.contains("<Derivatives"));
    }
}

/// The GUID is what lets a binary refuse a stale modelDescription.xml, so every change a
/// master can see must change it: each edit below gives a GUID of its own, and the same table
/// built again gives the same GUID. (tests/python/test_validation.py recomputes the packaged
/// GUIDs from their XML with Python's uuid5.)
#[test]
fn the_guid_changes_whenever_the_interface_does() {
    use fmi2_export::{Description, ModelInfo, Start, VarType};
    for spec in fwmav::fmus::shipped() {
        let info = spec.description.info.clone();
        let guid = |info: ModelInfo| {
            Description::new(info)
                .unwrap_or_else(|e| panic!("{e}"))
                .guid
        };
        let shipped = guid(info.clone());
        assert_eq!(shipped, spec.description.guid);
        type Edit = Box<dyn Fn(&mut ModelInfo)>;
        let edits: Vec<(&str, Edit)> = vec![
            (
                "a variable renamed",
                Box::new(|i| i.variables[0].name.push('_')),
            ),
            (
                "a start value moved",
                Box::new(|i| {
                    let v = i
                        .variables
                        .iter_mut()
                        .find(|v| match v.start {
                            Some(Start::Real(x)) => v.max.is_none_or(|m| x + 1.0 <= m),
                            _ => false,
                        })
                        .unwrap();
                    if let Some(Start::Real(x)) = &mut v.start {
                        *x += 1.0;
                    }
                }),
            ),
            (
                "a range widened",
                Box::new(|i| {
                    let v = i
                        .variables
                        .iter_mut()
                        .find(|v| v.var_type == VarType::Real && v.max.is_some())
                        .unwrap();
                    v.max = v.max.map(|m| m + 1.0);
                }),
            ),
            (
                "a description reworded",
                Box::new(|i| i.variables[1].description.push('.')),
            ),
            (
                "a value reference moved",
                Box::new(|i| {
                    let free = i.variables.iter().map(|v| v.vr).max().unwrap() + 1;
                    i.variables.last_mut().unwrap().vr = free;
                }),
            ),
            (
                "a variable dropped",
                Box::new(|i| {
                    let last = i.variables.len() - 1;
                    i.variables.remove(last);
                }),
            ),
            (
                "the default step changed",
                Box::new(|i| i.default_step_size = 0.02),
            ),
            (
                "the version changed",
                Box::new(|i| i.version.push_str(".1")),
            ),
        ];
        let mut seen = vec![shipped.clone()];
        for (what, edit) in &edits {
            let mut changed = info.clone();
            edit(&mut changed);
            let g = guid(changed);
            assert!(
                !seen.contains(&g),
                "{}: {what} left the GUID {g} unchanged or equal to another edit's",
                spec.description.model_identifier()
            );
            seen.push(g);
        }
        assert_eq!(guid(info), shipped, "the same table, the same GUID");
    }
}

/// The value-reference headers are C that a firmware build accepts: every macro name is an
/// identifier (`pid.plain.kp` is `..._VR_PID_PLAIN_KP`), none is defined twice, and the
/// Enumeration items are constants a master can set.
#[test]
fn the_value_reference_headers_compile_as_c() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("vr_headers");
    std::fs::create_dir_all(&dir).unwrap();
    let mut source = String::new();
    for (name, text) in fwmav::describe::generated() {
        if name.extension().is_some_and(|e| e == "h") {
            let file = name.file_name().unwrap();
            std::fs::write(dir.join(file), text).unwrap();
            source.push_str(&format!("#include \"{}\"\n", file.to_string_lossy()));
        }
    }
    source.push_str(
        "int main(void) {\n\
         \x20   unsigned vr[] = {FWMAVCONTROLLER_VR_PID_PLAIN_KP, FWMAVCONTROLLER_VR_LAW};\n\
         \x20   int law = FWMAVCONTROLLER_LAW_PID, model = FWMAVPLANT_MODEL_IDENTIFIED;\n\
         \x20   return (int)(vr[0] + vr[1]) == 0 || law != 1 || model != 1;\n}\n",
    );
    let main = dir.join("main.c");
    std::fs::write(&main, source).unwrap();
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let out = std::process::Command::new(&cc)
        .args(["-std=c11", "-Wall", "-Wextra", "-Werror", "-pedantic", "-o"])
        .arg(dir.join("main"))
        .arg(&main)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {cc}: {e} (is a C compiler installed?)"));
    assert!(
        out.status.success(),
        "the headers do not compile:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let status = std::process::Command::new(dir.join("main"))
        .status()
        .unwrap();
    assert!(
        status.success(),
        "the constants have the values of the items"
    );
}
