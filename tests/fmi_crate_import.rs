//! The packaged .fmu files loaded as an outside Rust master loads them: through the `fmi`
//! crate (rust-fmi), which unpacks the archive, parses the XML and calls the C ABI.
//! Needs `cargo run --release -- dist` first (the test command does it).

mod common;

use common::packaged;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::FmiImport;

fn ids() -> Vec<&'static str> {
    fwmav::fmus::shipped()
        .iter()
        .map(|s| s.description.model_identifier())
        .collect()
}

#[test]
fn each_fmu_loads_initializes_and_reads_back_its_start_values() {
    for id in ids() {
        let import: Fmi2Import = fmi::import::from_path(packaged(id)).unwrap();
        let spec = fwmav::fmus::shipped()
            .into_iter()
            .find(|s| s.description.model_identifier() == id)
            .unwrap();
        assert_eq!(
            import.model_description().guid,
            spec.description.guid,
            "{id}: packaged GUID"
        );
        let mut inst = import.instantiate_cs("check", false, false).unwrap();
        inst.setup_experiment(None, 0.0, Some(10.0)).unwrap();
        inst.enter_initialization_mode().unwrap();
        for v in &spec.description.info.variables {
            match &v.start {
                Some(fmi2_export::Start::Real(x)) => {
                    let mut got = [f64::NAN];
                    inst.get_real(&[v.vr], &mut got).unwrap();
                    assert_eq!(got[0], *x, "{id}.{}", v.name);
                }
                Some(fmi2_export::Start::Integer(x)) => {
                    let mut got = [i32::MIN];
                    inst.get_integer(&[v.vr], &mut got).unwrap();
                    assert_eq!(got[0], *x, "{id}.{}", v.name);
                }
                _ => {}
            }
        }
        inst.exit_initialization_mode().unwrap();
        let outputs: Vec<u32> = spec
            .description
            .info
            .variables
            .iter()
            .filter(|v| {
                v.causality == fmi2_export::Causality::Output
                    && v.var_type == fmi2_export::VarType::Real
            })
            .map(|v| v.vr)
            .collect();
        let mut values = vec![0.0; outputs.len()];
        for k in 0..200 {
            inst.do_step(k as f64 * 0.01, 0.01, true).unwrap();
        }
        inst.get_real(&outputs, &mut values).unwrap();
        assert!(values.iter().all(|x| x.is_finite()), "{id}: {values:?}");
    }
}

#[test]
fn fmu_state_round_trips_through_serialization() {
    for id in ids() {
        let import: Fmi2Import = fmi::import::from_path(packaged(id)).unwrap();
        let outputs = fwmav::master::output_vrs(&import);
        let mut inst = import.instantiate_cs("state", false, false).unwrap();
        inst.setup_experiment(None, 0.0, None).unwrap();
        inst.enter_initialization_mode().unwrap();
        inst.exit_initialization_mode().unwrap();
        for k in 0..50 {
            inst.do_step(k as f64 * 0.01, 0.01, true).unwrap();
        }
        let state = inst.get_fmu_state().unwrap();
        let blob = inst.serialize_fmu_state(&state).unwrap();
        let run = |inst: &mut fmi::fmi2::instance::InstanceCS| {
            for k in 50..100 {
                inst.do_step(k as f64 * 0.01, 0.01, true).unwrap();
            }
            let mut v = vec![0.0; outputs.len()];
            inst.get_real(&outputs, &mut v).unwrap();
            v
        };
        let first = run(&mut inst);
        let restored = inst.deserialize_fmu_state(&blob).unwrap();
        let restored_status: Result<fmi::fmi2::Fmi2Res, fmi::fmi2::Fmi2Error> =
            inst.set_fmu_state(&restored).into();
        restored_status.unwrap();
        let again = run(&mut inst);
        assert_eq!(first, again, "{id}: replay from a deserialized state");
        let mut damaged = blob.clone();
        let mid = damaged.len() / 2;
        damaged[mid] ^= 0x5a;
        assert!(
            inst.deserialize_fmu_state(&damaged).is_err(),
            "{id}: damaged blob refused"
        );
        assert!(
            inst.do_step(1.0, -0.01, true).is_err(),
            "{id}: negative step refused"
        );
    }
}

