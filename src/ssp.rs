//! `dist/AltitudeLoop.ssp`: an SSP 1.0 package of the closed loop, the two FMUs with every
//! same-named output and input connected, for SSP tools and FMPy's `simulate_ssp`, with the
//! FMUs' default experiment and the paper's protocol bound as a parameter set
//! ([`PARAMETER_SET`]).

use fmi2_export::{Causality, Description, Start, VarType};
use mav_control::ReferenceChoice;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;
use std::io::Write as _;
use std::path::{Path, PathBuf};

const NS: [(&str, &str); 3] = [
    (
        "xmlns:ssd",
        "http://ssp-standard.org/SSP1/SystemStructureDescription",
    ),
    (
        "xmlns:ssc",
        "http://ssp-standard.org/SSP1/SystemStructureCommon",
    ),
    (
        "xmlns:ssv",
        "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    ),
];

/// The parameter set the SSD binds, in the package.
pub const PARAMETER_SET: &str = "resources/PaperProtocol.ssv";

/// The built-in reference the bound protocol flies: the paper's 5u(t)+5u(t-20).
pub const PROTOCOL_REFERENCE: ReferenceChoice = ReferenceChoice::Staircase;

/// The annotation of the SSD's DefaultExperiment that carries the communication step.
pub const STEP_ANNOTATION: &str = "fwmav.CommunicationStep";
const STEP_NAMESPACE: &str = "urn:fwmav:ssp";

/// Is `v` of `from` connected to a same-named variable of the other description?
fn connected(v: &fmi2_export::Variable, other: &Description) -> bool {
    let wanted = match v.causality {
        Causality::Output => Causality::Input,
        Causality::Input => Causality::Output,
        _ => return false,
    };
    v.var_type == VarType::Real
        && other
            .variable_by_name(&v.name)
            .is_some_and(|w| w.causality == wanted && w.var_type == v.var_type)
}

/// The loop's experiment (stop time, communication step), s: the one both FMUs declare.
pub fn default_experiment(
    plant: &Description,
    controller: &Description,
) -> Result<(f64, f64), String> {
    let of = |d: &Description| (d.info.default_stop_time, d.info.default_step_size);
    if of(plant) != of(controller) {
        return Err(format!(
            "the FMUs declare different default experiments: {} (stop, step) {:?}, {} {:?}",
            plant.model_identifier(),
            of(plant),
            controller.model_identifier(),
            of(controller)
        ));
    }
    Ok(of(plant))
}

/// The paper's protocol (src/paper.rs) as an SSP parameter set: the plant starts in trim, its
/// `amplitude_0` at the controller's `hover_amplitude`, and the controller flies
/// [`PROTOCOL_REFERENCE`]. Names are `element.variable`, as a binding on the system reads them.
///
/// The reference is an `ssv:Integer` (its value), not an `ssv:Enumeration` (its item name):
/// FMPy 0.3.32 sets an Enumeration parameter with `int(value)`, and every SSP tool sets an FMI
/// Enumeration with fmi2SetInteger, so the value is what both understand.
pub fn parameter_set(plant: &Description, controller: &Description) -> Result<String, String> {
    let hover = match controller
        .variable_by_name("hover_amplitude")
        .and_then(|v| v.start.as_ref())
    {
        Some(Start::Real(x)) => *x,
        _ => return Err("FWMAVController declares no Real hover_amplitude start".into()),
    };
    let values = [
        (
            "plant",
            plant,
            "amplitude_0",
            "ssv:Real",
            format!("{hover:?}"),
        ),
        (
            "controller",
            controller,
            "reference",
            "ssv:Integer",
            PROTOCOL_REFERENCE.code().to_string(),
        ),
    ];
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    let mut ev = |e: Event| w.write_event(e).expect("write to Vec");
    ev(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)));
    ev(Event::Start(
        BytesStart::new("ssv:ParameterSet").with_attributes([
            ("xmlns:ssv", NS[2].1),
            ("version", "1.0"),
            ("name", "PaperProtocol"),
        ]),
    ));
    ev(Event::Start(BytesStart::new("ssv:Parameters")));
    for (element, d, name, kind, value) in &values {
        let parameter = d
            .variable_by_name(name)
            .is_some_and(|v| v.causality == Causality::Parameter);
        if !parameter {
            return Err(format!("{} has no parameter {name}", d.model_identifier()));
        }
        let full = format!("{element}.{name}");
        ev(Event::Start(
            BytesStart::new("ssv:Parameter").with_attributes([("name", full.as_str())]),
        ));
        ev(Event::Empty(
            BytesStart::new(*kind).with_attributes([("value", value.as_str())]),
        ));
        ev(Event::End(BytesEnd::new("ssv:Parameter")));
    }
    ev(Event::End(BytesEnd::new("ssv:Parameters")));
    ev(Event::End(BytesEnd::new("ssv:ParameterSet")));
    let mut text = String::from_utf8(w.into_inner()).expect("UTF-8");
    text.push('\n');
    Ok(text)
}

