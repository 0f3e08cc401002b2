//! The layer through its C ABI, as a master calls it, on the test-only `Trivial` model.

use fmi2_export::abi::*;
use fmi2_export::trivial::{self, Trivial};
use fmi2_testing::*;
use std::ffi::{c_char, CStr};
use std::ptr::{null, null_mut};
use std::sync::Arc;

#[test]
fn instantiate_refuses_bad_arguments_with_a_log_line() {
    let guid = describe().guid.clone();
    for (name, kind, g, why) in [
        ("", 1, guid.as_str(), "instanceName"),
        ("a", 0, guid.as_str(), "Co-Simulation only"),
        ("a", 1, "{not-the-guid}", "does not match"),
    ] {
        let (c, log) = try_instantiate::<Trivial>(describe, name, kind, g, None);
        assert!(c.is_null(), "{why}");
        assert!(
            log.lock().unwrap()[0].contains(why),
            "{:?}",
            log.lock().unwrap()
        );
    }
    let name = cstr("a");
    let g = cstr(&guid);
    let c = unsafe {
        instantiate::<Trivial>(describe, name.as_ptr(), 1, g.as_ptr(), null(), null(), 0, 0)
    };
    assert!(c.is_null(), "NULL callbacks");
    let mut functions = callbacks(&Arc::new(Log::default()));
    functions.logger = None;
    let c = unsafe {
        instantiate::<Trivial>(
            describe,
            name.as_ptr(),
            1,
            g.as_ptr(),
            null(),
            &functions,
            0,
            0,
        )
    };
    assert!(c.is_null(), "NULL logger");
}

