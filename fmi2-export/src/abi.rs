//! The FMI 2.0 C ABI over [`Instance`]: pointer and string conversion, NULL checks, and a panic
//! barrier around every call. [`export_fmi2!`](crate::export_fmi2) instantiates these functions
//! for one model under the standard's plain names. Their contract is the FMI 2.0 standard's.
#![allow(clippy::missing_safety_doc, non_camel_case_types)]

use crate::description::Description;
use crate::instance::{Instance, Snapshot};
use crate::logger::{Logger, Sink};
use crate::model::Model;
use crate::Status;
use std::any::Any;
use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

pub type fmi2Component = *mut c_void;
pub type fmi2ComponentEnvironment = *mut c_void;
pub type fmi2FMUstate = *mut c_void;
pub type fmi2ValueReference = c_uint;
pub type fmi2Real = f64;
pub type fmi2Integer = c_int;
pub type fmi2Boolean = c_int;
pub type fmi2String = *const c_char;
pub type fmi2Byte = c_char;
pub type fmi2Status = c_int;
pub type fmi2Type = c_int;
pub type fmi2StatusKind = c_int;

pub const FMI2_MODEL_EXCHANGE: fmi2Type = 0;
pub const FMI2_CO_SIMULATION: fmi2Type = 1;
pub const FMI2_DO_STEP_STATUS: fmi2StatusKind = 0;
pub const FMI2_PENDING_STATUS: fmi2StatusKind = 1;
pub const FMI2_LAST_SUCCESSFUL_TIME: fmi2StatusKind = 2;
pub const FMI2_TERMINATED: fmi2StatusKind = 3;

pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    ),
>;

#[repr(C)]
#[derive(Clone, Copy)]
pub struct fmi2CallbackFunctions {
    pub logger: fmi2CallbackLogger,
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    pub step_finished: Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>,
    pub component_environment: fmi2ComponentEnvironment,
}

pub const TYPES_PLATFORM: &CStr = c"default";
pub const VERSION: &CStr = c"2.0";

const ERROR: fmi2Status = Status::Error as fmi2Status;

/// The master's logger with its environment pointer. The master promises both stay valid and
/// callable from any thread that calls the instance.
struct MasterLogger {
    callback: unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    ),
    env: fmi2ComponentEnvironment,
    name: CString,
}

unsafe impl Send for MasterLogger {}

impl MasterLogger {
    fn call(&self, status: Status, category: &str, message: &str) {
        let category = to_cstring(category);
        let message = to_cstring(message);
        // "%s" as the format: a message is never interpreted as one.
        unsafe {
            (self.callback)(
                self.env,
                self.name.as_ptr(),
                status as fmi2Status,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            )
        };
    }
}

fn to_cstring(s: &str) -> CString {
    CString::new(s.replace('\0', "\\0")).expect("NULs were replaced")
}

/// Magic at the head of every instance and state allocation, so a foreign or freed pointer is
/// usually refused instead of trusted.
#[repr(C)]
struct Tagged<T> {
    magic: u64,
    value: T,
}

const INSTANCE_MAGIC: u64 = 0x4657_4d41_5649_4e53;
const STATE_MAGIC: u64 = 0x4657_4d41_5653_5441;

fn magic_for(base: u64, desc: &Description) -> u64 {
    base ^ u64::from(crc32fast::hash(desc.guid.as_bytes()))
}

/// An instance plus the strings fmi2GetString lent out, which must outlive the call.
pub struct Slot<M: Model> {
    instance: Instance<M>,
    lent_strings: Vec<CString>,
}

