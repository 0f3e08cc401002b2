//! `fmi2DeSerializeFMUstate` with arbitrary bytes, and with well-formed blobs (the right
//! header and checksum) around an arbitrary payload, so that the fuzzer reaches the payload's
//! parser instead of stopping at the checksum. A state the FMU accepts must then be usable:
//! it is set, every variable read, stepped, and serialized again, and that blob must be
//! accepted in turn.

use crate::master::{check_logged, describe, Master, DISCARD, OK};
use fmi2_export::abi::*;
use fmi2_export::{state_blob, Model, VarType};
use std::ffi::c_char;
use std::ptr::null_mut;

/// The input's first byte picks the mode: even, the rest is the blob as given; odd, the rest
/// is the payload of a well-formed blob.
pub fn run<M: Model>(data: &[u8]) {
    let desc = describe::<M>();
    let (mode, rest) = data.split_first().map_or((0, &[][..]), |(m, r)| (*m, r));
    let blob = if mode % 2 == 0 {
        rest.to_vec()
    } else {
        state_blob::encode(desc.model_identifier(), &desc.guid, rest)
    };
    let master = Master::default();
    let c = master.instantiate::<M>(false);
    assert!(!c.is_null(), "instantiation: {:?}", master.log.take());
    master.log.take();
    let mut state: fmi2FMUstate = null_mut();
    if deserialize::<M>(&master, c, &blob, &mut state) == OK {
        exercise::<M>(&master, c, state);
    } else {
        assert!(state.is_null(), "a refused blob must not give a state");
    }
    unsafe {
        let st = free_fmu_state::<M>(desc, c, &mut state);
        check_logged(&master.log, "fmi2FreeFMUstate", st);
        free_instance::<M>(desc, c);
    }
}

/// fmi2DeSerializeFMUstate, its refusal checked for a reason.
pub fn deserialize<M: Model>(
    master: &Master,
    c: fmi2Component,
    blob: &[u8],
    state: &mut fmi2FMUstate,
) -> i32 {
    let st = deserialize_unchecked::<M>(c, blob, state);
    check_logged(&master.log, "fmi2DeSerializeFMUstate", st);
    st
}

pub fn deserialize_unchecked<M: Model>(
    c: fmi2Component,
    blob: &[u8],
    state: &mut fmi2FMUstate,
) -> i32 {
    unsafe {
        deserialize_fmu_state::<M>(
            describe::<M>(),
            c,
            blob.as_ptr() as *const c_char,
            blob.len(),
            state,
        )
    }
}

/// The blob of a state, through fmi2SerializedFMUstateSize and fmi2SerializeFMUstate.
pub fn serialize<M: Model>(master: &Master, c: fmi2Component, state: fmi2FMUstate) -> Vec<u8> {
    try_serialize::<M>(master, c, state)
        .unwrap_or_else(|st| panic!("an accepted state must serialize (status {st})"))
}

/// The blob of a state, or the status that refused it (its reason logged): only a state a
/// step left non-finite, after fmi2Discard, may be refused, since the format has no NaN.
pub fn try_serialize<M: Model>(
    master: &Master,
    c: fmi2Component,
    state: fmi2FMUstate,
) -> Result<Vec<u8>, i32> {
    let desc = describe::<M>();
    let mut size = 0;
    let st = unsafe { serialized_fmu_state_size::<M>(desc, c, state, &mut size) };
    check_logged(&master.log, "fmi2SerializedFMUstateSize", st);
    if st != OK {
        return Err(st);
    }
    let mut blob = vec![0u8; size];
    let st = unsafe { serialize_fmu_state::<M>(desc, c, state, blob.as_mut_ptr() as *mut _, size) };
    check_logged(&master.log, "fmi2SerializeFMUstate", st);
    assert_eq!(st, OK, "a state with a size must serialize");
    Ok(blob)
}

/// Set the state, and check what a master does next works or is refused with a reason.
fn exercise<M: Model>(master: &Master, c: fmi2Component, state: fmi2FMUstate) {
    let desc = describe::<M>();
    let st = unsafe { set_fmu_state::<M>(desc, c, state) };
    check_logged(&master.log, "fmi2SetFMUstate", st);
    assert_eq!(st, OK, "an accepted state must be settable");
    round_trip::<M>(master, c, state);
    read_all::<M>(master, c);
    let mut t = 0.0;
    let st = unsafe { get_real_status::<M>(desc, c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) };
    check_logged(&master.log, "fmi2GetRealStatus", st);
    let h = desc.info.default_step_size;
    let mut discarded = false;
    for _ in 0..3 {
        let st = unsafe { do_step::<M>(desc, c, t, h, 0) };
        check_logged(&master.log, "fmi2DoStep", st);
        discarded |= st == DISCARD;
        t += h;
    }
    read_all::<M>(master, c);
    let mut now: fmi2FMUstate = null_mut();
    let st = unsafe { get_fmu_state::<M>(desc, c, &mut now) };
    check_logged(&master.log, "fmi2GetFMUstate", st);
    if st == OK {
        if discarded {
            // A diverged step may leave NaN, which no blob carries: refused, or it round-trips.
            if let Ok(blob) = try_serialize::<M>(master, c, now) {
                read_back::<M>(master, c, &blob);
            }
        } else {
            round_trip::<M>(master, c, now);
        }
        let st = unsafe { free_fmu_state::<M>(desc, c, &mut now) };
        check_logged(&master.log, "fmi2FreeFMUstate", st);
    }
}

/// A state the FMU holds serializes into a blob it accepts.
pub fn round_trip<M: Model>(master: &Master, c: fmi2Component, state: fmi2FMUstate) {
    read_back::<M>(master, c, &serialize::<M>(master, c, state));
}

/// A blob the FMU serialized itself deserializes.
fn read_back<M: Model>(master: &Master, c: fmi2Component, blob: &[u8]) {
    let mut again: fmi2FMUstate = null_mut();
    assert_eq!(
        deserialize::<M>(master, c, blob, &mut again),
        OK,
        "the FMU refused a blob it serialized itself"
    );
    let st = unsafe { free_fmu_state::<M>(describe::<M>(), c, &mut again) };
    check_logged(&master.log, "fmi2FreeFMUstate", st);
}

/// fmi2Get* of every variable, one call per type.
pub fn read_all<M: Model>(master: &Master, c: fmi2Component) {
    let desc = describe::<M>();
    let vrs = |t: VarType| -> Vec<u32> {
        desc.info
            .variables
            .iter()
            .filter(|v| v.var_type == t)
            .map(|v| v.vr)
            .collect()
    };
    unsafe {
        let v = vrs(VarType::Real);
        let mut out = vec![0.0; v.len()];
        let st = get_real::<M>(desc, c, v.as_ptr(), v.len(), out.as_mut_ptr());
        check_logged(&master.log, "fmi2GetReal", st);
        let v = vrs(VarType::Integer);
        let mut out = vec![0; v.len()];
        let st = get_integer::<M>(desc, c, v.as_ptr(), v.len(), out.as_mut_ptr());
        check_logged(&master.log, "fmi2GetInteger", st);
        let v = vrs(VarType::Boolean);
        let mut out = vec![0; v.len()];
        let st = get_boolean::<M>(desc, c, v.as_ptr(), v.len(), out.as_mut_ptr());
        check_logged(&master.log, "fmi2GetBoolean", st);
        let v = vrs(VarType::String);
        let mut out = vec![std::ptr::null(); v.len()];
        let st = get_string::<M>(desc, c, v.as_ptr(), v.len(), out.as_mut_ptr());
        check_logged(&master.log, "fmi2GetString", st);
    }
}
