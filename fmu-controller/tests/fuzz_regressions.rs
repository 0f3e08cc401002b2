//! Regression tests for what `scripts/fuzz` found in the controller (controller_calls); each
//! input is also a committed seed (fuzz/seeds/controller_calls/regression-*).
//!
//! 1. A communication step of 1.18e190 s was taken, the observer's state became NaN, and the
//!    FMU went on stepping and serialized a state it could not read back (serde_json writes
//!    NaN as `null`). A step whose result is not finite must be refused, and every state the
//!    FMU hands out must deserialize.
//! 2. `hover_amplitude` = 7.3e-304 deg was accepted: the lift law's acceleration range came
//!    out infinite and the state could not be serialized. It is refused at initialization.
//! 3. `adaptive_fuzzy.plain.output_scale` = 1.42e-309 (subnormal, above its minimum 0) was
//!    accepted: its inverse is infinite, the adaptation turned the rule base into NaN after a
//!    step whose signals were still finite, and the state that step left could not be
//!    serialized. A step that leaves the rule base non-finite is refused like the others.
//! 4. An experiment from -1.8e308 s on the sine reference: sin(2 pi f t) of that t is NaN, so
//!    the reference and the error were NaN after an fmi2OK initialization, and no state could
//!    be serialized. Initialization (or a step) that leaves a Real NaN is refused, naming it.

use fmi2_export::{FsmState, Instance, Status};
use fmi2_testing::{self as testing, Log};
use fmu_controller::ControllerFmu;
use std::sync::Arc;

fn instance() -> (Instance<ControllerFmu>, Arc<Log>) {
    let (mut inst, log) = testing::instance(None);
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    (inst, log)
}

/// The fuzzer's input, reduced: six steps of 0.01 s, then one of 1.18e190 s.
const HUGE_STEP: f64 = 1.184_461_842_281_160_5e190;

#[test]
fn a_step_that_makes_the_state_non_finite_is_refused_and_a_saved_state_restores() {
    let (mut inst, log) = instance();
    let mut t = 0.0;
    for _ in 0..6 {
        assert_eq!(inst.do_step(t, 0.01), Status::Ok);
        t += 0.01;
    }
    let saved = inst.get_fmu_state().expect("state before the huge step");

    let st = inst.do_step(t, HUGE_STEP);
    assert_eq!(st, Status::Error, "log: {:?}", log.lock().unwrap());
    assert_eq!(inst.state(), FsmState::Error);
    let said = log.lock().unwrap().join("\n");
    assert!(
        said.contains("fmi2DoStep") && said.contains("not finite"),
        "the refusal must say why: {said}"
    );
    // No state of the diverged controller can be taken, so none can be written out.
    assert!(inst.get_fmu_state().is_err());

    // The master loses nothing: the state saved before the step restores, round-trips
    // through serialization, and flies on.
    assert_eq!(inst.set_fmu_state(&saved), Status::Ok);
    let blob = inst
        .serialize("fmi2SerializeFMUstate", &saved)
        .expect("serialize");
    let back = inst
        .deserialize(&blob)
        .expect("a blob the FMU wrote must read back");
    assert_eq!(inst.set_fmu_state(&back), Status::Ok);
    for _ in 0..3 {
        assert_eq!(inst.do_step(t, 0.01), Status::Ok);
        t += 0.01;
    }
}

#[test]
fn a_hover_amplitude_that_makes_the_lift_law_infinite_is_refused_at_initialization() {
    let (mut inst, log) = testing::instance::<ControllerFmu>(None);
    let hover = testing::vr::<ControllerFmu>("hover_amplitude");
    assert_eq!(
        inst.set_real(&[hover], &[7.291_122_019_556_409e-304]),
        Status::Ok
    );
    assert_eq!(inst.exit_initialization_mode(), Status::Error);
    let said = log.lock().unwrap().join("\n");
    assert!(said.contains("hover_amplitude"), "{said}");
}