fn panic_message(payload: &(dyn Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown payload".into())
}

unsafe fn slot<'a, M: Model>(c: fmi2Component, desc: &Description) -> Option<&'a mut Slot<M>> {
    let tagged = (c as *mut Tagged<Slot<M>>).as_mut()?;
    (tagged.magic == magic_for(INSTANCE_MAGIC, desc)).then_some(&mut tagged.value)
}

/// Run `f` on the instance behind `c`, converting a panic into fmi2Error with a log line.
pub unsafe fn call<M: Model>(
    desc: &'static Description,
    c: fmi2Component,
    function: &str,
    f: impl FnOnce(&mut Slot<M>) -> Status,
) -> fmi2Status {
    let Some(s) = slot::<M>(c, desc) else {
        // No instance, so no logger to tell.
        return ERROR;
    };
    let ptr: *mut Slot<M> = s;
    match catch_unwind(AssertUnwindSafe(|| f(&mut *ptr))) {
        Ok(status) => status as fmi2Status,
        Err(payload) => {
            let message = panic_message(&*payload);
            let r = catch_unwind(AssertUnwindSafe(|| {
                (*ptr).instance.panicked(function, &message)
            }));
            r.map_or(Status::Fatal as fmi2Status, |s| s as fmi2Status)
        }
    }
}

unsafe fn slice<'a, T>(ptr: *const T, n: usize) -> &'a [T] {
    if n == 0 {
        &[]
    } else {
        std::slice::from_raw_parts(ptr, n)
    }
}

unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize) -> &'a mut [T] {
    if n == 0 {
        &mut []
    } else {
        std::slice::from_raw_parts_mut(ptr, n)
    }
}

fn null_arrays(s: &Slot<impl Model>, function: &str, n: usize, ptrs: &[bool]) -> Option<Status> {
    (n > 0 && ptrs.iter().any(|&null| null)).then(|| {
        s.instance.report(
            function,
            Err(format!("NULL array argument with {n} value references").into()),
        )
    })
}

unsafe fn c_str<'a>(p: fmi2String) -> Option<&'a str> {
    if p.is_null() {
        None
    } else {
        CStr::from_ptr(p).to_str().ok()
    }
}

// The arguments are fmi2Instantiate's seven plus the description.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<M: Model>(
    describe: fn() -> &'static Description,
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let Some(functions) = functions.as_ref().copied() else {
        return std::ptr::null_mut();
    };
    let Some(callback) = functions.logger else {
        return std::ptr::null_mut();
    };
    let name = c_str(instance_name).unwrap_or("");
    let master = MasterLogger {
        callback,
        env: functions.component_environment,
        name: to_cstring(name),
    };
    let refuse = |master: &MasterLogger, message: &str| {
        master.call(
            Status::Error,
            "logStatusError",
            &format!("fmi2Instantiate: {message}"),
        );
        std::ptr::null_mut()
    };
    let result = catch_unwind(AssertUnwindSafe(|| -> Result<fmi2Component, String> {
        let desc = describe();
        if name.is_empty() {
            return Err("instanceName must be a non-empty UTF-8 string".into());
        }
        if fmu_type != FMI2_CO_SIMULATION {
            return Err(format!(
                "{} supports Co-Simulation only (fmuType {fmu_type} requested)",
                desc.model_identifier()
            ));
        }
        let theirs = c_str(guid).unwrap_or("(NULL)");
        if theirs != desc.guid {
            return Err(format!(
                "GUID {theirs} does not match this binary's {} (modelDescription.xml and binary are from different builds)",
                desc.guid
            ));
        }
        let resources = resolve_resources(desc, c_str(resource_location))?;
        let sink: Sink =
            Box::new(move |status, category, message| master.call(status, category, message));
        let logger = Logger::new(Some(sink), logging_on != 0);
        let instance = Instance::<M>::new(desc, name, resources, logger)?;
        let tagged = Box::new(Tagged {
            magic: magic_for(INSTANCE_MAGIC, desc),
            value: Slot {
                instance,
                lent_strings: Vec::new(),
            },
        });
        Ok(Box::into_raw(tagged) as fmi2Component)
    }));
    // The master logger moved into the sink on success; build a fresh one to report failures.
    let reporter = || MasterLogger {
        callback,
        env: functions.component_environment,
        name: to_cstring(name),
    };
    match result {
        Ok(Ok(c)) => c,
        Ok(Err(message)) => refuse(&reporter(), &message),
        Err(payload) => refuse(
            &reporter(),
            &format!("internal error (panic: {})", panic_message(&*payload)),
        ),
    }
}

