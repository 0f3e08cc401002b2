//! The controller adapter on the layer's API: its default experiment, its warnings and what it
//! refuses (the C ABI around it is the layer's, exercised here through `fmi2_testing`).

use fmi2_export::{Instance, Status};
use fmi2_testing::{self as testing, last, Log};
use fmu_controller::ControllerFmu;
use std::sync::Arc;

fn instance() -> (Instance<ControllerFmu>, Arc<Log>) {
    testing::instance(None)
}

fn warnings(log: &Log) -> usize {
    log.lock()
        .unwrap()
        .iter()
        .filter(|m| m.contains("the shipped gains were tuned at 0.01 s"))
        .count()
}

#[test]
fn the_default_experiment_is_the_tuned_step_and_the_paper_s_length() {
    let info = &testing::description::<ControllerFmu>().info;
    assert_eq!(info.default_step_size, 0.01);
    assert_eq!(info.default_step_size, mav_control::tuned::tuned_step());
    assert_eq!(info.default_stop_time, 40.0);
}

#[test]
fn another_communication_step_is_warned_about_once_per_instance() {
    // At the tuned step, and at a master's computed one (one ulp off), no warning.
    let (mut inst, log) = instance();
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    let mut t = 0.0;
    for h in [0.01, 0.009999999999999998, 0.01] {
        assert_eq!(inst.do_step(t, h), Status::Ok, "h = {h}");
        t += h;
    }
    assert_eq!(warnings(&log), 0, "{:?}", log.lock().unwrap());

    let (mut inst, log) = instance();
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    assert_eq!(inst.do_step(0.0, 0.02), Status::Warning);
    assert!(
        last(&log).contains("communication step 0.02 s"),
        "{}",
        last(&log)
    );
    for k in 1..50 {
        assert_eq!(inst.do_step(0.02 * k as f64, 0.02), Status::Ok, "step {k}");
    }
    assert_eq!(warnings(&log), 1);
    // A reset instance is a new one: it warns again.
    assert_eq!(inst.reset(), Status::Ok);
    assert_eq!(inst.setup_experiment(0.0, None), Status::Ok);
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    assert_eq!(inst.do_step(0.0, 0.005), Status::Warning);
    assert_eq!(warnings(&log), 2);
}

fn read(inst: &mut Instance<ControllerFmu>, name: &str) -> f64 {
    let mut x = [f64::NAN];
    assert_eq!(
        inst.get_real(&[testing::vr::<ControllerFmu>(name)], &mut x),
        Status::Ok
    );
    x[0]
}

#[test]
fn reference_value_is_the_reference_at_the_end_of_the_step_and_error_the_one_at_its_start() {
    let square = mav_control::ReferenceChoice::Square.code();
    let (mut inst, _) = instance();
    let reference = testing::vr::<ControllerFmu>("reference");
    assert_eq!(inst.set_integer(&[reference], &[square]), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    assert_eq!(read(&mut inst, "reference_value"), 1.0, "r(0)");
    // The 1 m, 0.1 Hz square wave falls at t = 5 s: the step from 4.99 s ends on it.
    let h = 0.01;
    for k in 0..499 {
        assert_eq!(inst.do_step(k as f64 * h, h), Status::Ok);
    }
    assert_eq!(read(&mut inst, "reference_value"), 1.0, "r(4.99)");
    assert_eq!(inst.do_step(499.0 * h, h), Status::Ok);
    assert_eq!(
        read(&mut inst, "reference_value"),
        -1.0,
        "r(5.00), the end of the step"
    );
    // The law acted on r(4.99) = 1 at the altitude input, 0.
    assert_eq!(read(&mut inst, "error"), 1.0, "e at the start of the step");

    // An input reference is held over the step: the reference_value is the input the step used.
    let (mut inst, _) = instance();
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    let input = testing::vr::<ControllerFmu>("altitude_ref");
    assert_eq!(inst.set_real(&[input], &[2.5]), Status::Ok);
    assert_eq!(inst.do_step(0.0, h), Status::Ok);
    assert_eq!(read(&mut inst, "reference_value"), 2.5);
    assert_eq!(read(&mut inst, "error"), 2.5);
}

#[test]
fn reference_value_starts_at_the_experiment_s_start_time() {
    // The 1 m, 0.1 Hz square wave is -1 m from 5 s to 10 s: an experiment from 7 s starts
    // there, where the plant's initial altitude is.
    let square = mav_control::ReferenceChoice::Square.code();
    let (mut inst, _) = instance();
    assert_eq!(inst.reset(), Status::Ok);
    assert_eq!(inst.setup_experiment(7.0, None), Status::Ok);
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    let reference = testing::vr::<ControllerFmu>("reference");
    assert_eq!(inst.set_integer(&[reference], &[square]), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    assert_eq!(read(&mut inst, "reference_value"), -1.0, "r(7)");
    assert_eq!(read(&mut inst, "error"), -1.0, "r(7) - z, z = 0");
    assert_eq!(inst.do_step(7.0, 0.01), Status::Ok);
    assert_eq!(read(&mut inst, "reference_value"), -1.0, "r(7.01)");
}

#[test]
fn the_committed_state_seeds_are_states_this_controller_reads() {
    let seeds =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../fuzz/seeds/controller_state");
    let n = testing::read_state_seeds::<ControllerFmu>(&seeds, None);
    assert!(n >= 2, "{n} blobs");
}