#[test]
fn a_step_that_leaves_the_rule_base_non_finite_is_refused() {
    let (mut inst, log) = testing::instance::<ControllerFmu>(None);
    let vr = testing::vr::<ControllerFmu>;
    let plain = mav_control::Plumbing::Plain.code();
    assert_eq!(inst.set_integer(&[vr("plumbing")], &[plain]), Status::Ok);
    let scale = vr("adaptive_fuzzy.plain.output_scale");
    assert_eq!(
        inst.set_real(&[scale], &[1.423_243_960_155_24e-309]),
        Status::Ok
    );
    assert_eq!(inst.set_real(&[vr("altitude")], &[-1.0]), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    let mut t = 0.0;
    for _ in 0..10 {
        let st = inst.do_step(t, 0.01);
        if st == Status::Error {
            let said = log.lock().unwrap().join("\n");
            assert!(said.contains("not finite"), "{said}");
            return;
        }
        assert_eq!(st, Status::Ok);
        t += 0.01;
        // Every state the FMU hands out serializes.
        let state = inst
            .get_fmu_state()
            .expect("a stepping instance gives its state");
        assert!(
            inst.serialize("fmi2SerializeFMUstate", &state).is_ok(),
            "after the step to t = {t}: {:?}",
            log.lock().unwrap()
        );
    }
}

/// The fuzzer's start time: a finite time near -f64::MAX.
const FAR_PAST: f64 = -1.797_476_268_249_721_7e308;

#[test]
fn an_experiment_whose_reference_is_not_finite_at_its_start_is_refused_at_initialization() {
    let log = Arc::new(Log::default());
    let lines = log.clone();
    let sink: fmi2_export::Sink = Box::new(move |_, _, m| lines.lock().unwrap().push(m.to_owned()));
    let mut inst = Instance::<ControllerFmu>::new(
        testing::description::<ControllerFmu>(),
        "inst",
        None,
        fmi2_export::Logger::new(Some(sink), false),
    )
    .unwrap();
    let reference = testing::vr::<ControllerFmu>("reference");
    assert_eq!(inst.set_integer(&[reference], &[2]), Status::Ok, "the sine");
    assert_eq!(inst.setup_experiment(FAR_PAST, None), Status::Ok);
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Error);
    let said = log.lock().unwrap().join("\n");
    assert!(
        said.contains("initialization left") && said.contains("is NaN"),
        "the refusal must name the value: {said}"
    );
    // Still in initialization mode, as it was before: a state taken now serializes, and the
    // square wave, finite there, initializes.
    assert_eq!(inst.state(), FsmState::InitializationMode);
    let before = inst
        .get_fmu_state()
        .expect("a state in initialization mode");
    assert!(inst.serialize("fmi2SerializeFMUstate", &before).is_ok());
    assert_eq!(inst.set_integer(&[reference], &[3]), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    let saved = inst.get_fmu_state().expect("a state after initialization");
    assert!(inst.serialize("fmi2SerializeFMUstate", &saved).is_ok());
}

/// controller_state: a blob whose fuzzy law carried `width_max` = 0 below its `width_min`
/// = 0.05, while the controller's own configuration kept the valid 1.0. It was read back, and
/// the next step's adaptation panicked in `f64::clamp` (the layer's barrier made that
/// fmi2Error, but a state the FMU cannot be in must be refused when it is read).
#[test]
fn a_state_whose_law_disagrees_with_its_configuration_is_refused_when_read() {
    let (mut inst, log) = instance();
    assert_eq!(inst.do_step(0.0, 0.01), Status::Ok);
    let state = inst
        .get_fmu_state()
        .expect("a stepping instance gives its state");
    let blob = inst.serialize("fmi2SerializeFMUstate", &state).unwrap();
    let desc = testing::description::<ControllerFmu>();
    let (id, guid) = (desc.model_identifier(), desc.guid.as_str());
    let payload = fmi2_export::state_blob::decode(&blob, id, guid).unwrap();
    let mut json: serde_json::Value = serde_json::from_slice(payload).unwrap();
    let law = &mut json["model"]["running"]["controller"]["law"]["Fuzzy"]["config"];
    assert_eq!(law["width_max"], 1.0, "the saved law's own settings: {law}");
    let edited = |value: f64| {
        let mut json = json.clone();
        json["model"]["running"]["controller"]["law"]["Fuzzy"]["config"]["width_max"] =
            value.into();
        fmi2_export::state_blob::encode(id, guid, json.to_string().as_bytes())
    };

    // Unchanged, it reads back.
    assert!(
        inst.deserialize(&edited(1.0)).is_ok(),
        "{:?}",
        log.lock().unwrap()
    );
    log.lock().unwrap().clear();
    let st = inst.deserialize(&edited(0.0)).map(|_| ()).unwrap_err();
    assert_eq!(st, Status::Error);
    let said = log.lock().unwrap().join("\n");
    assert!(
        said.contains("fmi2DeSerializeFMUstate") && said.contains("law"),
        "the refusal must say why: {said}"
    );
    // The instance is untouched and steps on.
    assert_eq!(inst.state(), FsmState::StepComplete);
    assert_eq!(inst.do_step(0.01, 0.01), Status::Ok);
}