fn resolve_resources(
    desc: &Description,
    location: Option<&str>,
) -> Result<Option<PathBuf>, String> {
    let parsed = location.map(crate::uri::file_uri_to_path);
    match parsed {
        Some(Ok(dir)) if dir.is_dir() => Ok(Some(dir)),
        _ if !desc.info.needs_resources => Ok(None),
        None => Err("fmuResourceLocation is NULL but this FMU needs its resources".into()),
        Some(Err(e)) => Err(format!("fmuResourceLocation: {e}")),
        Some(Ok(dir)) => Err(format!(
            "fmuResourceLocation {} is not a directory",
            dir.display()
        )),
    }
}

pub unsafe fn free_instance<M: Model>(desc: &'static Description, c: fmi2Component) {
    if slot::<M>(c, desc).is_none() {
        return;
    }
    let _ = catch_unwind(|| {
        let mut tagged = Box::from_raw(c as *mut Tagged<Slot<M>>);
        tagged.magic = 0;
        drop(tagged);
    });
}

pub unsafe fn set_debug_logging<M: Model>(
    desc: &'static Description,
    c: fmi2Component,
    on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    call::<M>(desc, c, "fmi2SetDebugLogging", |s| {
        if let Some(st) = null_arrays(s, "fmi2SetDebugLogging", n, &[categories.is_null()]) {
            return st;
        }
        let names: Option<Vec<&str>> = slice(categories, n).iter().map(|&p| c_str(p)).collect();
        match names {
            Some(names) => s.instance.set_debug_logging(on != 0, &names),
            None => s.instance.report(
                "fmi2SetDebugLogging",
                Err("a category is NULL or not UTF-8".into()),
            ),
        }
    })
}

pub unsafe fn setup_experiment<M: Model>(
    desc: &'static Description,
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real,
    start: fmi2Real,
    stop_defined: fmi2Boolean,
    stop: fmi2Real,
) -> fmi2Status {
    call::<M>(desc, c, "fmi2SetupExperiment", |s| {
        s.instance
            .setup_experiment(start, (stop_defined != 0).then_some(stop))
    })
}

macro_rules! simple {
    ($($name:ident => $method:ident, $c_name:literal;)*) => {$(
        pub unsafe fn $name<M: Model>(desc: &'static Description, c: fmi2Component) -> fmi2Status {
            call::<M>(desc, c, $c_name, |s| s.instance.$method())
        }
    )*};
}

simple! {
    enter_initialization_mode => enter_initialization_mode, "fmi2EnterInitializationMode";
    exit_initialization_mode => exit_initialization_mode, "fmi2ExitInitializationMode";
    terminate => terminate, "fmi2Terminate";
    reset => reset, "fmi2Reset";
}

pub unsafe fn get_real<M: Model>(
    desc: &'static Description,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    call::<M>(desc, c, "fmi2GetReal", |s| {
        null_arrays(s, "fmi2GetReal", n, &[vr.is_null(), value.is_null()])
            .unwrap_or_else(|| s.instance.get_real(slice(vr, n), slice_mut(value, n)))
    })
}

pub unsafe fn get_integer<M: Model>(
    desc: &'static Description,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    call::<M>(desc, c, "fmi2GetInteger", |s| {
        null_arrays(s, "fmi2GetInteger", n, &[vr.is_null(), value.is_null()])
            .unwrap_or_else(|| s.instance.get_integer(slice(vr, n), slice_mut(value, n)))
    })
}

pub unsafe fn get_boolean<M: Model>(
    desc: &'static Description,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    call::<M>(desc, c, "fmi2GetBoolean", |s| {
        if let Some(st) = null_arrays(s, "fmi2GetBoolean", n, &[vr.is_null(), value.is_null()]) {
            return st;
        }
        let mut out = vec![false; n];
        let st = s.instance.get_boolean(slice(vr, n), &mut out);
        for (o, b) in slice_mut(value, n).iter_mut().zip(out) {
            *o = fmi2Boolean::from(b);
        }
        st
    })
}

