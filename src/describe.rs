//! The committed files generated from each FMU's variable table: modelDescription.xml and the
//! value-reference header in `modelDescription/`, and the interface tables in
//! `docs/interface.md`.

use crate::fmus;
use anyhow::anyhow;
use std::path::{Path, PathBuf};

const INTERFACE_INTRO: &str = "\
# The FMUs' interface

Every variable of the two shipped FMI 2.0 Co-Simulation FMUs, as their variable tables declare \
it. This page is generated, like `modelDescription/*.xml` and `modelDescription/*.h`, by `cargo \
run --release -- describe`, and `tests/model_description.rs` fails when it is stale: do not edit \
it by hand. A parameter outside its min/max, an Enumeration value that is not one of its items, \
or a fixed parameter set after initialization is refused by the set call, with a log line that \
names the variable and what it accepts.
";

/// What the variable tables cannot say, per model identifier.
fn notes(id: &str) -> &'static str {
    match id {
        "FWMAVPlant" => {
            "\
With `model = 1` the identified model has no wind or payload input: those inputs do not act, \
and a warning says so once.\n"
        }
        "FWMAVController" => {
            "\
Only the selected law's `<law>.<plumbing>.*` gains are read; they start at the shipped tune \
(`mav-control/tuned.json`). The FMU state is the whole controller, learned rule base included, \
so get/set/serialize restores a trained controller exactly. The controller logs one warning \
when the communication step is not the 0.01 s its gains were tuned at.\n"
        }
        _ => "",
    }
}

/// (path relative to the workspace root, content) of every generated file.
pub fn generated() -> Vec<(PathBuf, String)> {
    let shipped = fmus::shipped();
    let mut files: Vec<(PathBuf, String)> = shipped
        .iter()
        .flat_map(|f| {
            let id = f.description.model_identifier();
            let dir = Path::new("modelDescription");
            [
                (dir.join(format!("{id}.xml")), f.description.xml()),
                (dir.join(format!("{id}.h")), f.description.c_header()),
            ]
        })
        .collect();
    let mut interface = String::from(INTERFACE_INTRO);
    for f in &shipped {
        interface.push('\n');
        interface.push_str(&f.description.markdown());
        let note = notes(f.description.model_identifier());
        if !note.is_empty() {
            interface.push_str(&format!("\n{note}"));
        }
    }
    files.push((PathBuf::from("docs/interface.md"), interface));
    files
}

/// Writes the generated files under `root` (the workspace root), or with `check` only reports
/// the ones that differ.
pub fn run(root: &Path, check: bool) -> anyhow::Result<()> {
    let mut stale = Vec::new();
    for (name, content) in generated() {
        let path = root.join(&name);
        let current = std::fs::read_to_string(&path).unwrap_or_default();
        if current == content {
            continue;
        }
        if check {
            stale.push(path.display().to_string());
        } else {
            if let Some(dir) = path.parent() {
                std::fs::create_dir_all(dir)
                    .map_err(|e| anyhow!("cannot create {}: {e}", dir.display()))?;
            }
            std::fs::write(&path, content)
                .map_err(|e| anyhow!("cannot write {}: {e}", path.display()))?;
            println!("wrote {}", path.display());
        }
    }
    if stale.is_empty() {
        Ok(())
    } else {
        Err(anyhow!(
            "{} differ from the variable tables; run `cargo run --release -- describe` and commit them",
            stale.join(", ")
        ))
    }
}
