//! What the controller FMU refuses, through the C ABI as a master calls it: values that are no
//! item or outside their range, a configuration that does not hold, bad experiment times, Boolean and String calls it
//! cannot take, and a NULL component. Each refusal is fmi2Error, with a log line that says why
//! whenever there is an instance to log it, and changes nothing.

use fmi2_export::abi::*;
use fmi2_testing::{self as testing, cstr, Fmu, ERROR, OK};
use fmu_controller::ControllerFmu;
use std::ptr::{null, null_mut};

type Controller = Fmu<ControllerFmu>;

fn vr(name: &str) -> u32 {
    testing::vr::<ControllerFmu>(name)
}

/// Instantiated, its experiment set up from 0, in initialization mode.
fn initializing() -> Controller {
    let f = Controller::instantiate(None).expect("the controller instantiates");
    assert_eq!(f.setup(None), OK);
    assert_eq!(f.enter(), OK);
    f
}

#[test]
fn a_law_plumbing_or_reference_that_is_no_item_is_refused_at_the_set_call() {
    let f = initializing();
    let cases = [
        (
            "law",
            5,
            "0 = adaptive_fuzzy, 1 = pid, 2 = fixed_fuzzy, 3 = adrc, 4 = paper_fuzzy",
        ),
        ("law", -1, "4 = paper_fuzzy"),
        ("plumbing", 2, "0 = plain, 1 = shared"),
        (
            "reference",
            7,
            "0 = input, 1 = constant, 2 = sine, 3 = square, 4 = step, 5 = staircase, 6 = crossing",
        ),
    ];
    for (name, bad, allowed) in cases {
        let before = f.get_int(vr(name));
        assert_eq!(f.set_int(vr(name), bad), ERROR, "{name} = {bad}");
        let said = f.last_log();
        assert!(
            said.contains(&format!("fmi2SetInteger: {name}: {bad} is not one of"))
                && said.contains(allowed),
            "{said}"
        );
        assert_eq!(
            f.get_int(vr(name)),
            before,
            "{name}: a refused value is not written"
        );
    }
    // Items pass, and the instance initializes with them.
    assert_eq!(f.set_int(vr("law"), 4), OK);
    assert_eq!(f.set_int(vr("plumbing"), 0), OK);
    assert_eq!(f.set_int(vr("reference"), 6), OK);
    assert_eq!(f.exit(), OK);
    // Now they are fixed: even an item is refused.
    assert_eq!(f.set_int(vr("law"), 1), ERROR);
    assert!(
        f.last_log().contains("law is a fixed parameter"),
        "{}",
        f.last_log()
    );
    assert_eq!(f.get_int(vr("law")), 4);
}

#[test]
fn a_real_outside_its_range_is_refused_at_the_set_call_its_minimum_too_when_excluded() {
    let f = initializing();
    for (name, bad, range) in [
        ("hover_amplitude", 0.0, "(0, 90]"),
        ("hover_amplitude", 90.5, "(0, 90]"),
        ("pid.plain.kp", 0.0, "(0, 10000]"),
        ("ref_square_frequency", 0.0, "(0, 50]"),
        ("ref_sine_frequency", -1.0, "(0, 50]"),
        ("ref_step_time", -0.5, "[0, inf)"),
    ] {
        let before = f.get(vr(name));
        assert_eq!(f.set(vr(name), bad), ERROR, "{name} = {bad}");
        let said = f.last_log();
        assert!(
            said.contains(&format!(
                "fmi2SetReal: {name}: value {bad} is outside {range}"
            )),
            "{said}"
        );
        assert_eq!(
            f.get(vr(name)),
            before,
            "{name}: a refused value is not written"
        );
    }
    assert_eq!(
        f.set(vr("ref_square_frequency"), 50.0),
        OK,
        "the maximum is in"
    );
    assert_eq!(f.exit(), OK);
}

#[test]
fn a_configuration_that_does_not_hold_is_refused_at_initialization_and_can_be_corrected() {
    let f = initializing();
    // Each within its range, but the hover trim must lie inside the actuator range.
    assert_eq!(f.set(vr("amplitude_limit"), 50.0), OK);
    assert_eq!(f.exit(), ERROR);
    let said = f.last_log();
    assert!(
        said.contains("fmi2ExitInitializationMode") && said.contains("amplitude_limit"),
        "{said}"
    );
    assert_eq!(f.step(0.0, 0.01), ERROR, "still in initialization mode");
    assert_eq!(f.set(vr("amplitude_limit"), 80.0), OK);
    assert_eq!(f.exit(), OK, "corrected");
    assert_eq!(f.step(0.0, 0.01), OK);
}

#[test]
fn non_finite_or_inverted_experiment_times_are_refused() {
    let f = Controller::instantiate(None).unwrap();
    for (start, stop, why) in [
        (f64::NAN, None, "startTime NaN is not finite"),
        (f64::INFINITY, None, "startTime inf is not finite"),
        (0.0, Some(f64::NAN), "stopTime NaN must be finite"),
        (0.0, Some(f64::INFINITY), "stopTime inf must be finite"),
        (
            1.0,
            Some(0.5),
            "stopTime 0.5 must be finite and not before startTime 1",
        ),
    ] {
        assert_eq!(f.setup_from(start, stop), ERROR, "{start} .. {stop:?}");
        assert!(f.last_log().contains(why), "{}", f.last_log());
    }
    // Nothing was taken: the instance sets up and runs from its own start.
    assert_eq!(f.setup_from(2.0, Some(2.05)), OK);
    assert_eq!(f.enter(), OK);
    assert_eq!(f.exit(), OK);
    assert_eq!(f.step(0.0, 0.01), ERROR, "time starts at 2 s");
    assert_eq!(f.step(2.0, 0.01), OK);
    assert_eq!(f.step(2.01, 0.05), ERROR, "past the stop time");
}