pub unsafe fn get_string<M: Model>(
    desc: &'static Description,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    call::<M>(desc, c, "fmi2GetString", |s| {
        if let Some(st) = null_arrays(s, "fmi2GetString", n, &[vr.is_null(), value.is_null()]) {
            return st;
        }
        match s.instance.get_string(slice(vr, n)) {
            Ok(strings) => {
                let lent: Vec<CString> = strings.iter().map(|x| to_cstring(x)).collect();
                s.lent_strings = lent;
                for (o, cs) in slice_mut(value, n).iter_mut().zip(&s.lent_strings) {
                    *o = cs.as_ptr();
                }
                Status::Ok
            }
            Err(status) => status,
        }
    })
}

pub unsafe fn set_real<M: Model>(
    desc: &'static Description,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    call::<M>(desc, c, "fmi2SetReal", |s| {
        null_arrays(s, "fmi2SetReal", n, &[vr.is_null(), value.is_null()])
            .unwrap_or_else(|| s.instance.set_real(slice(vr, n), slice(value, n)))
    })
}

pub unsafe fn set_integer<M: Model>(
    desc: &'static Description,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    call::<M>(desc, c, "fmi2SetInteger", |s| {
        null_arrays(s, "fmi2SetInteger", n, &[vr.is_null(), value.is_null()])
            .unwrap_or_else(|| s.instance.set_integer(slice(vr, n), slice(value, n)))
    })
}

pub unsafe fn set_boolean<M: Model>(
    desc: &'static Description,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    call::<M>(desc, c, "fmi2SetBoolean", |s| {
        null_arrays(s, "fmi2SetBoolean", n, &[vr.is_null(), value.is_null()]).unwrap_or_else(|| {
            let values: Vec<bool> = slice(value, n).iter().map(|&b| b != 0).collect();
            s.instance.set_boolean(slice(vr, n), &values)
        })
    })
}

pub unsafe fn set_string<M: Model>(
    desc: &'static Description,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2String,
) -> fmi2Status {
    call::<M>(desc, c, "fmi2SetString", |s| {
        if let Some(st) = null_arrays(s, "fmi2SetString", n, &[vr.is_null(), value.is_null()]) {
            return st;
        }
        let values: Option<Vec<&str>> = slice(value, n).iter().map(|&p| c_str(p)).collect();
        match values {
            Some(values) => s.instance.set_string(slice(vr, n), &values),
            None => s
                .instance
                .report("fmi2SetString", Err("a value is NULL or not UTF-8".into())),
        }
    })
}

pub unsafe fn do_step<M: Model>(
    desc: &'static Description,
    c: fmi2Component,
    t: fmi2Real,
    h: fmi2Real,
    _no_set_fmu_state_prior: fmi2Boolean,
) -> fmi2Status {
    call::<M>(desc, c, "fmi2DoStep", |s| s.instance.do_step(t, h))
}

/// An FMU state as fmi2GetFMUstate hands it out. A master asks for a state's size and then
/// for its bytes: the blob the first call made waits here for the second, which would
/// otherwise serialize the same snapshot again.
struct Stored<M> {
    snap: Snapshot<M>,
    blob: Option<Vec<u8>>,
}

impl<M: Model> Stored<M> {
    fn new(snap: Snapshot<M>) -> Self {
        Stored { snap, blob: None }
    }

    /// The blob, made by this call or kept from the size call before it.
    fn blob(&mut self, instance: &mut Instance<M>, function: &str) -> Result<&[u8], Status> {
        let blob = match self.blob.take() {
            Some(blob) => blob,
            None => instance.serialize(function, &self.snap)?,
        };
        Ok(self.blob.insert(blob))
    }
}

unsafe fn stored<'a, M: Model>(
    desc: &Description,
    state: fmi2FMUstate,
) -> Option<&'a mut Stored<M>> {
    let tagged = (state as *mut Tagged<Stored<M>>).as_mut()?;
    (tagged.magic == magic_for(STATE_MAGIC, desc)).then_some(&mut tagged.value)
}

/// Put `snap` into the state `*out` points at, overwriting it if it is one (the standard lets a
/// master pass a state to overwrite in place), or a new one.
unsafe fn store<M: Model>(desc: &Description, out: &mut fmi2FMUstate, snap: Snapshot<M>) {
    match stored::<M>(desc, *out) {
        Some(existing) => *existing = Stored::new(snap),
        None => {
            *out = Box::into_raw(Box::new(Tagged {
                magic: magic_for(STATE_MAGIC, desc),
                value: Stored::new(snap),
            })) as fmi2FMUstate
        }
    }
}