/// The SSD of the loop: components `plant` and `controller` with their Real outputs and their
/// connected Real inputs. Unconnected inputs are left out: FMPy 0.3.32's `get_connections`
/// wires an input without a connection to the previous connection's source.
pub fn system_structure(plant: &Description, controller: &Description) -> Result<String, String> {
    let (stop_time, step) = default_experiment(plant, controller)?;
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    let mut ev = |e: Event| w.write_event(e).expect("write to Vec");
    ev(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)));
    let mut root = BytesStart::new("ssd:SystemStructureDescription");
    for (k, v) in NS {
        root.push_attribute((k, v));
    }
    root.push_attribute(("version", "1.0"));
    root.push_attribute(("name", "AltitudeLoop"));
    ev(Event::Start(root));
    ev(Event::Start(
        BytesStart::new("ssd:System").with_attributes([("name", "AltitudeLoop")]),
    ));
    ev(Event::Start(BytesStart::new("ssd:ParameterBindings")));
    ev(Event::Empty(
        BytesStart::new("ssd:ParameterBinding").with_attributes([("source", PARAMETER_SET)]),
    ));
    ev(Event::End(BytesEnd::new("ssd:ParameterBindings")));
    ev(Event::Start(BytesStart::new("ssd:Elements")));
    let components = [("plant", plant), ("controller", controller)];
    for (i, (name, d)) in components.iter().enumerate() {
        let other = components[1 - i].1;
        let source = format!("resources/{}.fmu", d.model_identifier());
        ev(Event::Start(
            BytesStart::new("ssd:Component").with_attributes([
                ("name", *name),
                ("type", "application/x-fmu-sharedlibrary"),
                ("source", source.as_str()),
            ]),
        ));
        ev(Event::Start(BytesStart::new("ssd:Connectors")));
        let declared = |v: &&fmi2_export::Variable| {
            (v.causality == Causality::Output && v.var_type == VarType::Real) || connected(v, other)
        };
        for v in d.info.variables.iter().filter(declared) {
            let kind = if v.causality == Causality::Input {
                "input"
            } else {
                "output"
            };
            ev(Event::Start(
                BytesStart::new("ssd:Connector")
                    .with_attributes([("name", v.name.as_str()), ("kind", kind)]),
            ));
            ev(Event::Empty(BytesStart::new("ssc:Real")));
            ev(Event::End(BytesEnd::new("ssd:Connector")));
        }
        ev(Event::End(BytesEnd::new("ssd:Connectors")));
        ev(Event::End(BytesEnd::new("ssd:Component")));
    }
    ev(Event::End(BytesEnd::new("ssd:Elements")));
    ev(Event::Start(BytesStart::new("ssd:Connections")));
    for (from, src) in components {
        for (to, dst) in components {
            if from == to {
                continue;
            }
            for v in src
                .info
                .variables
                .iter()
                .filter(|v| v.causality == Causality::Output)
            {
                let connected = dst
                    .variable_by_name(&v.name)
                    .is_some_and(|w| w.causality == Causality::Input && w.var_type == v.var_type);
                if connected {
                    ev(Event::Empty(
                        BytesStart::new("ssd:Connection").with_attributes([
                            ("startElement", from),
                            ("startConnector", v.name.as_str()),
                            ("endElement", to),
                            ("endConnector", v.name.as_str()),
                        ]),
                    ));
                }
            }
        }
    }
    ev(Event::End(BytesEnd::new("ssd:Connections")));
    ev(Event::End(BytesEnd::new("ssd:System")));
    let stop = format!("{stop_time:?}");
    ev(Event::Start(
        BytesStart::new("ssd:DefaultExperiment")
            .with_attributes([("startTime", "0.0"), ("stopTime", stop.as_str())]),
    ));
    // SSP 1.0's DefaultExperiment has no step; the FMUs' stepSize goes into an annotation
    // (the standard's extension point) that a reader may use and any tool may ignore.
    ev(Event::Start(BytesStart::new("ssd:Annotations")));
    ev(Event::Start(
        BytesStart::new("ssc:Annotation").with_attributes([("type", STEP_ANNOTATION)]),
    ));
    let step = format!("{step:?}");
    ev(Event::Empty(
        BytesStart::new("fwmav:CommunicationStep")
            .with_attributes([("xmlns:fwmav", STEP_NAMESPACE), ("stepSize", step.as_str())]),
    ));
    ev(Event::End(BytesEnd::new("ssc:Annotation")));
    ev(Event::End(BytesEnd::new("ssd:Annotations")));
    ev(Event::End(BytesEnd::new("ssd:DefaultExperiment")));
    ev(Event::End(BytesEnd::new("ssd:SystemStructureDescription")));
    let mut text = String::from_utf8(w.into_inner()).expect("UTF-8");
    text.push('\n');
    Ok(text)
}

