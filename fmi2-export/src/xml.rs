//! modelDescription.xml written from a [`ModelInfo`] with quick-xml.

use crate::description::{ModelInfo, LOG_CATEGORIES};
use crate::units;
use crate::variables::{Causality, Dependencies, Initial, Start};
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;

fn real(x: f64) -> String {
    // Rust's shortest round-trip formatting, valid as xs:double.
    format!("{x:?}")
}

struct Xml(Writer<Vec<u8>>);

impl Xml {
    fn open(&mut self, name: &str, attrs: &[(&str, String)]) {
        let e = Self::element(name, attrs);
        self.0.write_event(Event::Start(e)).expect("write to Vec");
    }
    fn empty(&mut self, name: &str, attrs: &[(&str, String)]) {
        let e = Self::element(name, attrs);
        self.0.write_event(Event::Empty(e)).expect("write to Vec");
    }
    fn close(&mut self, name: &str) {
        self.0
            .write_event(Event::End(BytesEnd::new(name)))
            .expect("write to Vec");
    }
    fn element<'a>(name: &'a str, attrs: &'a [(&str, String)]) -> BytesStart<'a> {
        BytesStart::new(name).with_attributes(attrs.iter().map(|(k, v)| (*k, v.as_str())))
    }
}

/// The document, with `guid` as given (the GUID itself is derived from the document written
/// with an empty one).
pub fn model_description(info: &ModelInfo, guid: &str) -> String {
    let mut x = Xml(Writer::new_with_indent(Vec::new(), b' ', 2));
    x.0.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
        .expect("write to Vec");
    x.open(
        "fmiModelDescription",
        &[
            ("fmiVersion", "2.0".into()),
            ("modelName", info.model_name.clone()),
            ("guid", guid.into()),
            ("description", info.description.clone()),
            ("author", info.author.clone()),
            ("version", info.version.clone()),
            (
                "generationTool",
                format!("fwmav fmi2-export {}", env!("CARGO_PKG_VERSION")),
            ),
            ("variableNamingConvention", "flat".into()),
            ("numberOfEventIndicators", "0".into()),
        ],
    );
    x.empty(
        "CoSimulation",
        &[
            ("modelIdentifier", info.model_identifier.into()),
            ("needsExecutionTool", "false".into()),
            ("canHandleVariableCommunicationStepSize", "true".into()),
            ("canInterpolateInputs", "false".into()),
            ("maxOutputDerivativeOrder", "0".into()),
            ("canRunAsynchronuously", "false".into()),
            ("canBeInstantiatedOnlyOncePerProcess", "false".into()),
            ("canNotUseMemoryManagementFunctions", "true".into()),
            ("canGetAndSetFMUstate", "true".into()),
            ("canSerializeFMUstate", "true".into()),
            ("providesDirectionalDerivative", "false".into()),
        ],
    );

    let mut used_units: Vec<&str> = Vec::new();
    for v in &info.variables {
        if let Some(u) = v.unit.as_deref() {
            if !used_units.contains(&u) {
                used_units.push(u);
            }
        }
    }
    used_units.sort_unstable();
    if !used_units.is_empty() {
        x.open("UnitDefinitions", &[]);
        for name in used_units {
            let def = units::lookup(name).expect("units are checked by Description::new");
            x.open("Unit", &[("name", name.into())]);
            let mut base = Vec::new();
            for (key, exp) in [("kg", def.kg), ("m", def.m), ("s", def.s), ("rad", def.rad)] {
                if exp != 0 {
                    base.push((key, exp.to_string()));
                }
            }
            if def.factor != 1.0 {
                base.push(("factor", real(def.factor)));
            }
            x.empty("BaseUnit", &base);
            x.close("Unit");
        }
        x.close("UnitDefinitions");
    }

    let types = info.enumerations();
    if !types.is_empty() {
        x.open("TypeDefinitions", &[]);
        for e in types {
            let mut attrs = vec![("name", e.name.clone())];
            if !e.description.is_empty() {
                attrs.push(("description", e.description.clone()));
            }
            x.open("SimpleType", &attrs);
            x.open("Enumeration", &[]);
            for item in &e.items {
                let mut attrs = vec![
                    ("name", item.name.clone()),
                    ("value", item.value.to_string()),
                ];
                if !item.description.is_empty() {
                    attrs.push(("description", item.description.clone()));
                }
                x.empty("Item", &attrs);
            }
            x.close("Enumeration");
            x.close("SimpleType");
        }
        x.close("TypeDefinitions");
    }

    x.open("LogCategories", &[]);
    for (name, description) in LOG_CATEGORIES {
        x.empty(
            "Category",
            &[
                ("name", (*name).into()),
                ("description", (*description).into()),
            ],
        );
    }
    x.close("LogCategories");

    x.empty(
        "DefaultExperiment",
        &[
            ("startTime", "0".into()),
            ("stopTime", real(info.default_stop_time)),
            ("stepSize", real(info.default_step_size)),
        ],
    );

    x.open("ModelVariables", &[]);
    for (i, v) in info.variables.iter().enumerate() {
        x.0.write_event(Event::Comment(quick_xml::events::BytesText::new(&format!(
            " Index {} ",
            i + 1
        ))))
        .expect("write to Vec");
        let mut attrs = vec![
            ("name", v.name.clone()),
            ("valueReference", v.vr.to_string()),
        ];
        if !v.description.is_empty() {
            attrs.push(("description", v.description.clone()));
        }
        attrs.push(("causality", v.causality.xml_name().into()));
        attrs.push(("variability", v.variability.xml_name().into()));
        if let Some(initial) = v.initial {
            attrs.push(("initial", initial.xml_name().into()));
        }
        x.open("ScalarVariable", &attrs);
        let mut type_attrs = Vec::new();
        if let Some(e) = &v.enumeration {
            type_attrs.push(("declaredType", e.name.clone()));
        }
        if let Some(u) = &v.unit {
            type_attrs.push(("unit", u.clone()));
        }
        let bound = |b: f64| match v.var_type {
            crate::VarType::Integer => format!("{}", b as i64),
            _ => real(b),
        };
        if let Some(lo) = v.min {
            type_attrs.push(("min", bound(lo)));
        }
        if let Some(hi) = v.max {
            type_attrs.push(("max", bound(hi)));
        }
        match &v.start {
            Some(Start::Real(s)) => type_attrs.push(("start", real(*s))),
            Some(Start::Integer(s)) => type_attrs.push(("start", s.to_string())),
            Some(Start::Boolean(s)) => type_attrs.push(("start", s.to_string())),
            Some(Start::String(s)) => type_attrs.push(("start", s.clone())),
            None => {}
        }
        x.empty(v.xml_type(), &type_attrs);
        x.close("ScalarVariable");
    }
    x.close("ModelVariables");

    let index_of = |vr| {
        info.variables
            .iter()
            .position(|w| w.vr == vr)
            .expect("dependencies are checked by Description::new")
            + 1
    };
    x.open("ModelStructure", &[]);
    let outputs: Vec<(usize, &crate::Variable)> = info
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .collect();
    if !outputs.is_empty() {
        x.open("Outputs", &[]);
        for (i, v) in &outputs {
            let mut attrs = vec![("index", (i + 1).to_string())];
            match &v.dependencies {
                Dependencies::None => attrs.push(("dependencies", String::new())),
                Dependencies::On(list) => {
                    let mut idx: Vec<usize> = list.iter().map(|vr| index_of(*vr)).collect();
                    idx.sort_unstable();
                    let text: Vec<String> = idx.iter().map(ToString::to_string).collect();
                    attrs.push(("dependencies", text.join(" ")));
                }
                Dependencies::All => {}
            }
            x.empty("Unknown", &attrs);
        }
        x.close("Outputs");
    }
    let initial_unknowns: Vec<usize> = info
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| {
            (v.causality == Causality::Output
                && matches!(v.initial, Some(Initial::Approx | Initial::Calculated)))
                || v.causality == Causality::CalculatedParameter
        })
        .map(|(i, _)| i + 1)
        .collect();
    if !initial_unknowns.is_empty() {
        x.open("InitialUnknowns", &[]);
        for i in initial_unknowns {
            x.empty("Unknown", &[("index", i.to_string())]);
        }
        x.close("InitialUnknowns");
    }
    x.close("ModelStructure");
    x.close("fmiModelDescription");
    let mut text = String::from_utf8(x.0.into_inner()).expect("quick-xml writes UTF-8");
    text.push('\n');
    text
}