#[test]
fn set_boolean_takes_the_coupling_switch_before_initialization_only() {
    let f = initializing();
    let delay = vr("coupling_delay");
    assert!(f.get_bool(delay), "on by default");
    assert_eq!(f.set_bool(delay, false), OK);
    assert!(!f.get_bool(delay));
    // No other Boolean exists: the Integer `law` is no Boolean value reference.
    assert_eq!(f.set_bool(vr("law"), true), ERROR);
    assert!(
        f.last_log().contains("unknown Boolean value reference"),
        "{}",
        f.last_log()
    );
    let v = [fmi2Boolean::from(true)];
    assert_eq!(
        unsafe { set_boolean::<ControllerFmu>(f.desc, f.c, null(), 1, v.as_ptr()) },
        ERROR
    );
    assert!(f.last_log().contains("NULL array"), "{}", f.last_log());
    assert_eq!(f.exit(), OK);
    assert_eq!(f.set_bool(delay, true), ERROR);
    assert!(f.last_log().contains("coupling_delay is a fixed parameter"));
    assert!(!f.get_bool(delay), "unchanged");
}

#[test]
fn set_string_refuses_null_and_non_utf8_values_and_the_controller_has_no_string() {
    let f = initializing();
    let unknown = 0;
    assert_eq!(f.set_str(unknown, null()), ERROR);
    assert!(
        f.last_log().contains("a value is NULL or not UTF-8"),
        "{}",
        f.last_log()
    );
    let latin1 = b"caf\xe9\0";
    assert_eq!(f.set_str(unknown, latin1.as_ptr().cast()), ERROR);
    assert!(
        f.last_log().contains("a value is NULL or not UTF-8"),
        "{}",
        f.last_log()
    );
    let fine = cstr("fine");
    assert_eq!(f.set_str(unknown, fine.as_ptr()), ERROR);
    assert!(
        f.last_log().contains("unknown String value reference 0"),
        "{}",
        f.last_log()
    );
    assert_eq!(f.exit(), OK, "the refusals left the instance usable");
}

#[test]
fn a_null_component_is_refused_by_every_call() {
    let d = testing::description::<ControllerFmu>();
    let c = null_mut();
    type M = ControllerFmu;
    let (vr, mut x, mut i, mut b) = (vr("law"), 0.0, 0, 0);
    let mut s: fmi2String = null();
    let mut state: fmi2FMUstate = null_mut();
    let mut size = 0;
    let statuses = unsafe {
        [
            (
                "fmi2SetDebugLogging",
                set_debug_logging::<M>(d, c, 0, 0, null()),
            ),
            (
                "fmi2SetupExperiment",
                setup_experiment::<M>(d, c, 0, 0.0, 0.0, 0, 0.0),
            ),
            (
                "fmi2EnterInitializationMode",
                enter_initialization_mode::<M>(d, c),
            ),
            (
                "fmi2ExitInitializationMode",
                exit_initialization_mode::<M>(d, c),
            ),
            ("fmi2SetReal", set_real::<M>(d, c, &vr, 1, &x)),
            ("fmi2GetReal", get_real::<M>(d, c, &vr, 1, &mut x)),
            ("fmi2SetInteger", set_integer::<M>(d, c, &vr, 1, &i)),
            ("fmi2GetInteger", get_integer::<M>(d, c, &vr, 1, &mut i)),
            ("fmi2SetBoolean", set_boolean::<M>(d, c, &vr, 1, &b)),
            ("fmi2GetBoolean", get_boolean::<M>(d, c, &vr, 1, &mut b)),
            ("fmi2SetString", set_string::<M>(d, c, &vr, 1, &s)),
            ("fmi2GetString", get_string::<M>(d, c, &vr, 1, &mut s)),
            ("fmi2GetFMUstate", get_fmu_state::<M>(d, c, &mut state)),
            ("fmi2SetFMUstate", set_fmu_state::<M>(d, c, state)),
            ("fmi2FreeFMUstate", free_fmu_state::<M>(d, c, &mut state)),
            (
                "fmi2SerializedFMUstateSize",
                serialized_fmu_state_size::<M>(d, c, state, &mut size),
            ),
            ("fmi2Terminate", terminate::<M>(d, c)),
            ("fmi2Reset", reset::<M>(d, c)),
            ("fmi2GetRealStatus", get_real_status::<M>(d, c, 0, &mut x)),
        ]
    };
    for (function, status) in statuses {
        assert_eq!(status, ERROR, "{function}(NULL)");
    }
    assert!(state.is_null(), "no state was made");
    // And freeing it is a no-op, not a crash.
    unsafe { free_instance::<M>(d, c) };
}
