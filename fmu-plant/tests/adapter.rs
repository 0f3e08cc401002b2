//! The plant adapter on the layer's safe Rust API (the C ABI around it is tested in fmi2-export
//! and on the packaged FMU).

use fmi2_export::{Description, FsmState, Instance, Logger, Model, Sink, Status};
use fmu_plant::PlantFmu;
use std::sync::{Arc, Mutex, OnceLock};

fn desc() -> &'static Description {
    static D: OnceLock<Description> = OnceLock::new();
    D.get_or_init(|| Description::new(PlantFmu::info()).unwrap())
}

fn vr(name: &str) -> u32 {
    desc()
        .variable_by_name(name)
        .unwrap_or_else(|| panic!("{name}"))
        .vr
}

fn instance() -> (Instance<PlantFmu>, Arc<Mutex<Vec<String>>>) {
    let log = Arc::new(Mutex::new(Vec::new()));
    let l = log.clone();
    let sink: Sink = Box::new(move |_, _, m| l.lock().unwrap().push(m.to_owned()));
    let mut inst = Instance::new(desc(), "plant", None, Logger::new(Some(sink), false)).unwrap();
    assert_eq!(inst.setup_experiment(0.0, None), Status::Ok);
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    (inst, log)
}

fn get(inst: &mut Instance<PlantFmu>, name: &str) -> f64 {
    let mut x = [f64::NAN];
    assert_eq!(inst.get_real(&[vr(name)], &mut x), Status::Ok);
    x[0]
}

#[test]
fn the_identified_model_is_refused_with_a_clear_error_until_it_exists() {
    let (mut inst, log) = instance();
    assert_eq!(inst.set_integer(&[vr("model")], &[1]), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Error);
    assert!(log.lock().unwrap().last().unwrap().contains("model = 1"));
    assert_eq!(inst.state(), FsmState::InitializationMode);
    assert_eq!(inst.set_integer(&[vr("model")], &[0]), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
}

#[test]
fn parameters_reach_the_physics_and_outputs_start_from_them() {
    let (mut inst, _) = instance();
    assert_eq!(inst.set_real(&[vr("altitude_0")], &[5.0]), Status::Ok);
    assert_eq!(
        get(&mut inst, "altitude"),
        5.0,
        "outputs during initialization"
    );
    assert_eq!(inst.set_real(&[vr("mass")], &[0.08]), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    // At the 40 g hover amplitude a vehicle of twice the mass sinks.
    for a in ["amp_1", "amp_2", "amp_3", "amp_4"] {
        inst.set_real(&[vr(a)], &[60.0]);
    }
    for k in 0..100 {
        assert_eq!(inst.do_step(k as f64 * 0.01, 0.01), Status::Ok);
    }
    assert!(get(&mut inst, "altitude") < 4.0);
}

#[test]
fn an_invalid_parameter_combination_is_refused_at_initialization() {
    let (mut inst, log) = instance();
    assert_eq!(
        inst.set_real(&[vr("mass")], &[-1.0]),
        Status::Error,
        "below the declared min"
    );
    assert_eq!(
        inst.set_integer(&[vr("aero")], &[7]),
        Status::Error,
        "outside [0, 1]"
    );
    assert_eq!(
        inst.set_real(&[vr("aero_coefficients")], &[0.5]),
        Status::Ok
    );
    assert_eq!(inst.exit_initialization_mode(), Status::Error);
    assert!(log
        .lock()
        .unwrap()
        .last()
        .unwrap()
        .contains("aero_coefficients"));
}

#[test]
fn clamping_warns_once_per_instance() {
    let (mut inst, log) = instance();
    inst.exit_initialization_mode();
    assert_eq!(
        inst.set_real(&[vr("amp_1")], &[120.0]),
        Status::Ok,
        "inputs are the model's to clamp"
    );
    assert_eq!(inst.do_step(0.0, 0.01), Status::Warning);
    assert_eq!(inst.do_step(0.01, 0.01), Status::Ok);
    let warnings = log
        .lock()
        .unwrap()
        .iter()
        .filter(|m| m.contains("clamped"))
        .count();
    assert_eq!(warnings, 1);
}

#[test]
fn both_aero_modes_climb_at_full_amplitude() {
    for aero in [0, 1] {
        let (mut inst, _) = instance();
        inst.set_integer(&[vr("aero")], &[aero]);
        inst.exit_initialization_mode();
        for a in ["amp_1", "amp_2", "amp_3", "amp_4"] {
            inst.set_real(&[vr(a)], &[90.0]);
        }
        for k in 0..200 {
            assert_eq!(inst.do_step(k as f64 * 0.01, 0.01), Status::Ok);
        }
        assert!(get(&mut inst, "altitude") > 1.0, "aero = {aero}");
        assert!(
            get(&mut inst, "v_bz") < 0.0,
            "climbing is negative body z (FRD)"
        );
    }
}
