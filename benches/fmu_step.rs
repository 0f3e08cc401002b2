//! Cost of FMU calls through the C ABI of the packaged .fmu files, loaded with the `fmi` crate
//! as an outside master would. Needs `cargo run --release -- dist --trivial` first.
//! Run: `cargo bench --bench fmu_step`. Prints figures; asserts nothing about time.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::FmiImport;
use fwmav::master::output_vrs;
use mav_control::{Law, Plumbing};
use std::time::Instant;

fn load(id: &str) -> Option<Fmi2Import> {
    let path = fwmav::dist::workspace_root()
        .join("dist")
        .join(format!("{id}.fmu"));
    if !path.exists() {
        eprintln!(
            "{} missing: run `cargo run --release -- dist --trivial`",
            path.display()
        );
        return None;
    }
    Some(fmi::import::from_path(path).expect("loads"))
}

fn vr(import: &Fmi2Import, name: &str) -> u32 {
    import
        .model_description()
        .model_variables
        .variables
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

fn ready(import: &Fmi2Import, ints: &[(&str, i32)], reals: &[(&str, f64)]) -> InstanceCS {
    let mut inst = import.instantiate_cs("bench", false, false).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    for (name, x) in ints {
        inst.set_integer(&[vr(import, name)], &[*x]).unwrap();
    }
    for (name, x) in reals {
        inst.set_real(&[vr(import, name)], &[*x]).unwrap();
    }
    inst.exit_initialization_mode().unwrap();
    inst
}

/// ns per (set one input, step 0.01 s, get every output), best of three batches.
fn round_trip(inst: &mut InstanceCS, input: u32, value: f64, outputs: &[u32], steps: usize) -> f64 {
    let mut out = vec![0.0; outputs.len()];
    let mut t = 0.0;
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let start = Instant::now();
        for _ in 0..steps {
            inst.set_real(&[input], &[value]).unwrap();
            inst.do_step(t, 0.01, true).unwrap();
            inst.get_real(outputs, &mut out).unwrap();
            t += 0.01;
        }
        best = best.min(start.elapsed().as_secs_f64() * 1e9 / steps as f64);
    }
    std::hint::black_box(out);
    best
}

fn main() {
    println!("FMU round trip through the C ABI (fmi crate master): set 1 input + fmi2DoStep(0.01) + get all outputs");
    if let Some(import) = load("FWMAVTrivial") {
        let mut inst = ready(&import, &[], &[]);
        let ns = round_trip(
            &mut inst,
            vr(&import, "u"),
            1.0,
            &output_vrs(&import),
            200_000,
        );
        println!("  FWMAVTrivial                 {ns:10.0} ns/step  (the layer's own overhead)");
    }
    if let Some(import) = load("FWMAVPlant") {
        for (aero, label, steps) in [
            (1, "cycle-averaged", 100_000),
            (0, "instantaneous ", 10_000),
        ] {
            let mut inst = ready(&import, &[("aero", aero)], &[]);
            let hover = 61.0;
            let ns = round_trip(
                &mut inst,
                vr(&import, "amp_1"),
                hover,
                &output_vrs(&import),
                steps,
            );
            println!(
                "  FWMAVPlant aero={aero} {label} {ns:10.0} ns/step  real-time factor of a 100 s run: {:.0}x",
                0.01e9 / ns
            );
        }
        let mut inst = ready(&import, &[("model", 1)], &[]);
        let ns = round_trip(
            &mut inst,
            vr(&import, "amp_1"),
            61.0,
            &output_vrs(&import),
            100_000,
        );
        println!("  FWMAVPlant model=1 identified  {ns:10.0} ns/step");
    }
    if let Some(import) = load("FWMAVController") {
        for &plumbing in Plumbing::ALL {
            for &law in Law::ALL {
                let settings = [
                    ("law", law.code()),
                    ("plumbing", plumbing.code()),
                    ("reference", 2),
                ];
                let mut inst = ready(&import, &settings, &[]);
                let ns = round_trip(
                    &mut inst,
                    vr(&import, "altitude"),
                    0.3,
                    &output_vrs(&import),
                    100_000,
                );
                let label = format!("{}/{}", law.slug(), plumbing.slug());
                println!("  FWMAVController {label:21} {ns:10.0} ns/step");
            }
        }
    }
}