pub unsafe fn get_fmu_state<M: Model>(
    desc: &'static Description,
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    call::<M>(desc, c, "fmi2GetFMUstate", |s| {
        let Some(out) = state.as_mut() else {
            return s
                .instance
                .report("fmi2GetFMUstate", Err("FMUstate pointer is NULL".into()));
        };
        match s.instance.get_fmu_state() {
            Ok(snap) => {
                store(desc, out, snap);
                Status::Ok
            }
            Err(status) => status,
        }
    })
}

pub unsafe fn set_fmu_state<M: Model>(
    desc: &'static Description,
    c: fmi2Component,
    state: fmi2FMUstate,
) -> fmi2Status {
    call::<M>(desc, c, "fmi2SetFMUstate", |s| {
        match stored::<M>(desc, state) {
            Some(st) => s.instance.set_fmu_state(&st.snap),
            None => s.instance.report(
                "fmi2SetFMUstate",
                Err("FMUstate is NULL or not a state of this FMU".into()),
            ),
        }
    })
}

pub unsafe fn free_fmu_state<M: Model>(
    desc: &'static Description,
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    call::<M>(desc, c, "fmi2FreeFMUstate", |s| {
        let Some(slot) = state.as_mut() else {
            return s
                .instance
                .report("fmi2FreeFMUstate", Err("FMUstate pointer is NULL".into()));
        };
        if slot.is_null() {
            return Status::Ok;
        }
        if stored::<M>(desc, *slot).is_none() {
            return s.instance.report(
                "fmi2FreeFMUstate",
                Err("FMUstate is not a state of this FMU".into()),
            );
        }
        let mut tagged = Box::from_raw(*slot as *mut Tagged<Stored<M>>);
        tagged.magic = 0;
        drop(tagged);
        *slot = std::ptr::null_mut();
        Status::Ok
    })
}

pub unsafe fn serialized_fmu_state_size<M: Model>(
    desc: &'static Description,
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    call::<M>(desc, c, "fmi2SerializedFMUstateSize", |s| {
        let (Some(st), Some(size)) = (stored::<M>(desc, state), size.as_mut()) else {
            return s.instance.report(
                "fmi2SerializedFMUstateSize",
                Err("FMUstate is not a state of this FMU, or size is NULL".into()),
            );
        };
        match st.blob(&mut s.instance, "fmi2SerializedFMUstateSize") {
            Ok(blob) => {
                *size = blob.len();
                Status::Ok
            }
            Err(status) => status,
        }
    })
}

pub unsafe fn serialize_fmu_state<M: Model>(
    desc: &'static Description,
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    call::<M>(desc, c, "fmi2SerializeFMUstate", |s| {
        let Some(st) = stored::<M>(desc, state) else {
            return s.instance.report(
                "fmi2SerializeFMUstate",
                Err("FMUstate is not a state of this FMU".into()),
            );
        };
        if bytes.is_null() {
            return s.instance.report(
                "fmi2SerializeFMUstate",
                Err("serializedState is NULL".into()),
            );
        }
        let status = match st.blob(&mut s.instance, "fmi2SerializeFMUstate") {
            Ok(blob) if blob.len() <= size => {
                std::ptr::copy_nonoverlapping(blob.as_ptr(), bytes as *mut u8, blob.len());
                Status::Ok
            }
            Ok(blob) => s.instance.report(
                "fmi2SerializeFMUstate",
                Err(format!(
                    "buffer of {size} bytes is smaller than the state ({} bytes, from fmi2SerializedFMUstateSize)",
                    blob.len()
                )
                .into()),
            ),
            Err(status) => status,
        };
        // The master has the bytes now (or was told its buffer is short, and asks the size
        // again): the state need not hold them twice.
        st.blob = None;
        status
    })
}

