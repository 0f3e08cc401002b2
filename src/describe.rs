//! The committed copies of each FMU's modelDescription.xml and value-reference header.

use crate::fmus;
use std::path::Path;

/// (file name, content) of every generated file.
pub fn generated() -> Vec<(String, String)> {
    fmus::shipped()
        .iter()
        .flat_map(|f| {
            let id = f.description.model_identifier();
            [
                (format!("{id}.xml"), f.description.xml()),
                (format!("{id}.h"), f.description.c_header()),
            ]
        })
        .collect()
}

pub fn run(out: &Path, check: bool) -> Result<(), String> {
    let mut stale = Vec::new();
    for (name, content) in generated() {
        let path = out.join(&name);
        let current = std::fs::read_to_string(&path).unwrap_or_default();
        if current == content {
            continue;
        }
        if check {
            stale.push(path.display().to_string());
        } else {
            std::fs::create_dir_all(out)
                .map_err(|e| format!("cannot create {}: {e}", out.display()))?;
            std::fs::write(&path, content)
                .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
            println!("wrote {}", path.display());
        }
    }
    if stale.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "{} differ from the variable tables; run `cargo run --release -- describe` and commit them",
            stale.join(", ")
        ))
    }
}