/// Zip the SSD with the two packaged FMUs from `dist`.
pub fn package(
    dist: &Path,
    plant: &Description,
    controller: &Description,
) -> Result<PathBuf, String> {
    let path = dist.join("AltitudeLoop.ssp");
    let partial = dist.join(".AltitudeLoop.ssp.partial");
    let ssd = system_structure(plant, controller)?;
    let ssv = parameter_set(plant, controller)?;
    let write = || -> Result<(), String> {
        let file = std::fs::File::create(&partial).map_err(|e| e.to_string())?;
        let mut zip = zip::ZipWriter::new(file);
        let options = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated);
        zip.start_file("SystemStructure.ssd", options)
            .map_err(|e| e.to_string())?;
        zip.write_all(ssd.as_bytes()).map_err(|e| e.to_string())?;
        zip.start_file(PARAMETER_SET, options)
            .map_err(|e| e.to_string())?;
        zip.write_all(ssv.as_bytes()).map_err(|e| e.to_string())?;
        for d in [plant, controller] {
            let id = d.model_identifier();
            let bytes = std::fs::read(dist.join(format!("{id}.fmu")))
                .map_err(|e| format!("{id}.fmu: {e}"))?;
            // Stored: the .fmu is already compressed.
            let stored = zip::write::SimpleFileOptions::default()
                .compression_method(zip::CompressionMethod::Stored);
            zip.start_file(format!("resources/{id}.fmu"), stored)
                .map_err(|e| e.to_string())?;
            zip.write_all(&bytes).map_err(|e| e.to_string())?;
        }
        zip.finish().map_err(|e| e.to_string())?;
        Ok(())
    };
    write().map_err(|e| format!("cannot write {}: {e}", partial.display()))?;
    std::fs::rename(&partial, &path)
        .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shipped() -> (Description, Description) {
        let mut fmus = crate::fmus::shipped().into_iter().map(|f| f.description);
        (fmus.next().unwrap(), fmus.next().unwrap())
    }

    #[test]
    fn the_system_runs_the_fmus_default_experiment() {
        let (plant, controller) = shipped();
        assert_eq!(default_experiment(&plant, &controller), Ok((40.0, 0.01)));
        let ssd = system_structure(&plant, &controller).unwrap();
        assert!(ssd.contains(r#"<ssd:DefaultExperiment startTime="0.0" stopTime="40.0">"#));
        assert!(ssd.contains(&format!(r#"<ssc:Annotation type="{STEP_ANNOTATION}">"#)));
        assert!(ssd.contains(r#"stepSize="0.01""#), "{ssd}");
    }

    #[test]
    fn the_system_binds_the_paper_protocol() {
        let (plant, controller) = shipped();
        let ssd = system_structure(&plant, &controller).unwrap();
        assert!(ssd.contains(&format!(
            r#"<ssd:ParameterBinding source="{PARAMETER_SET}"/>"#
        )));
        let ssv = parameter_set(&plant, &controller).unwrap();
        let hover = format!("{:?}", mav_control::DEFAULT_HOVER_AMPLITUDE_DEG);
        for (name, value) in [
            (
                "plant.amplitude_0",
                format!(r#"<ssv:Real value="{hover}"/>"#),
            ),
            ("controller.reference", r#"<ssv:Integer value="5"/>"#.into()),
        ] {
            let parameter = format!("<ssv:Parameter name=\"{name}\">\n      {value}");
            assert!(ssv.contains(&parameter), "{parameter} in\n{ssv}");
        }
    }

    #[test]
    fn fmus_that_disagree_on_the_experiment_make_no_system() {
        let (plant, controller) = shipped();
        let longer = Description::new(fmi2_export::ModelInfo {
            default_stop_time: 60.0,
            ..plant.info.clone()
        })
        .unwrap();
        let e = system_structure(&longer, &controller).unwrap_err();
        assert!(e.contains("different default experiments"), "{e}");
    }
}
