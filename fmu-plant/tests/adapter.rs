//! The plant adapter on the layer's safe Rust API (the C ABI around it is tested in fmi2-export
//! and on the packaged FMU).

use fmi2_export::{Instance, Logger, Status};
use fmi2_testing::{self as testing, last, Log};
use fmu_plant::PlantFmu;
use std::path::{Path, PathBuf};
use std::sync::Arc;

fn vr(name: &str) -> u32 {
    testing::vr::<PlantFmu>(name)
}

fn resources() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("resources")
}

fn instance() -> (Instance<PlantFmu>, Arc<Log>) {
    testing::instance(Some(resources()))
}

fn get(inst: &mut Instance<PlantFmu>, name: &str) -> f64 {
    let mut x = [f64::NAN];
    assert_eq!(inst.get_real(&[vr(name)], &mut x), Status::Ok);
    x[0]
}

fn hold(inst: &mut Instance<PlantFmu>, amp: f64, steps: usize) {
    for a in ["amp_1", "amp_2", "amp_3", "amp_4"] {
        assert_eq!(inst.set_real(&[vr(a)], &[amp]), Status::Ok);
    }
    for k in 0..steps {
        assert_eq!(inst.do_step(k as f64 * 0.01, 0.01), Status::Ok);
    }
}

#[test]
fn the_identified_model_flies_like_the_physics_on_average() {
    // Altitude after 2 s from rest at 60 deg, below and above the hover trim (59.94 deg). The
    // identified model is a data fit, not the physics: the shipped one (products.toml) is
    // measured 0.22 % to 0.34 % off, worst at 75 deg (3.072 m physics, 3.061 m identified);
    // allowed 1 %. (The paper's setting, shipped before, was 1.4 % to 10.6 % off.)
    for amp in [50.0, 55.0, 65.0, 75.0, 80.0, 90.0] {
        let mut altitude = Vec::new();
        for model in [0, 1] {
            let (mut inst, _) = instance();
            assert_eq!(inst.set_integer(&[vr("model")], &[model]), Status::Ok);
            assert_eq!(inst.set_real(&[vr("amplitude_0")], &[60.0]), Status::Ok);
            assert_eq!(inst.exit_initialization_mode(), Status::Ok);
            hold(&mut inst, amp, 200);
            altitude.push(get(&mut inst, "altitude"));
            // Symmetric inputs: the physics stays exactly level (measured 0); the identified
            // model's fitted rate models leak a little (measured at most 1.85e-3 rad, at 90 deg).
            let roll = get(&mut inst, "roll").abs();
            let limit = if model == 0 { 0.0 } else { 3.0 * 1.85e-3 };
            assert!(
                roll <= limit,
                "model {model} at {amp} deg: roll {roll:e} under symmetric inputs"
            );
        }
        let off = (altitude[1] - altitude[0]).abs() / altitude[0].abs();
        assert!(
            altitude[0].signum() == altitude[1].signum() && off <= 0.01,
            "{amp} deg: {altitude:?} m"
        );
    }
}

