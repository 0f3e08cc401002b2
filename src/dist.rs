//! `fwmav dist`: build each FMU's binary for every platform asked for (by default every one
//! whose toolchain is on this machine), check each binary, and zip them with its
//! modelDescription.xml, documentation and resources into `<out>/<modelIdentifier>.fmu`.

use crate::binary_check;
use crate::cross;
use crate::fmus::{self, FmuSpec};
use crate::platform::Platform;
use anyhow::anyhow;
use fmi2_export::{Causality, Description, Start};
use std::collections::BTreeSet;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// The workspace root (this package is at the root).
pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Build the Linux shared object of `spec` (one cargo call each: `--example` would apply to all).
pub fn build(spec: &FmuSpec) -> anyhow::Result<()> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(&cargo)
        .current_dir(workspace_root())
        .args(["build", "--release"])
        .args(spec.cargo_args)
        .status()
        .map_err(|e| {
            anyhow!(
                "cannot run {}: {e} (is cargo on PATH?)",
                Path::new(&cargo).display()
            )
        })?;
    if status.success() {
        Ok(())
    } else {
        Err(anyhow!(
            "building {} failed ({status})",
            spec.description.model_identifier()
        ))
    }
}

/// The platforms to build: all of `requested`, each of which must have its toolchain here, or
/// when nothing was requested every platform whose toolchain is here.
pub fn choose(requested: Option<&[Platform]>) -> anyhow::Result<BTreeSet<Platform>> {
    match requested {
        Some(list) => {
            let missing: Vec<String> = list
                .iter()
                .filter_map(|p| cross::missing(*p).map(|why| format!("cannot build {p}: {why}")))
                .collect();
            if missing.is_empty() {
                Ok(list.iter().copied().collect())
            } else {
                Err(anyhow!(missing.join("; ")))
            }
        }
        None => Ok(Platform::ALL
            .into_iter()
            .filter(|p| match cross::missing(*p) {
                Some(why) => {
                    println!("not building {p}: {why}");
                    false
                }
                None => true,
            })
            .collect()),
    }
}

/// One FMU's binaries: the platform and the file cargo wrote.
type Binaries = Vec<(Platform, PathBuf)>;

