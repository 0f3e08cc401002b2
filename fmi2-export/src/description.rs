//! A model's declared description, checked once and compiled into lookups, with its GUID.

use crate::units;
use crate::variables::{Causality, Enumeration, Initial, Start, ValueRef, VarType, Variable};

/// Log categories every FMU built on this layer declares (and fmi2SetDebugLogging accepts).
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logEvents",
        "Model events: clamped inputs, mode changes, learned-parameter reports",
    ),
    ("logStatusWarning", "Calls that returned fmi2Warning"),
    ("logStatusDiscard", "Calls that returned fmi2Discard"),
    ("logStatusError", "Calls that returned fmi2Error"),
    ("logStatusFatal", "Calls that returned fmi2Fatal"),
    ("logCalls", "Every FMI function call with its arguments"),
];

/// What a model declares about itself. Everything in modelDescription.xml comes from here.
#[derive(Clone, Debug)]
pub struct ModelInfo {
    pub model_identifier: &'static str,
    pub model_name: String,
    pub description: String,
    pub author: String,
    pub version: String,
    pub variables: Vec<Variable>,
    /// Instantiation is refused when fmuResourceLocation does not resolve to a directory.
    pub needs_resources: bool,
    pub default_stop_time: f64,
    pub default_step_size: f64,
}

impl ModelInfo {
    /// The Enumeration types of the variables, each once, in the order of first use.
    pub fn enumerations(&self) -> Vec<&Enumeration> {
        let mut types: Vec<&Enumeration> = Vec::new();
        for e in self.variables.iter().filter_map(|v| v.enumeration.as_ref()) {
            if !types.iter().any(|t| t.name == e.name) {
                types.push(e);
            }
        }
        types
    }
}

/// A checked [`ModelInfo`] with its GUID and value-reference lookups.
#[derive(Debug)]
pub struct Description {
    pub info: ModelInfo,
    pub guid: String,
    /// Per [`VarType`] (in enum order), index into `info.variables` by value reference.
    by_vr: [Vec<Option<usize>>; 4],
}

fn type_slot(t: VarType) -> usize {
    match t {
        VarType::Real => 0,
        VarType::Integer => 1,
        VarType::Boolean => 2,
        VarType::String => 3,
    }
}

/// Value references index dense tables, so they must stay small.
pub const MAX_VALUE_REFERENCE: ValueRef = 100_000;

impl Description {
    pub fn new(info: ModelInfo) -> Result<Self, String> {
        check(&info)?;
        let mut by_vr: [Vec<Option<usize>>; 4] = Default::default();
        for (i, v) in info.variables.iter().enumerate() {
            let table = &mut by_vr[type_slot(v.var_type)];
            let vr = v.vr as usize;
            if table.len() <= vr {
                table.resize(vr + 1, None);
            }
            table[vr] = Some(i);
        }
        let unsigned = crate::xml::model_description(&info, "");
        let guid = format!(
            "{{{}}}",
            uuid::Uuid::new_v5(&uuid::Uuid::NAMESPACE_OID, unsigned.as_bytes())
        );
        Ok(Description { info, guid, by_vr })
    }

    pub fn model_identifier(&self) -> &'static str {
        self.info.model_identifier
    }

    pub fn variable(&self, t: VarType, vr: ValueRef) -> Option<&Variable> {
        let index = (*self.by_vr[type_slot(t)].get(vr as usize)?)?;
        Some(&self.info.variables[index])
    }

    /// Size of the dense value table of a type (largest value reference + 1).
    pub fn table_len(&self, t: VarType) -> usize {
        self.by_vr[type_slot(t)].len()
    }

    pub fn variable_by_name(&self, name: &str) -> Option<&Variable> {
        self.info.variables.iter().find(|v| v.name == name)
    }

    /// modelDescription.xml, as packaged.
    pub fn xml(&self) -> String {
        crate::xml::model_description(&self.info, &self.guid)
    }

    /// A C header with the GUID and one `#define` per value reference.
    pub fn c_header(&self) -> String {
        crate::header::value_references(self)
    }

    /// The interface as Markdown tables (a `##` section), for the project's docs.
    pub fn markdown(&self) -> String {
        crate::doc::interface(self)
    }
}

