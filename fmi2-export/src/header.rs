//! A C header of value references, for masters and firmware written in C.

use crate::description::Description;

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
            v.var_type.xml_name(),
            v.causality.xml_name(),
            unit,
            v.description.replace("*/", "* /"),
            v.name.to_ascii_uppercase(),
            v.vr
        ));
    }
    out.push_str(&format!("\n#endif /* {upper}_VALUE_REFERENCES_H */\n"));
    out
}