/// Cross-builds the non-Linux `platforms` of `specs` (the cargo examples stay Linux-only),
/// adding each binary to its FMU's list.
fn cross_build(
    specs: &[FmuSpec],
    platforms: &BTreeSet<Platform>,
    binaries: &mut [Binaries],
) -> anyhow::Result<()> {
    let packages: Vec<usize> = (0..specs.len()).filter(|&i| !specs[i].example).collect();
    for &platform in platforms.iter().filter(|p| **p != Platform::Linux64) {
        let started = Instant::now();
        let chosen: Vec<&FmuSpec> = packages.iter().map(|&i| &specs[i]).collect();
        for (i, path) in packages.iter().zip(cross::build(platform, &chosen)?) {
            binaries[*i].push((platform, path));
        }
        println!(
            "built the {platform} binaries in {:.0} s",
            started.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

pub fn run(out: &Path, trivial: bool, requested: Option<&[Platform]>) -> anyhow::Result<()> {
    let platforms = choose(requested)?;
    let mut specs = fmus::shipped();
    if trivial {
        specs.push(fmus::trivial());
    }
    std::fs::create_dir_all(out).map_err(|e| anyhow!("cannot create {}: {e}", out.display()))?;
    let mut binaries: Vec<Binaries> = vec![Vec::new(); specs.len()];
    if platforms.contains(&Platform::Linux64) {
        for (spec, b) in specs.iter().zip(&mut binaries) {
            build(spec)?;
            b.push((Platform::Linux64, spec.host_binary()));
        }
    }
    cross_build(&specs, &platforms, &mut binaries)?;
    for (spec, b) in specs.iter().zip(&binaries) {
        if b.is_empty() {
            continue;
        }
        let path = package(spec, out, b)?;
        println!("wrote {} ({})", path.display(), platform_list(b));
    }
    write_ssp(out)
}

fn platform_list(binaries: &Binaries) -> String {
    let names: Vec<&str> = binaries.iter().map(|(p, _)| p.folder()).collect();
    names.join(", ")
}

fn write_ssp(out: &Path) -> anyhow::Result<()> {
    let fmus::Shipped { plant, controller } = fmus::plant_and_controller();
    let path = crate::ssp::package(out, &plant.description, &controller.description)
        .map_err(anyhow::Error::msg)?;
    println!("wrote {}", path.display());
    Ok(())
}

/// The platforms an existing .fmu carries binaries for (none if it cannot be read).
pub fn carried(fmu: &Path) -> BTreeSet<Platform> {
    let Ok(archive) = std::fs::File::open(fmu).map(zip::ZipArchive::new) else {
        return BTreeSet::new();
    };
    archive
        .map(|a| {
            a.file_names()
                .filter_map(Platform::of_archive_path)
                .collect()
        })
        .unwrap_or_default()
}

/// Build every shipped FMU and repackage those whose Linux binary or resources are newer than
/// the .fmu, with the platforms the .fmu carried (and linux64, which the built-in master needs).
pub fn ensure(out: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(out).map_err(|e| anyhow!("cannot create {}: {e}", out.display()))?;
    let mut repackaged = false;
    for spec in fmus::shipped() {
        build(&spec)?;
        let fmu = out.join(format!("{}.fmu", spec.description.model_identifier()));
        let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
        let newest_input = spec
            .resources
            .iter()
            .map(|(_, p)| modified(p))
            .chain([modified(&spec.host_binary())])
            .max()
            .flatten();
        if modified(&fmu).is_none() || modified(&fmu) < newest_input {
            let mut binaries = vec![vec![(Platform::Linux64, spec.host_binary())]];
            let specs = [spec];
            cross_build(&specs, &carried(&fmu), &mut binaries)?;
            let path = package(&specs[0], out, &binaries[0])?;
            println!("wrote {} ({})", path.display(), platform_list(&binaries[0]));
            repackaged = true;
        }
    }
    if repackaged || !out.join("AltitudeLoop.ssp").exists() {
        write_ssp(out)?;
    }
    Ok(())
}

/// Zip one FMU, after checking each binary for its platform. The archive is written beside its
/// final name and renamed, so an interrupted run never leaves a truncated .fmu.
pub fn package(spec: &FmuSpec, out: &Path, binaries: &Binaries) -> anyhow::Result<PathBuf> {
    let d = &spec.description;
    let id = d.model_identifier();
    let mut entries = Vec::new();
    for (platform, file) in binaries {
        let bytes =
            std::fs::read(file).map_err(|e| anyhow!("cannot read {}: {e}", file.display()))?;
        binary_check::check(*platform, &bytes)
            .map_err(|e| anyhow!("{} is not fit to ship: {e}", file.display()))?;
        entries.push((platform.archive_path(id), bytes));
    }
    for (name, source) in &spec.resources {
        let bytes = std::fs::read(source).map_err(|e| {
            anyhow!(
                "cannot read the resource {}: {e} (run `cargo run --release -- identify --config {} --install` to produce it)",
                source.display(),
                crate::identify::SHIPPED_CONFIG
            )
        })?;
        entries.push((format!("resources/{name}"), bytes));
    }
    let platforms: Vec<Platform> = binaries.iter().map(|(p, _)| *p).collect();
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
        add(
            "documentation/index.html",
            documentation(d, &platforms).as_bytes(),
        )?;
        for (name, bytes) in &entries {
            add(name, bytes)?;
        }
        add(&format!("documentation/{id}.h"), d.c_header().as_bytes())?;
        zip.finish()?;
        Ok(())
    };
    write().map_err(|e| anyhow!("cannot write {}: {e}", partial.display()))?;
    std::fs::rename(&partial, &path)
        .map_err(|e| anyhow!("cannot write {}: {e}", path.display()))?;
    Ok(path)
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A short page: what the FMU is, its platforms and its variables, from the same table as the XML.
fn documentation(d: &Description, platforms: &[Platform]) -> String {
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
         feedthrough). FMU state get/set and serialization are supported. Binaries: {platforms}.</p>\n\
         <table border=\"1\" cellpadding=\"3\"><tr><th>name</th><th>value reference</th><th>causality</th>\
         <th>type</th><th>unit</th><th>start</th><th>range</th><th>description</th></tr>\n{rows}</table>\n\
         </body></html>\n",
        id = escape(info.model_identifier),
        desc = escape(&info.description),
        version = escape(&info.version),
        guid = escape(&d.guid),
        step = info.default_step_size,
        platforms = platforms
            .iter()
            .map(|p| p.folder())
            .collect::<Vec<_>>()
            .join(", "),
    )
}