fn check(info: &ModelInfo) -> Result<(), String> {
    let id = info.model_identifier;
    if id.is_empty() || !id.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return Err(format!(
            "modelIdentifier {id:?} must be a non-empty C identifier"
        ));
    }
    if !(info.default_step_size > 0.0 && info.default_stop_time > 0.0) {
        return Err("DefaultExperiment needs a positive stepSize and stopTime".into());
    }
    for (i, v) in info.variables.iter().enumerate() {
        let name = &v.name;
        if info.variables[..i].iter().any(|w| w.name == *name) {
            return Err(format!("variable name {name:?} is declared twice"));
        }
        if let Some(w) = info.variables[..i].iter().find(|w| w.vr == v.vr) {
            return Err(format!(
                "value reference {} is used by both {:?} and {name:?}",
                v.vr, w.name
            ));
        }
        if v.vr > MAX_VALUE_REFERENCE {
            return Err(format!("{name}: value reference {} is too large", v.vr));
        }
        if let Some(start) = &v.start {
            if start.var_type() != v.var_type {
                return Err(format!(
                    "{name}: start value type does not match the variable"
                ));
            }
            if let Start::Real(x) = start {
                if !x.is_finite() {
                    return Err(format!("{name}: start value must be finite"));
                }
            }
        }
        let needs_start = matches!(v.causality, Causality::Input | Causality::Parameter);
        if needs_start && v.start.is_none() {
            return Err(format!("{name}: inputs and parameters need a start value"));
        }
        if v.causality == Causality::Output
            && v.initial == Some(Initial::Exact)
            && v.start.is_none()
        {
            return Err(format!(
                "{name}: an output with initial=exact needs a start value"
            ));
        }
        if let Some(unit) = &v.unit {
            if units::lookup(unit).is_none() {
                return Err(format!(
                    "{name}: unit {unit:?} is not in the layer's unit table"
                ));
            }
        }
        if let (Some(lo), Some(hi)) = (v.min, v.max) {
            if lo > hi || (v.min_exclusive && lo == hi) {
                return Err(format!("{name}: the range {} is empty", v.range_text()));
            }
        }
        if v.min_exclusive && v.min.is_none() {
            return Err(format!("{name}: an exclusive minimum needs a minimum"));
        }
        // A parameter's start is what a set call would take (an Enumeration's: below).
        if let (Causality::Parameter, Some(Start::Real(x)), None) =
            (v.causality, &v.start, &v.enumeration)
        {
            v.admits(*x).map_err(|e| format!("{name}: start {e}"))?;
        }
        if let Some(e) = &v.enumeration {
            check_enumeration(v, e)?;
            if let Some(w) = info.variables.iter().find(|w| w.name == e.name) {
                return Err(format!(
                    "{name}: its type {:?} has the name of the variable {:?}",
                    e.name, w.name
                ));
            }
            let other = info.variables[..i]
                .iter()
                .filter_map(|w| w.enumeration.as_ref())
                .find(|f| f.name == e.name);
            if other.is_some_and(|f| f != e) {
                return Err(format!(
                    "{name}: the type {:?} is declared twice, differently",
                    e.name
                ));
            }
        }
        if let crate::Dependencies::On(list) = &v.dependencies {
            for dep in list {
                let is_input = info
                    .variables
                    .iter()
                    .any(|w| w.vr == *dep && w.causality == Causality::Input);
                if !is_input {
                    return Err(format!("{name}: dependency {dep} is not an input"));
                }
            }
        }
    }
    Ok(())
}

