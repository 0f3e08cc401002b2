//! `fwmav dist`: build each FMU's shared object with cargo and zip it with its
//! modelDescription.xml, documentation and resources into `<out>/<modelIdentifier>.fmu`.

use crate::fmus::{self, FmuSpec};
use fmi2_export::{Causality, Description, Start};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The workspace root (this package is at the root).
pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn release_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_root().join("target"))
        .join("release")
}

/// Build the shared object of `spec` (one cargo call each: `--example` would apply to all).
pub fn build(spec: &FmuSpec) -> Result<(), String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(&cargo)
        .current_dir(workspace_root())
        .args(["build", "--release"])
        .args(spec.cargo_args)
        .status()
        .map_err(|e| {
            format!(
                "cannot run {}: {e} (is cargo on PATH?)",
                Path::new(&cargo).display()
            )
        })?;
    if status.success() {
        Ok(())
    } else {
        Err(format!(
            "building {} failed ({status})",
            spec.description.model_identifier()
        ))
    }
}

pub fn run(out: &Path, trivial: bool) -> Result<(), String> {
    let mut specs = fmus::shipped();
    if trivial {
        specs.push(fmus::trivial());
    }
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    for spec in &specs {
        build(spec)?;
        let path = package(spec, out)?;
        println!("wrote {}", path.display());
    }
    write_ssp(out)
}

fn write_ssp(out: &Path) -> Result<(), String> {
    let shipped = fmus::shipped();
    let path = crate::ssp::package(out, &shipped[0].description, &shipped[1].description)?;
    println!("wrote {}", path.display());
    Ok(())
}

/// Build every shipped FMU and repackage those whose shared object is newer than the .fmu.
pub fn ensure(out: &Path) -> Result<(), String> {
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let mut repackaged = false;
    for spec in fmus::shipped() {
        build(&spec)?;
        let fmu = out.join(format!("{}.fmu", spec.description.model_identifier()));
        let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
        let newest_input = spec
            .resources
            .iter()
            .map(|(_, p)| modified(p))
            .chain([modified(&release_dir().join(&spec.artifact))])
            .max()
            .flatten();
        if modified(&fmu).is_none() || modified(&fmu) < newest_input {
            println!("wrote {}", package(&spec, out)?.display());
            repackaged = true;
        }
    }
    if repackaged || !out.join("AltitudeLoop.ssp").exists() {
        write_ssp(out)?;
    }
    Ok(())
}

/// Zip one FMU. The archive is written beside its final name and renamed, so an interrupted
/// run never leaves a truncated .fmu.
pub fn package(spec: &FmuSpec, out: &Path) -> Result<PathBuf, String> {
    let d = &spec.description;
    let id = d.model_identifier();
    let so = release_dir().join(&spec.artifact);
    let binary = std::fs::read(&so).map_err(|e| format!("cannot read {}: {e}", so.display()))?;
    let mut resources = Vec::new();
    for (name, source) in &spec.resources {
        let bytes = std::fs::read(source).map_err(|e| {
            format!(
                "cannot read the resource {}: {e} (run `cargo run --release -- identify --install` to produce it)",
                source.display()
            )
        })?;
        resources.push((name, bytes));
    }
    let path = out.join(format!("{id}.fmu"));
    let partial = out.join(format!(".{id}.fmu.partial"));
    let write = || -> zip::result::ZipResult<()> {
        let file = std::fs::File::create(&partial)?;
        let mut zip = zip::ZipWriter::new(file);
        let options = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated);
        let mut add = |name: &str, bytes: &[u8]| -> zip::result::ZipResult<()> {
            zip.start_file(name, options)?;
            zip.write_all(bytes)?;
            Ok(())
        };
        add("modelDescription.xml", d.xml().as_bytes())?;
        add(&format!("binaries/linux64/{id}.so"), &binary)?;
        add("documentation/index.html", documentation(d).as_bytes())?;
        for (name, bytes) in &resources {
            add(&format!("resources/{name}"), bytes)?;
        }
        add(&format!("documentation/{id}.h"), d.c_header().as_bytes())?;
        zip.finish()?;
        Ok(())
    };
    write().map_err(|e| format!("cannot write {}: {e}", partial.display()))?;
    std::fs::rename(&partial, &path)
        .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(path)
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A short page: what the FMU is and its variables, from the same table as the XML.
fn documentation(d: &Description) -> String {
    let info = &d.info;
    let mut rows = String::new();
    for v in &info.variables {
        let start = match &v.start {
            Some(Start::Real(x)) => x.to_string(),
            Some(Start::Integer(x)) => x.to_string(),
            Some(Start::Boolean(x)) => x.to_string(),
            Some(Start::String(x)) => format!("\"{x}\""),
            None => String::new(),
        };
        let range = match (v.min, v.max) {
            (None, None) => String::new(),
            (lo, hi) => format!(
                "[{}, {}]",
                lo.map_or("-inf".into(), |x| x.to_string()),
                hi.map_or("inf".into(), |x| x.to_string())
            ),
        };
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&v.name),
            v.vr,
            v.causality.xml_name(),
            v.var_type.xml_name(),
            escape(v.unit.as_deref().unwrap_or("")),
            escape(&start),
            escape(&range),
            escape(&v.description)
        ));
    }
    let outputs = info
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .count();
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{id}</title></head><body>\n\
         <h1>{id}</h1>\n<p>{desc}</p>\n\
         <p>FMI 2.0 Co-Simulation, version {version}, GUID <code>{guid}</code>. Default communication step \
         {step} s. {outputs} outputs, all computed from the state at the end of a step (no direct \
         feedthrough). FMU state get/set and serialization are supported.</p>\n\
         <table border=\"1\" cellpadding=\"3\"><tr><th>name</th><th>value reference</th><th>causality</th>\
         <th>type</th><th>unit</th><th>start</th><th>range</th><th>description</th></tr>\n{rows}</table>\n\
         </body></html>\n",
        id = escape(info.model_identifier),
        desc = escape(&info.description),
        version = escape(&info.version),
        guid = escape(&d.guid),
        step = info.default_step_size,
    )
}