#[test]
fn a_missing_or_malformed_model_file_is_refused_with_the_reason() {
    let dir = std::env::temp_dir().join(format!("fmu-plant-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.json");
    std::fs::write(&bad, "{\"format\": \"something else\"}").unwrap();
    for (file, why) in [
        (bad.clone(), "format"),
        (dir.join("missing.json"), "cannot read"),
    ] {
        let (mut inst, log) = instance();
        inst.set_integer(&[vr("model")], &[1]);
        assert_eq!(
            inst.set_string(&[vr("model_file")], &[file.to_str().unwrap()]),
            Status::Ok
        );
        assert_eq!(inst.exit_initialization_mode(), Status::Error);
        assert!(last(&log).contains(why), "{:?}", log.lock().unwrap());
    }
    // A damaged shipped model leaves the physics alone and refuses the identified model,
    // named, when it is initialized.
    std::fs::write(dir.join(fmu_plant::DEFAULT_MODEL_FILE), "not json").unwrap();
    for (model, status) in [(0, Status::Ok), (1, Status::Error)] {
        let (mut inst, log) = testing::instance::<PlantFmu>(Some(dir.clone()));
        assert_eq!(inst.set_integer(&[vr("model")], &[model]), Status::Ok);
        assert_eq!(inst.exit_initialization_mode(), status, "model = {model}");
        if status == Status::Error {
            let why = last(&log);
            assert!(why.contains("not JSON"), "{why}");
            assert!(why.contains(fmu_plant::DEFAULT_MODEL_FILE), "{why}");
        }
    }
    let quiet = || Logger::new(None, false);
    let desc = testing::description::<PlantFmu>();
    assert!(
        Instance::<PlantFmu>::new(desc, "p", None, quiet()).is_err(),
        "no resources"
    );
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
fn a_value_outside_its_range_or_items_is_refused_at_the_set_call() {
    let (mut inst, log) = instance();
    assert_eq!(inst.set_real(&[vr("mass")], &[-1.0]), Status::Error);
    assert!(
        last(&log).contains("mass: value -1 is outside [0.0001, 10]"),
        "{}",
        last(&log)
    );
    for (name, bad, allowed) in [
        ("aero", 7, "0 = instantaneous, 1 = cycle_averaged"),
        ("model", 2, "0 = physics, 1 = identified"),
        (
            "aero_coefficients",
            3,
            "0 = wang_2004, 1 = dickinson_1999, 2 = robobee",
        ),
    ] {
        assert_eq!(
            inst.set_integer(&[vr(name)], &[bad]),
            Status::Error,
            "{name}"
        );
        let message = last(&log);
        assert!(
            message.contains(&format!(
                "fmi2SetInteger: {name}: {bad} is not one of {allowed}"
            )),
            "{message}"
        );
    }
    assert_eq!(
        inst.set_integer(&[vr("aero_coefficients")], &[2]),
        Status::Ok
    );
    assert_eq!(
        inst.set_boolean(&[vr("ground_contact")], &[true]),
        Status::Ok
    );
    assert_eq!(
        inst.exit_initialization_mode(),
        Status::Ok,
        "every value set is valid"
    );
}

#[test]
fn an_invalid_parameter_combination_is_refused_at_initialization() {
    let (mut inst, log) = instance();
    // Each value is within its range; together they are not a wing.
    assert_eq!(inst.set_real(&[vr("r1_hat")], &[0.7]), Status::Ok);
    assert_eq!(inst.set_real(&[vr("r2_hat")], &[0.6]), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Error);
    assert!(last(&log).contains("r1_hat"));
    // Starting below the ground with ground contact on is refused too.
    let (mut inst, log) = instance();
    assert_eq!(
        inst.set_boolean(&[vr("ground_contact")], &[true]),
        Status::Ok
    );
    assert_eq!(inst.set_real(&[vr("ground_altitude")], &[1.0]), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Error);
    assert!(log
        .lock()
        .unwrap()
        .last()
        .unwrap()
        .contains("ground_altitude"));
}

#[test]
fn the_coefficient_set_and_ground_contact_reach_the_physics() {
    let fall = |setup: &dyn Fn(&mut Instance<PlantFmu>)| {
        let (mut inst, _) = instance();
        setup(&mut inst);
        assert_eq!(inst.exit_initialization_mode(), Status::Ok);
        hold(&mut inst, 60.0, 100);
        get(&mut inst, "altitude")
    };
    let wang = fall(&|_| {});
    let robobee =
        fall(&|i| assert_eq!(i.set_integer(&[vr("aero_coefficients")], &[2]), Status::Ok));
    assert!(
        robobee > wang + 0.1,
        "RoboBee's fit lifts more: {robobee} vs {wang}"
    );
    let grounded = fall(&|i| {
        assert_eq!(i.set_real(&[vr("mass")], &[0.08]), Status::Ok);
        assert_eq!(i.set_boolean(&[vr("ground_contact")], &[true]), Status::Ok);
    });
    assert_eq!(grounded, 0.0, "a heavy vehicle stays on the ground");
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

#[test]
fn left_at_its_start_values_the_plant_hovers_through_its_default_experiment() {
    let info = &testing::description::<PlantFmu>().info;
    let trim = mav_physics::hover_amplitude_cycle_averaged(&mav_physics::PlantParams::default());
    for name in ["amplitude_0", "amp_1", "amp_2", "amp_3", "amp_4"] {
        let v = info.variables.iter().find(|v| v.name == name).unwrap();
        assert_eq!(v.start, Some(fmi2_export::Start::Real(trim)), "{name}");
    }
    for model in [0, 1] {
        let (mut inst, _) = instance();
        assert_eq!(inst.set_integer(&[vr("model")], &[model]), Status::Ok);
        assert_eq!(inst.exit_initialization_mode(), Status::Ok);
        let steps = (info.default_stop_time / info.default_step_size).round() as usize;
        for k in 0..steps {
            assert_eq!(inst.do_step(k as f64 * 0.01, 0.01), Status::Ok);
        }
        // Before the wings started at the trim, the physics fell 296 m in 10 s.
        for name in ["altitude", "roll", "pitch", "v_bz"] {
            let x = get(&mut inst, name);
            assert!(x.abs() < 1e-9, "model {model}: {name} = {x} after 40 s");
        }
    }
}

/// Found by scripts/fuzz (plant_calls): a step that diverges (here a rotational drag at its
/// maximum, stiff at 0.01 s) leaves NaN in the plant's state, and fmi2Terminate does not clear
/// it, so a state taken after fmi2Terminate cannot be serialized either. The FMU refuses it
/// with its reason and works on; fmi2Reset gives a plant that flies again.
#[test]
fn a_state_taken_after_terminating_a_diverged_plant_is_refused_with_its_reason() {
    let (mut inst, log) = instance();
    assert_eq!(inst.set_real(&[vr("rot_drag_y")], &[1.0]), Status::Ok);
    assert_eq!(inst.set_real(&[vr("amp_4")], &[90.0]), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    assert_eq!(inst.do_step(0.0, 0.01), Status::Discard);
    assert_eq!(inst.terminate(), Status::Ok);
    let snap = inst
        .get_fmu_state()
        .expect("fmi2GetFMUstate works after fmi2Terminate");
    assert_eq!(
        inst.serialize("fmi2SerializeFMUstate", &snap),
        Err(Status::Error)
    );
    assert!(last(&log).contains("cannot carry"), "{}", last(&log));
    assert_eq!(
        inst.set_fmu_state(&snap),
        Status::Ok,
        "it still restores in memory"
    );
    assert_eq!(inst.reset(), Status::Ok);
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    hold(&mut inst, 60.0, 10);
    let snap = inst.get_fmu_state().unwrap();
    assert!(inst.serialize("fmi2SerializeFMUstate", &snap).is_ok());
}

#[test]
fn the_committed_state_seeds_are_states_this_plant_reads() {
    let seeds = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fuzz/seeds/plant_state");
    let n = testing::read_state_seeds::<PlantFmu>(&seeds, Some(resources()));
    // physics, identified and initializing (cycle_averaged has a payload only).
    assert_eq!(n, 3);
}
