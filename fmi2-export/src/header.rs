//! A C header of value references, for masters and firmware written in C.

use crate::description::Description;

/// `pid.plain.kp` -> `PID_PLAIN_KP`: a name as part of a C macro name.
fn macro_part(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_uppercase()
            } else {
                '_'
            }
        })
        .collect()
}

pub fn value_references(d: &Description) -> String {
    let id = d.model_identifier();
    let upper = id.to_ascii_uppercase();
    let mut out = format!(
        "/* Value references of {id}.fmu, generated from its variable table by fwmav. Do not edit. */\n\
         #ifndef {upper}_VALUE_REFERENCES_H\n#define {upper}_VALUE_REFERENCES_H\n\n\
         #define {upper}_GUID \"{}\"\n\n",
        d.guid
    );
    for v in &d.info.variables {
        let unit = v
            .unit
            .as_deref()
            .map(|u| format!(" [{u}]"))
            .unwrap_or_default();
        out.push_str(&format!(
            "/* {} {}{}: {} */\n#define {upper}_VR_{} {}u\n",
            v.xml_type(),
            v.causality.xml_name(),
            unit,
            v.description.replace("*/", "* /"),
            macro_part(&v.name),
            v.vr
        ));
        for item in v.enumeration.iter().flat_map(|e| &e.items) {
            out.push_str(&format!(
                "#define {upper}_{}_{} {}\n",
                macro_part(&v.name),
                macro_part(&item.name),
                item.value
            ));
        }
    }
    out.push_str(&format!("\n#endif /* {upper}_VALUE_REFERENCES_H */\n"));
    out
}