/// An enumeration is an Integer with a start among its items, each named once and valued once;
/// its items say what is allowed, so it has no min/max of its own.
fn check_enumeration(v: &Variable, e: &Enumeration) -> Result<(), String> {
    let name = &v.name;
    if v.var_type != VarType::Integer {
        return Err(format!(
            "{name}: only an Integer variable can be an Enumeration"
        ));
    }
    if v.min.is_some() || v.max.is_some() {
        return Err(format!(
            "{name}: an Enumeration's items are its range: no min/max"
        ));
    }
    if e.name.is_empty() || e.items.is_empty() {
        return Err(format!(
            "{name}: an Enumeration type needs a name and items"
        ));
    }
    for (j, item) in e.items.iter().enumerate() {
        let identifier = item
            .name
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic())
            && item
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !identifier {
            return Err(format!(
                "{name}: item name {:?} must be an identifier (it is one in C headers)",
                item.name
            ));
        }
        if e.items[..j].iter().any(|o| o.name == item.name) {
            return Err(format!("{name}: item name {:?} is used twice", item.name));
        }
        if e.items[..j].iter().any(|o| o.value >= item.value) {
            return Err(format!(
                "{name}: item values must increase (at {:?})",
                item.name
            ));
        }
    }
    match v.start {
        Some(Start::Integer(x)) if e.item(x).is_none() => Err(format!(
            "{name}: start value {x} is not one of {}",
            e.allowed()
        )),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Integer, Real};

    fn with(v: Variable) -> Result<Description, String> {
        Description::new(ModelInfo {
            model_identifier: "T",
            model_name: "T".into(),
            description: String::new(),
            author: String::new(),
            version: String::new(),
            variables: vec![v],
            needs_resources: false,
            default_stop_time: 1.0,
            default_step_size: 0.01,
        })
    }

    fn selector(start: i32, items: &[(i32, &'static str)]) -> Variable {
        let e = Enumeration::new("t.Mode", "A mode", items, |(v, n)| (v, n, ""));
        Variable::parameter("mode", Integer::new(1), start).enumeration(e)
    }

    #[test]
    fn an_enumeration_names_each_value_once_and_starts_at_one_of_them() {
        let both = [(0, "off"), (1, "on")];
        assert!(with(selector(1, &both)).is_ok());
        assert!(with(selector(2, &both)).is_err(), "a start that is no item");
        assert!(with(selector(0, &[(0, "off"), (1, "off")])).is_err());
        assert!(with(selector(0, &[(0, "off"), (0, "again")])).is_err());
        assert!(with(selector(0, &[(0, "off"), (1, "not an identifier")])).is_err());
        assert!(with(selector(0, &[])).is_err(), "no items");
        assert!(
            with(selector(0, &both).range(0.0, 1.0)).is_err(),
            "the items are the range"
        );
        let e = Enumeration::new("t.Mode", "", &both, |(v, n)| (v, n, ""));
        let real = Variable::parameter("gain", Real::new(1), 0.0).enumeration(e);
        assert!(with(real).is_err(), "only an Integer is an Enumeration");
    }

    #[test]
    fn a_range_admits_what_a_set_call_takes_and_the_start_lies_in_it() {
        let gain = |start| Variable::parameter("gain", Real::new(1), start).range(0.0, 10.0);
        let open = gain(1.0).min_exclusive();
        assert_eq!(open.range_text(), "(0, 10]");
        assert!(open
            .admits(0.0)
            .unwrap_err()
            .contains("value 0 is outside (0, 10]"));
        assert!(gain(1.0).admits(0.0).is_ok(), "a closed minimum is in");
        assert!(open.admits(10.0).is_ok() && open.admits(10.5).is_err());
        let unbounded = Variable::parameter("t", Real::new(1), 0.0).min(0.0);
        assert_eq!(unbounded.range_text(), "[0, inf)");
        let e = selector(0, &[(0, "off"), (1, "on")]);
        assert!(e.admits(1.0).is_ok());
        assert!(e
            .admits(0.5)
            .unwrap_err()
            .contains("not one of 0 = off, 1 = on"));
        assert!(e.admits(1e12).is_err());
        assert!(with(gain(1.0)).is_ok());
        assert!(with(gain(11.0)).is_err(), "a start outside the range");
        assert!(
            with(gain(0.0).min_exclusive()).is_err(),
            "a start on the excluded minimum"
        );
        let exclusive_without_min = Variable::parameter("gain", Real::new(1), 1.0).min_exclusive();
        assert!(with(exclusive_without_min).is_err());
    }

    #[test]
    fn a_type_is_declared_once_and_named_unlike_any_variable() {
        let info = |variables| ModelInfo {
            variables,
            ..with(selector(0, &[(0, "a")])).unwrap().info
        };
        let mode = |vr, items: &[(i32, &'static str)]| {
            let e = Enumeration::new("t.Mode", "", items, |(v, n)| (v, n, ""));
            Variable::parameter(&format!("mode{vr}"), Integer::new(vr), 0).enumeration(e)
        };
        let same = vec![mode(1, &[(0, "a")]), mode(2, &[(0, "a")])];
        let description = Description::new(info(same)).unwrap();
        assert_eq!(
            description.xml().matches("<SimpleType").count(),
            1,
            "one type, used twice"
        );
        let differ = vec![mode(1, &[(0, "a")]), mode(2, &[(0, "b")])];
        assert!(Description::new(info(differ)).is_err());
        let clash = vec![
            mode(1, &[(0, "a")]),
            Variable::parameter("t.Mode", Real::new(2), 0.0),
        ];
        assert!(Description::new(info(clash)).is_err());
    }
}