#[test]
fn resources_are_resolved_from_file_uris_when_needed() {
    let guid = describe_needs_resources().guid.clone();
    let dir = std::env::temp_dir().join(format!("fmi2 res {}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let uri = format!("file://{}", dir.display()).replace(' ', "%20");
    for (location, ok) in [
        (None, false),
        (Some("file:///no/such/dir"), false),
        (Some("http://example.org/r"), false),
        (Some(uri.as_str()), true),
        (Some(&*uri.replacen("file://", "file:", 1)), true),
    ] {
        let (c, log) =
            try_instantiate::<NeedsResources>(describe_needs_resources, "r", 1, &guid, location);
        assert_eq!(!c.is_null(), ok, "{location:?}: {:?}", log.lock().unwrap());
        if !c.is_null() {
            unsafe { free_instance::<NeedsResources>(describe_needs_resources(), c) };
        } else {
            assert!(log.lock().unwrap()[0].contains("fmuResourceLocation"));
        }
    }
}

#[test]
fn illegal_call_sequences_are_errors_that_log() {
    let f = Fmu::new();
    assert_eq!(f.step(0.0, 0.01), ERROR);
    assert!(f
        .last_log()
        .contains("fmi2DoStep is not allowed in state Instantiated"));
    assert_eq!(f.exit(), ERROR);
    assert_eq!(
        f.get_status(trivial::Y.vr()),
        ERROR,
        "outputs are not readable before initialization"
    );
    assert_eq!(f.setup(Some(1.0)), OK);
    assert_eq!(f.enter(), OK);
    assert_eq!(f.setup(None), ERROR);
    assert_eq!(f.enter(), ERROR);
    assert_eq!(f.exit(), OK);
    assert_eq!(unsafe { terminate::<Trivial>(f.desc, f.c) }, OK);
    assert_eq!(f.step(0.0, 0.01), ERROR);
    assert_eq!(
        f.get(trivial::Y.vr()),
        0.0,
        "outputs stay readable after termination"
    );
}

#[test]
fn null_component_and_null_arrays_are_errors() {
    let d = describe();
    assert_eq!(
        unsafe { do_step::<Trivial>(d, null_mut(), 0.0, 0.01, 0) },
        ERROR
    );
    let f = Fmu::running();
    let mut x = 0.0;
    assert_eq!(
        unsafe { get_real::<Trivial>(d, f.c, null(), 1, &mut x) },
        ERROR
    );
    assert!(f.last_log().contains("NULL array"));
    assert_eq!(
        unsafe { set_real::<Trivial>(d, f.c, &trivial::U.vr(), 1, null()) },
        ERROR
    );
    assert_eq!(
        unsafe { get_real::<Trivial>(d, f.c, null(), 0, null_mut()) },
        OK,
        "nvr = 0 may pass NULL"
    );
}

#[test]
fn value_checks_refuse_and_change_nothing() {
    let f = Fmu::running();
    assert_eq!(f.set(99, 1.0), ERROR);
    assert!(f.last_log().contains("unknown Real value reference 99"));
    assert_eq!(f.set(trivial::Y.vr(), 1.0), ERROR);
    assert!(f.last_log().contains("y is an output"));
    assert_eq!(f.set(trivial::OFFSET.vr(), 1.0), ERROR);
    assert!(f.last_log().contains("offset is a fixed parameter"));
    assert_eq!(
        f.set_int(trivial::FAULT.vr(), 1),
        ERROR,
        "fixed Integer parameter"
    );
    assert_eq!(f.set(trivial::K.vr(), 2.0), OK, "tunable parameter");
    assert_eq!(f.set(trivial::K.vr(), 1e9), ERROR, "parameter above max");
    assert_eq!(
        f.set_reals(&[trivial::U.vr(), trivial::K.vr()], &[5.0, f64::NAN]),
        ERROR
    );
    assert!(f.last_log().contains("not finite"));
    assert_eq!(f.get(trivial::U.vr()), 0.0, "a refused call writes nothing");
    assert_eq!(f.get(trivial::K.vr()), 2.0);
    assert_eq!(f.set(trivial::U.vr(), f64::INFINITY), ERROR);
    assert_eq!(f.set(trivial::U.vr(), 3.0), OK);
    assert_eq!(f.step(0.0, 0.01), OK);
    assert_eq!(f.get(trivial::Y.vr()), 6.0);
}

#[test]
fn an_enumeration_refuses_a_value_that_is_no_item_at_the_set_call() {
    let f = Fmu::new();
    assert_eq!(f.setup(None), OK);
    assert_eq!(f.enter(), OK);
    let items = "0 = none, 1 = panic, 2 = discard, 3 = refuse";
    for bad in [4, -1, i32::MAX] {
        assert_eq!(f.set_int(trivial::FAULT.vr(), bad), ERROR, "fault = {bad}");
        assert!(
            f.last_log().contains(&format!(
                "fmi2SetInteger: fault: {bad} is not one of {items}"
            )),
            "{}",
            f.last_log()
        );
    }
    let mut x = -1;
    let status = unsafe { get_integer::<Trivial>(f.desc, f.c, &trivial::FAULT.vr(), 1, &mut x) };
    assert_eq!((status, x), (OK, 0), "a refused value is not written");
    assert_eq!(f.set_int(trivial::FAULT.vr(), 2), OK);
    assert_eq!(f.exit(), OK, "an item passes to the model");
    assert_eq!(
        f.step(0.0, 0.01),
        DISCARD,
        "fault = 2 (discard) took effect"
    );
}

#[test]
fn step_arguments_are_checked() {
    let f = Fmu::new();
    assert_eq!(f.setup(Some(0.05)), OK);
    assert_eq!(f.enter(), OK);
    assert_eq!(f.exit(), OK);
    for h in [0.0, -0.01, f64::NAN, f64::INFINITY] {
        assert_eq!(f.step(0.0, h), ERROR, "h = {h}");
    }
    assert_eq!(f.step(0.5, 0.01), ERROR);
    assert!(f.last_log().contains("not where the last step ended"));
    let mut t = 0.0;
    for _ in 0..5 {
        // Masters send accumulated step sizes like 0.009999999999999998.
        let h = 0.009999999999999998;
        assert_eq!(f.step(t, h), OK, "t = {t}");
        t += h;
    }
    assert_eq!(f.step(t, 0.01), ERROR);
    assert!(f.last_log().contains("passes the stop time"));
    let mut last = 0.0;
    assert_eq!(
        unsafe { get_real_status::<Trivial>(f.desc, f.c, FMI2_LAST_SUCCESSFUL_TIME, &mut last) },
        OK
    );
    // measured exactly equal at 640f6fa
    assert_eq!(last, t);
}

#[test]
fn start_values_read_back_during_initialization() {
    let f = Fmu::new();
    assert_eq!(f.enter(), OK);
    assert_eq!(f.get(trivial::K.vr()), 1.0);
    assert_eq!(f.get(trivial::U.vr()), 0.0);
    let mut b = 0;
    assert_eq!(
        unsafe { get_boolean::<Trivial>(f.desc, f.c, &trivial::ENABLED.vr(), 1, &mut b) },
        OK
    );
    assert_eq!(b, 1);
    let mut s: fmi2String = null();
    assert_eq!(
        unsafe { get_string::<Trivial>(f.desc, f.c, &trivial::LABEL.vr(), 1, &mut s) },
        OK
    );
    assert_eq!(unsafe { CStr::from_ptr(s) }.to_str().unwrap(), "trivial");
    let v = cstr("renamed");
    assert_eq!(
        unsafe { set_string::<Trivial>(f.desc, f.c, &trivial::LABEL.vr(), 1, &v.as_ptr()) },
        OK
    );
    assert_eq!(
        unsafe { get_string::<Trivial>(f.desc, f.c, &trivial::LABEL.vr(), 1, &mut s) },
        OK
    );
    assert_eq!(unsafe { CStr::from_ptr(s) }.to_str().unwrap(), "renamed");
    assert_eq!(f.set(trivial::OFFSET.vr(), 4.0), OK);
    assert_eq!(
        f.get(trivial::Y.vr()),
        4.0,
        "outputs follow parameters during initialization"
    );
}

/// Found by scripts/fuzz on the controller: a state that went infinite serialized as JSON
/// `null` and the FMU then refused its own blob. A step (or an initialization) that leaves a
/// Real infinite or NaN is refused, naming it, and the state saved before it restores; a state
/// whose model holds one (the plant's after fmi2Discard) is refused at serialization
/// (fmu-plant/tests/adapter.rs, and the layer's unit test of the read-back).
#[test]
fn a_step_that_leaves_a_real_infinite_is_refused_and_the_state_before_it_restores() {
    let f = Fmu::running();
    let d = f.desc;
    let mut s: fmi2FMUstate = null_mut();
    assert_eq!(unsafe { get_fmu_state::<Trivial>(d, f.c, &mut s) }, OK);
    f.set(trivial::U.vr(), 1e308);
    assert_eq!(f.step(0.0, 1e10), ERROR);
    assert!(f.logged("left x is inf"), "{}", f.last_log());
    assert_eq!(unsafe { set_fmu_state::<Trivial>(d, f.c, s) }, OK);
    assert_eq!(f.get(trivial::X.vr()), 0.0);
    assert!(!blob_of(&f, s).is_empty());
    assert_eq!(f.step(0.0, 0.01), OK);
    assert_eq!(unsafe { free_fmu_state::<Trivial>(d, f.c, &mut s) }, OK);
}

/// The blob of `s`, asked for as a master does: its size, then its bytes.
fn blob_of(f: &Fmu, s: fmi2FMUstate) -> Vec<c_char> {
    let mut size = 0;
    assert_eq!(
        unsafe { serialized_fmu_state_size::<Trivial>(f.desc, f.c, s, &mut size) },
        OK
    );
    let mut blob = vec![0 as c_char; size];
    assert_eq!(
        unsafe { serialize_fmu_state::<Trivial>(f.desc, f.c, s, blob.as_mut_ptr(), size) },
        OK
    );
    blob
}

/// The size call keeps the blob it made for the bytes call: a state overwritten in place
/// between the two must give its new bytes, and their size must be asked again.
#[test]
fn a_state_overwritten_after_its_size_was_asked_serializes_as_it_is_now() {
    let f = Fmu::running();
    let d = f.desc;
    let mut s: fmi2FMUstate = null_mut();
    assert_eq!(unsafe { get_fmu_state::<Trivial>(d, f.c, &mut s) }, OK);
    let at_start = blob_of(&f, s);
    let mut size = 0;
    assert_eq!(
        unsafe { serialized_fmu_state_size::<Trivial>(d, f.c, s, &mut size) },
        OK
    );
    f.set(trivial::U.vr(), 1.0);
    for i in 0..10 {
        assert_eq!(f.step(i as f64 * 0.01, 0.01), OK);
    }
    assert_eq!(unsafe { get_fmu_state::<Trivial>(d, f.c, &mut s) }, OK);
    let later = blob_of(&f, s);
    assert_ne!(later, at_start);

    let g = Fmu::running();
    let mut s2: fmi2FMUstate = null_mut();
    assert_eq!(
        unsafe { deserialize_fmu_state::<Trivial>(d, g.c, later.as_ptr(), later.len(), &mut s2) },
        OK
    );
    assert_eq!(unsafe { set_fmu_state::<Trivial>(d, g.c, s2) }, OK);
    assert_eq!(
        g.get(trivial::X.vr()).to_bits(),
        f.get(trivial::X.vr()).to_bits()
    );
    // Asked again, the same state gives the same bytes.
    assert_eq!(blob_of(&f, s), later);
    assert_eq!(unsafe { free_fmu_state::<Trivial>(d, f.c, &mut s) }, OK);
    assert_eq!(unsafe { free_fmu_state::<Trivial>(d, g.c, &mut s2) }, OK);
}

#[test]
fn fmu_state_round_trips_in_memory_and_serialized() {
    let f = Fmu::running();
    let d = f.desc;
    f.set(trivial::U.vr(), 1.0);
    for i in 0..10 {
        assert_eq!(f.step(i as f64 * 0.01, 0.01), OK);
    }
    let mut s: fmi2FMUstate = null_mut();
    assert_eq!(unsafe { get_fmu_state::<Trivial>(d, f.c, &mut s) }, OK);
    let x10 = f.get(trivial::X.vr());
    f.set(trivial::U.vr(), 7.0);
    assert_eq!(f.step(0.1, 0.01), OK);
    assert_ne!(f.get(trivial::X.vr()), x10);
    assert_eq!(unsafe { set_fmu_state::<Trivial>(d, f.c, s) }, OK);
    assert_eq!(f.get(trivial::X.vr()), x10);
    assert_eq!(f.get(trivial::U.vr()), 1.0, "inputs are part of the state");

    let mut size = 0;
    assert_eq!(
        unsafe { serialized_fmu_state_size::<Trivial>(d, f.c, s, &mut size) },
        OK
    );
    let mut blob = vec![0 as c_char; size];
    assert_eq!(
        unsafe { serialize_fmu_state::<Trivial>(d, f.c, s, blob.as_mut_ptr(), size) },
        OK
    );
    assert_eq!(
        unsafe { serialize_fmu_state::<Trivial>(d, f.c, s, blob.as_mut_ptr(), size - 1) },
        ERROR
    );

    let g = Fmu::running();
    let mut s2: fmi2FMUstate = null_mut();
    assert_eq!(
        unsafe { deserialize_fmu_state::<Trivial>(d, g.c, blob.as_ptr(), size, &mut s2) },
        OK
    );
    assert_eq!(unsafe { set_fmu_state::<Trivial>(d, g.c, s2) }, OK);
    assert_eq!(g.step(0.1, 0.01), OK);
    assert_eq!(f.step(0.1, 0.01), OK);
    assert_eq!(
        g.get(trivial::X.vr()).to_bits(),
        f.get(trivial::X.vr()).to_bits()
    );

    for cut in [0, 10, size / 2, size - 1] {
        let mut bad: fmi2FMUstate = null_mut();
        assert_eq!(
            unsafe { deserialize_fmu_state::<Trivial>(d, g.c, blob.as_ptr(), cut, &mut bad) },
            ERROR
        );
        assert!(bad.is_null());
    }
    let mut damaged = blob.clone();
    damaged[size - 3] ^= 0x11;
    let mut bad: fmi2FMUstate = null_mut();
    assert_eq!(
        unsafe { deserialize_fmu_state::<Trivial>(d, g.c, damaged.as_ptr(), size, &mut bad) },
        ERROR
    );
    assert!(g.last_log().contains("damaged"), "{}", g.last_log());
    assert_eq!(
        g.step(0.11, 0.01),
        OK,
        "a refused state leaves the instance usable"
    );

    let other = describe_needs_resources();
    let dir = std::env::temp_dir();
    let uri = format!("file://{}", dir.display());
    let (oc, _log) = try_instantiate::<NeedsResources>(
        describe_needs_resources,
        "o",
        1,
        &other.guid,
        Some(&uri),
    );
    let mut foreign: fmi2FMUstate = null_mut();
    assert_eq!(
        unsafe {
            deserialize_fmu_state::<NeedsResources>(other, oc, blob.as_ptr(), size, &mut foreign)
        },
        ERROR
    );
    assert_eq!(
        unsafe { set_fmu_state::<NeedsResources>(other, oc, s) },
        ERROR,
        "state pointer of another FMU"
    );
    unsafe { free_instance::<NeedsResources>(other, oc) };

    for mut st in [s, s2] {
        assert_eq!(unsafe { free_fmu_state::<Trivial>(d, f.c, &mut st) }, OK);
        assert!(st.is_null());
    }
}

#[test]
fn reset_returns_to_start_values() {
    let f = Fmu::running();
    f.set(trivial::U.vr(), 2.0);
    f.set(trivial::K.vr(), 3.0);
    assert_eq!(f.step(0.0, 0.01), OK);
    assert_eq!(unsafe { reset::<Trivial>(f.desc, f.c) }, OK);
    assert_eq!(f.step(0.01, 0.01), ERROR, "reset returns to Instantiated");
    assert_eq!(f.enter(), OK);
    assert_eq!(f.get(trivial::K.vr()), 1.0);
    assert_eq!(f.get(trivial::U.vr()), 0.0);
    assert_eq!(f.exit(), OK);
    assert_eq!(
        f.step(0.0, 0.01),
        OK,
        "time starts again from the start time"
    );
    assert_eq!(f.get(trivial::X.vr()), 0.0);
}

#[test]
fn a_panic_becomes_an_error_with_a_log_line() {
    let f = Fmu::new();
    f.enter();
    assert_eq!(f.set_int(trivial::FAULT.vr(), 1), OK);
    assert_eq!(f.exit(), OK);
    assert_eq!(f.step(0.0, 0.01), ERROR);
    assert!(
        f.logged("internal error (panic: fault = 1 panics in do_step)"),
        "{:?}",
        f.log
    );
    assert_eq!(f.step(0.0, 0.01), ERROR, "Error state");
    assert_eq!(unsafe { reset::<Trivial>(f.desc, f.c) }, OK);
    assert_eq!(f.enter(), OK);
    assert_eq!(f.exit(), OK);
    assert_eq!(f.step(0.0, 0.01), OK);
}

#[test]
fn a_discarded_step_fails_the_step_and_a_refused_initialization_can_be_corrected() {
    let f = Fmu::new();
    f.enter();
    f.set_int(trivial::FAULT.vr(), 2);
    f.exit();
    assert_eq!(f.step(0.0, 0.01), DISCARD);
    assert!(f.last_log().contains("discards"));
    assert_eq!(
        f.step(0.0, 0.01),
        ERROR,
        "StepFailed allows no further step"
    );
    assert_eq!(unsafe { terminate::<Trivial>(f.desc, f.c) }, OK);

    let g = Fmu::new();
    g.enter();
    g.set_int(trivial::FAULT.vr(), 3);
    assert_eq!(g.exit(), ERROR);
    assert!(g.last_log().contains("refuses initialization"));
    assert_eq!(
        g.set_int(trivial::FAULT.vr(), 0),
        OK,
        "still in initialization mode"
    );
    assert_eq!(g.exit(), OK);
}

#[test]
fn debug_logging_categories() {
    let f = Fmu::new();
    let names = [cstr("logCalls")];
    let ptrs: Vec<fmi2String> = names.iter().map(|n| n.as_ptr()).collect();
    assert_eq!(
        unsafe { set_debug_logging::<Trivial>(f.desc, f.c, 1, 1, ptrs.as_ptr()) },
        OK
    );
    f.enter();
    assert!(f.logged("fmi2EnterInitializationMode"));
    let bad = [cstr("logNoSuchThing")];
    let ptrs: Vec<fmi2String> = bad.iter().map(|n| n.as_ptr()).collect();
    assert_eq!(
        unsafe { set_debug_logging::<Trivial>(f.desc, f.c, 1, 1, ptrs.as_ptr()) },
        ERROR
    );
    assert!(f.last_log().contains("unknown log category"));
    assert_eq!(
        unsafe { set_debug_logging::<Trivial>(f.desc, f.c, 0, 0, null()) },
        OK
    );
}

#[test]
fn unsupported_functions_answer_error() {
    let f = Fmu::running();
    assert_eq!(
        unsafe { unsupported::<Trivial>(f.desc, f.c, "fmi2CancelStep", "synchronous") },
        ERROR
    );
    assert!(f.last_log().contains("fmi2CancelStep: not supported"));
}

fn run(u: f64) -> Vec<u64> {
    let f = Fmu::running();
    let mut out = Vec::new();
    for i in 0..2000 {
        f.set(trivial::U.vr(), u * (i as f64 * 0.01).sin());
        assert_eq!(f.step(i as f64 * 0.01, 0.01), OK);
        out.push(f.get(trivial::X.vr()).to_bits());
    }
    out
}

#[test]
fn instances_on_threads_give_identical_results() {
    let reference = run(1.5);
    let handles: Vec<_> = (0..8).map(|_| std::thread::spawn(|| run(1.5))).collect();
    for h in handles {
        assert_eq!(h.join().unwrap(), reference);
    }
}
