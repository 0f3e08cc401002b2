//! The inputs users give as files: the identified model a plant's `model_file` points at, a
//! sweep spec, a `--reference-csv` file and an `identify --config` file. Each is written to
//! a file and read the way the program reads it, and what is accepted is checked against what
//! the format promises.

use crate::master::{check_logged, describe, Master, OK};
use fmi2_export::abi::*;
use fmu_controller::ControllerFmu;
use fmu_plant::PlantFmu;
use fwmav::identify::config::Config;
use fwmav::paper::{interpolate, ReferenceSource};
use fwmav::sweep::spec::Spec;
use std::ffi::{c_int, CString};
use std::path::PathBuf;

/// A file of this process's own (libFuzzer's -fork and -jobs run several processes).
fn scratch(name: &str, data: &[u8]) -> PathBuf {
    let path = std::env::temp_dir().join(format!("fwmav-fuzz-{}-{name}", std::process::id()));
    std::fs::write(&path, data).expect("the temporary directory is writable");
    path
}

/// Where relative reference files of sweep specs are found: the reference seeds.
pub fn seeds(target: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("seeds")
        .join(target)
}

/// The plant FMU on `model = 1` with `model_file` at the input, initialized and stepped as a
/// master does: a model the FMU accepts must fly, or its steps be refused with a reason.
pub fn model_file(data: &[u8]) {
    type M = PlantFmu;
    let desc = describe::<M>();
    let path = scratch("model.json", data);
    let master = Master::default();
    let c = master.instantiate::<M>(false);
    assert!(!c.is_null(), "instantiation: {:?}", master.log.take());
    let var = |name: &str| desc.variable_by_name(name).expect("declared").vr;
    let file = CString::new(path.to_str().unwrap()).unwrap();
    unsafe {
        let st = set_integer::<M>(desc, c, &var("model"), 1, &1);
        assert_eq!(check_status(&master, "fmi2SetInteger", st), OK);
        let st = set_string::<M>(desc, c, &var("model_file"), 1, &file.as_ptr());
        assert_eq!(check_status(&master, "fmi2SetString", st), OK);
        let st = setup_experiment::<M>(desc, c, 0, 0.0, 0.0, 0, 0.0);
        assert_eq!(check_status(&master, "fmi2SetupExperiment", st), OK);
        let st = enter_initialization_mode::<M>(desc, c);
        assert_eq!(check_status(&master, "fmi2EnterInitializationMode", st), OK);
        let st = exit_initialization_mode::<M>(desc, c);
        if check_status(&master, "fmi2ExitInitializationMode", st) <= 1 {
            let h = desc.info.default_step_size;
            let amps: Vec<u32> = (1..=4).map(|i| var(&format!("amp_{i}"))).collect();
            for (k, a) in [[60.0; 4], [90.0, -90.0, 45.0, 0.0], [0.0; 4]]
                .iter()
                .enumerate()
            {
                let st = set_real::<M>(desc, c, amps.as_ptr(), 4, a.as_ptr());
                check_status(&master, "fmi2SetReal", st);
                let st = do_step::<M>(desc, c, k as f64 * h, h, 0);
                if check_status(&master, "fmi2DoStep", st) > 1 {
                    break;
                }
            }
            crate::state::read_all::<M>(&master, c);
        }
        free_instance::<M>(desc, c);
    }
}

fn check_status(master: &Master, function: &str, st: c_int) -> c_int {
    check_logged(&master.log, function, st);
    st
}

/// `fwmav sweep`'s spec, parsed against the shipped FMUs' variables.
pub fn sweep_spec(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let (plant, controller) = (describe::<PlantFmu>(), describe::<ControllerFmu>());
    let Ok(spec) = Spec::parse(text, seeds("reference_csv"), plant, controller) else {
        return;
    };
    assert!(spec.duration > 0.0 && spec.step > 0.0 && spec.step <= spec.duration);
    assert!(!spec.runs.is_empty(), "a spec that parses has runs");
    let keys: Vec<&String> = spec.runs[0].keys().collect();
    for run in &spec.runs {
        assert_eq!(
            run.keys().collect::<Vec<_>>(),
            keys,
            "every run sets the same keys"
        );
        for axis in &spec.axes {
            assert!(run.contains_key(axis), "a run lacks the axis {axis}");
        }
        fwmav::sweep::spec::shaped_reference(run).expect("checked by parse");
    }
}

/// `--reference-csv`: a file that reads gives strictly increasing finite times, and the
/// reference the master feeds from it is finite and within the samples' range.
pub fn reference_csv(data: &[u8]) {
    let path = scratch("reference.csv", data);
    let Ok(source) = ReferenceSource::from_csv(&path) else {
        return;
    };
    let ReferenceSource::Table { samples, .. } = source else {
        panic!("a CSV file gives a table");
    };
    assert!(!samples.is_empty());
    assert!(samples.iter().all(|(t, z)| t.is_finite() && z.is_finite()));
    assert!(samples.windows(2).all(|w| w[0].0 < w[1].0));
    let lo = samples.iter().map(|s| s.1).fold(f64::INFINITY, f64::min);
    let hi = samples
        .iter()
        .map(|s| s.1)
        .fold(f64::NEG_INFINITY, f64::max);
    let mut times: Vec<f64> = samples.iter().map(|s| s.0).collect();
    times.extend(samples.windows(2).map(|w| w[0].0 + 0.5 * (w[1].0 - w[0].0)));
    times.extend([samples[0].0 - 1.0, samples[samples.len() - 1].0 + 1.0, 0.0]);
    for t in times {
        let z = interpolate(&samples, t);
        assert!(
            z.is_finite() && lo <= z && z <= hi,
            "reference {z} at t = {t} is outside the samples' range [{lo}, {hi}]"
        );
    }
}

/// `identify --config`: a file that loads is valid, and writing it back gives the same
/// configuration.
pub fn identify_config(data: &[u8]) {
    let path = scratch("identify.toml", data);
    let Ok(config) = Config::load(&path) else {
        return;
    };
    let text = toml::to_string(&config).expect("a loaded configuration serializes");
    let again = scratch("identify-again.toml", text.as_bytes());
    let reloaded = Config::load(&again).expect("a configuration written back loads");
    assert_eq!(reloaded, config, "written back as\n{text}");
}