pub unsafe fn deserialize_fmu_state<M: Model>(
    desc: &'static Description,
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    call::<M>(desc, c, "fmi2DeSerializeFMUstate", |s| {
        let Some(out) = state.as_mut() else {
            return s.instance.report(
                "fmi2DeSerializeFMUstate",
                Err("FMUstate pointer is NULL".into()),
            );
        };
        if bytes.is_null() && size > 0 {
            return s.instance.report(
                "fmi2DeSerializeFMUstate",
                Err("serializedState is NULL".into()),
            );
        }
        match s.instance.deserialize(slice(bytes as *const u8, size)) {
            Ok(snap) => {
                store(desc, out, snap);
                Status::Ok
            }
            Err(status) => status,
        }
    })
}

pub unsafe fn unsupported<M: Model>(
    desc: &'static Description,
    c: fmi2Component,
    function: &'static str,
    why: &'static str,
) -> fmi2Status {
    call::<M>(desc, c, function, |s| s.instance.unsupported(function, why))
}

pub unsafe fn get_real_status<M: Model>(
    desc: &'static Description,
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    call::<M>(desc, c, "fmi2GetRealStatus", |s| {
        if kind != FMI2_LAST_SUCCESSFUL_TIME {
            return s.instance.unsupported(
                "fmi2GetRealStatus",
                "only fmi2LastSuccessfulTime is a Real status",
            );
        }
        let Some(out) = value.as_mut() else {
            return s
                .instance
                .report("fmi2GetRealStatus", Err("value is NULL".into()));
        };
        let st = s.instance.status_check("fmi2GetRealStatus");
        if st == Status::Ok {
            *out = s.instance.last_successful_time();
        }
        st
    })
}

pub unsafe fn get_boolean_status<M: Model>(
    desc: &'static Description,
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    call::<M>(desc, c, "fmi2GetBooleanStatus", |s| {
        if kind != FMI2_TERMINATED {
            return s.instance.unsupported(
                "fmi2GetBooleanStatus",
                "only fmi2Terminated is a Boolean status",
            );
        }
        let Some(out) = value.as_mut() else {
            return s
                .instance
                .report("fmi2GetBooleanStatus", Err("value is NULL".into()));
        };
        let st = s.instance.status_check("fmi2GetBooleanStatus");
        if st == Status::Ok {
            // The model never asks the master to end the simulation.
            *out = 0;
        }
        st
    })
}