/// The identified plant (`model = 1`) is a different state from the physics one (the NARX
/// models' output and input histories): restored from get/set, from a serialized blob in the
/// same instance and in a fresh one, it continues exactly as the run it was taken from. The
/// four amplitudes differ and vary, so the input history and the rates matter.
#[test]
fn identified_plant_state_round_trips_through_serialization() {
    let import: Fmi2Import = fmi::import::from_path(packaged("FWMAVPlant")).unwrap();
    let plant = &fwmav::fmus::shipped()[0].description;
    let vr = |name: &str| plant.variable_by_name(name).unwrap().vr;
    let wings: Vec<u32> = (1..=4).map(|i| vr(&format!("amp_{i}"))).collect();
    let outputs = fwmav::master::output_vrs(&import);
    let amplitudes = |k: usize| -> Vec<f64> {
        (0..4)
            .map(|i| 62.0 + 6.0 * (0.07 * k as f64 + i as f64).sin())
            .collect()
    };
    let start = |name: &str| {
        let mut inst = import.instantiate_cs(name, false, false).unwrap();
        inst.setup_experiment(None, 0.0, None).unwrap();
        inst.enter_initialization_mode().unwrap();
        inst.set_integer(&[vr("model")], &[1]).unwrap();
        inst.set_real(&[vr("amplitude_0")], &[60.0]).unwrap();
        inst.exit_initialization_mode().unwrap();
        inst
    };
    let run = |inst: &mut fmi::fmi2::instance::InstanceCS, steps: std::ops::Range<usize>| {
        let mut rows = Vec::new();
        for k in steps {
            inst.set_real(&wings, &amplitudes(k)).unwrap();
            inst.do_step(k as f64 * 0.01, 0.01, true).unwrap();
            let mut v = vec![0.0; outputs.len()];
            inst.get_real(&outputs, &mut v).unwrap();
            rows.push(v);
        }
        rows
    };
    let mut inst = start("identified");
    run(&mut inst, 0..100);
    let state = inst.get_fmu_state().unwrap();
    let blob = inst.serialize_fmu_state(&state).unwrap();
    let first = run(&mut inst, 100..200);
    let altitude = outputs.iter().position(|&v| v == vr("altitude")).unwrap();
    let roll = outputs.iter().position(|&v| v == vr("roll")).unwrap();
    assert!(
        first.windows(2).all(|w| w[0] != w[1]) && first[99][roll] != 0.0,
        "the continuation moves, off level"
    );
    // Open loop, the unequal wings roll the model as they roll the vehicle, which has no
    // restoring moment: it tilts and falls (measured from -1.93 m to -8.35 m over the second).
    assert!(
        (first[99][altitude] - first[0][altitude]).abs() > 1.0,
        "the altitude moves"
    );

    let restored: Result<fmi::fmi2::Fmi2Res, fmi::fmi2::Fmi2Error> =
        inst.set_fmu_state(&state).into();
    restored.unwrap();
    assert_eq!(run(&mut inst, 100..200), first, "after set_fmu_state");
    let from_blob = inst.deserialize_fmu_state(&blob).unwrap();
    let restored: Result<fmi::fmi2::Fmi2Res, fmi::fmi2::Fmi2Error> =
        inst.set_fmu_state(&from_blob).into();
    restored.unwrap();
    assert_eq!(run(&mut inst, 100..200), first, "after deserialization");

    // A fresh instance, on the physics until the blob turns it into the identified plant
    // 1 s into its flight.
    let mut other = import.instantiate_cs("other", false, false).unwrap();
    other.setup_experiment(None, 0.0, None).unwrap();
    other.enter_initialization_mode().unwrap();
    other.exit_initialization_mode().unwrap();
    let from_blob = other.deserialize_fmu_state(&blob).unwrap();
    let restored: Result<fmi::fmi2::Fmi2Res, fmi::fmi2::Fmi2Error> =
        other.set_fmu_state(&from_blob).into();
    restored.unwrap();
    assert_eq!(
        run(&mut other, 100..200),
        first,
        "in another instance after deserialization"
    );
}
