//! A Markdown page of a model's interface, for readers who do not read modelDescription.xml.

use crate::description::Description;
use crate::variables::{Causality, Dependencies, Start, Variable};

/// Table cells are one line; `|` ends a cell and `<law>` would read as HTML.
fn cell(text: &str) -> String {
    text.replace('|', "\\|")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('\n', " ")
}

fn number(x: Option<f64>, integer: bool) -> String {
    match x {
        Some(x) if integer => format!("{}", x as i64),
        Some(x) => format!("{x:?}"),
        None => String::new(),
    }
}

fn start(v: &Variable) -> String {
    match &v.start {
        Some(Start::Real(x)) => format!("{x:?}"),
        Some(Start::Integer(x)) => match v.enumeration.as_ref().and_then(|e| e.item(*x)) {
            Some(item) => format!("{x} ({})", item.name),
            None => x.to_string(),
        },
        Some(Start::Boolean(x)) => x.to_string(),
        Some(Start::String(s)) if s.is_empty() => "\"\"".into(),
        Some(Start::String(s)) => format!("`{s}`"),
        None => String::new(),
    }
}

/// `Real`, or `Enumeration (mav_control.Law)`.
fn type_name(v: &Variable) -> String {
    match &v.enumeration {
        Some(e) => format!("Enumeration ({})", e.name),
        None => v.var_type.xml_name().to_owned(),
    }
}

/// One section per model: its default experiment, a table per causality in declaration order
/// (inputs, outputs, parameters), and the items of its Enumerations.
pub fn interface(d: &Description) -> String {
    let info = &d.info;
    let mut out = format!(
        "## {}\n\n{}.\n\nDefault experiment: start 0 s, stop {:?} s, communication step {:?} s. \
         {} variables.\n",
        info.model_name,
        info.description,
        info.default_stop_time,
        info.default_step_size,
        info.variables.len()
    );
    let outputs = || {
        info.variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
    };
    if outputs().all(|v| v.dependencies == Dependencies::None) {
        out.push_str(
            "\nNo output feeds through from an input within a step (`dependencies=\"\"`): \
             connecting this FMU to another makes no algebraic loop.\n",
        );
    }
    let groups = [
        ("Inputs", Causality::Input),
        ("Outputs", Causality::Output),
        ("Parameters", Causality::Parameter),
        ("Calculated parameters", Causality::CalculatedParameter),
        ("Locals", Causality::Local),
    ];
    for (title, causality) in groups {
        let vars: Vec<&Variable> = info
            .variables
            .iter()
            .filter(|v| v.causality == causality)
            .collect();
        if vars.is_empty() {
            continue;
        }
        out.push_str(&format!(
            "\n### {title}\n\n\
             | name | type | causality | variability | unit | min | max | start | description |\n\
             |---|---|---|---|---|---|---|---|---|\n"
        ));
        for v in vars {
            let integer = v.var_type == crate::VarType::Integer;
            out.push_str(&format!(
                "| `{}` | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                v.name,
                cell(&type_name(v)),
                v.causality.xml_name(),
                v.variability.xml_name(),
                cell(v.unit.as_deref().unwrap_or("")),
                match v.min {
                    Some(_) if v.min_exclusive => cell(&format!("> {}", number(v.min, integer))),
                    _ => number(v.min, integer),
                },
                number(v.max, integer),
                cell(&start(v)),
                cell(&v.description)
            ));
        }
    }
    let selectors: Vec<&Variable> = info
        .variables
        .iter()
        .filter(|v| v.enumeration.is_some())
        .collect();
    if !selectors.is_empty() {
        out.push_str(
            "\n### Enumeration items\n\n\
             The values each Enumeration variable accepts (set with fmi2SetInteger); any other \
             value is refused at the set call.\n\n\
             | variable | value | name | meaning |\n|---|---|---|---|\n",
        );
        for v in selectors {
            for item in v.enumeration.iter().flat_map(|e| &e.items) {
                out.push_str(&format!(
                    "| `{}` | {} | {} | {} |\n",
                    v.name,
                    item.value,
                    item.name,
                    cell(&item.description)
                ));
            }
        }
    }
    out
}