/// Every function of the FMI 2.0 Co-Simulation C API, by the name a master looks up;
/// [`export_fmi2!`](crate::export_fmi2) exports them all.
pub const FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// Exports the FMI 2.0 Co-Simulation C ABI for one [`Model`](crate::Model) type, under the
/// standard's plain function names. Use it once, in a `cdylib` crate.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        mod __fmi2_export {
            use super::*;
            use ::std::ffi::c_char;
            use $crate::abi::*;

            type M = $model;

            fn describe() -> &'static $crate::Description {
                static D: ::std::sync::OnceLock<$crate::Description> = ::std::sync::OnceLock::new();
                D.get_or_init(|| {
                    $crate::Description::new(<M as $crate::Model>::info())
                        .unwrap_or_else(|e| panic!("invalid model description: {e}"))
                })
            }

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                TYPES_PLATFORM.as_ptr()
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                VERSION.as_ptr()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: fmi2String,
                kind: fmi2Type,
                guid: fmi2String,
                resources: fmi2String,
                functions: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                logging_on: fmi2Boolean,
            ) -> fmi2Component {
                instantiate::<M>(
                    describe, name, kind, guid, resources, functions, visible, logging_on,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                free_instance::<M>(describe(), c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                on: fmi2Boolean,
                n: usize,
                categories: *const fmi2String,
            ) -> fmi2Status {
                set_debug_logging::<M>(describe(), c, on, n, categories)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                tolerance_defined: fmi2Boolean,
                tolerance: fmi2Real,
                start: fmi2Real,
                stop_defined: fmi2Boolean,
                stop: fmi2Real,
            ) -> fmi2Status {
                setup_experiment::<M>(
                    describe(),
                    c,
                    tolerance_defined,
                    tolerance,
                    start,
                    stop_defined,
                    stop,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                enter_initialization_mode::<M>(describe(), c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                exit_initialization_mode::<M>(describe(), c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                terminate::<M>(describe(), c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                reset::<M>(describe(), c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                get_real::<M>(describe(), c, vr, n, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *mut fmi2Integer,
            ) -> fmi2Status {
                get_integer::<M>(describe(), c, vr, n, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *mut fmi2Boolean,
            ) -> fmi2Status {
                get_boolean::<M>(describe(), c, vr, n, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *mut fmi2String,
            ) -> fmi2Status {
                get_string::<M>(describe(), c, vr, n, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *const fmi2Real,
            ) -> fmi2Status {
                set_real::<M>(describe(), c, vr, n, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *const fmi2Integer,
            ) -> fmi2Status {
                set_integer::<M>(describe(), c, vr, n, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *const fmi2Boolean,
            ) -> fmi2Status {
                set_boolean::<M>(describe(), c, vr, n, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *const fmi2String,
            ) -> fmi2Status {
                set_string::<M>(describe(), c, vr, n, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: fmi2Component,
                state: *mut fmi2FMUstate,
            ) -> fmi2Status {
                get_fmu_state::<M>(describe(), c, state)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(
                c: fmi2Component,
                state: fmi2FMUstate,
            ) -> fmi2Status {
                set_fmu_state::<M>(describe(), c, state)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: fmi2Component,
                state: *mut fmi2FMUstate,
            ) -> fmi2Status {
                free_fmu_state::<M>(describe(), c, state)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                state: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2Status {
                serialized_fmu_state_size::<M>(describe(), c, state, size)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                state: fmi2FMUstate,
                bytes: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status {
                serialize_fmu_state::<M>(describe(), c, state, bytes, size)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                bytes: *const fmi2Byte,
                size: usize,
                state: *mut fmi2FMUstate,
            ) -> fmi2Status {
                deserialize_fmu_state::<M>(describe(), c, bytes, size, state)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                _unknown: *const fmi2ValueReference,
                _n_unknown: usize,
                _known: *const fmi2ValueReference,
                _n_known: usize,
                _dv_known: *const fmi2Real,
                _dv_unknown: *mut fmi2Real,
            ) -> fmi2Status {
                unsupported::<M>(
                    describe(),
                    c,
                    "fmi2GetDirectionalDerivative",
                    "providesDirectionalDerivative is false",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _order: *const fmi2Integer,
                _value: *const fmi2Real,
            ) -> fmi2Status {
                unsupported::<M>(
                    describe(),
                    c,
                    "fmi2SetRealInputDerivatives",
                    "canInterpolateInputs is false",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _order: *const fmi2Integer,
                _value: *mut fmi2Real,
            ) -> fmi2Status {
                unsupported::<M>(
                    describe(),
                    c,
                    "fmi2GetRealOutputDerivatives",
                    "maxOutputDerivativeOrder is 0",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                t: fmi2Real,
                h: fmi2Real,
                no_prior: fmi2Boolean,
            ) -> fmi2Status {
                do_step::<M>(describe(), c, t, h, no_prior)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                unsupported::<M>(
                    describe(),
                    c,
                    "fmi2CancelStep",
                    "steps are synchronous (canRunAsynchronuously is false)",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                value: *mut fmi2Status,
            ) -> fmi2Status {
                let _ = (kind, value);
                unsupported::<M>(
                    describe(),
                    c,
                    "fmi2GetStatus",
                    "fmi2DoStep never returns fmi2Pending, so there is no pending status",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                get_real_status::<M>(describe(), c, kind, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                _kind: fmi2StatusKind,
                _value: *mut fmi2Integer,
            ) -> fmi2Status {
                unsupported::<M>(
                    describe(),
                    c,
                    "fmi2GetIntegerStatus",
                    "there is no Integer status",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                value: *mut fmi2Boolean,
            ) -> fmi2Status {
                get_boolean_status::<M>(describe(), c, kind, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                _kind: fmi2StatusKind,
                _value: *mut fmi2String,
            ) -> fmi2Status {
                unsupported::<M>(
                    describe(),
                    c,
                    "fmi2GetStringStatus",
                    "fmi2DoStep never returns fmi2Pending, so there is no pending status",
                )
            }
        }
    };
}
