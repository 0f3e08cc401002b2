//! Test helpers for models on [`fmi2_export`], shared by the layer's tests, the FMU crates' and
//! the fuzz targets: a minimal C-style master over the ABI functions ([`Fmu`]), and instances on
//! the safe API with a captured log ([`instance`]).
//!
//! A crate of its own, not a feature of the layer, so that building the tests does not build the
//! layer (and every FMU above it) a second time with other features.

use fmi2_export::abi::*;
use fmi2_export::trivial::Trivial;
use fmi2_export::{
    Context, Description, Instance, Logger, Model, ModelInfo, Sink, StepError, Values,
};
use serde::{Deserialize, Serialize};
use std::any::TypeId;
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::ptr::null;
use std::sync::{Arc, Mutex};

pub const OK: c_int = 0;
pub const DISCARD: c_int = 2;
pub const ERROR: c_int = 3;

/// The checked description of `M`, made once per model type and kept for the process (the ABI
/// functions take it as `&'static`, as the exported ones do).
pub fn description<M: Model>() -> &'static Description {
    static ALL: Mutex<Vec<(TypeId, &'static Description)>> = Mutex::new(Vec::new());
    let mut all = ALL.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, d)) = all.iter().find(|(t, _)| *t == TypeId::of::<M>()) {
        return d;
    }
    let d: &'static Description = Box::leak(Box::new(
        Description::new(M::info()).unwrap_or_else(|e| panic!("invalid description: {e}")),
    ));
    all.push((TypeId::of::<M>(), d));
    d
}

/// The value reference of the variable `name` of `M`.
pub fn vr<M: Model>(name: &str) -> u32 {
    description::<M>()
        .variable_by_name(name)
        .unwrap_or_else(|| panic!("{} has no variable {name:?}", M::info().model_identifier))
        .vr
}

pub fn describe() -> &'static Description {
    description::<Trivial>()
}

/// Trivial again, under another identifier and needing resources.
#[derive(Clone, Default, Serialize, Deserialize)]
pub struct NeedsResources(Trivial);

impl Model for NeedsResources {
    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "NeedsResources",
            needs_resources: true,
            ..Trivial::info()
        }
    }
    fn instantiate(ctx: &Context) -> Result<Self, String> {
        Trivial::instantiate(ctx).map(NeedsResources)
    }
    fn initialize(&mut self, io: &mut Values, ctx: &Context) -> Result<(), String> {
        self.0.initialize(io, ctx)
    }
    fn do_step(&mut self, t: f64, h: f64, io: &mut Values, ctx: &Context) -> Result<(), StepError> {
        self.0.do_step(t, h, io, ctx)
    }
}

pub fn describe_needs_resources() -> &'static Description {
    description::<NeedsResources>()
}

/// Where a master's logger puts what an FMU logs: the tests keep lines of text, the fuzz
/// targets (status, category, message) to check each refusal against its status.
pub trait LogSink: Sync {
    fn record(&self, status: c_int, category: &str, message: &str);
}

/// The tests' log: one `"{status} {category}: {message}"` line per message.
pub type Log = Mutex<Vec<String>>;

impl LogSink for Log {
    fn record(&self, status: c_int, category: &str, message: &str) {
        self.lock()
            .unwrap()
            .push(format!("{status} {category}: {message}"));
    }
}

// A master's logger is C-variadic; Rust cannot define one, but with one pointer argument after
// the format this signature is call-compatible on the 64-bit System V and AAPCS ABIs.
extern "C" fn record<L: LogSink>(
    env: *mut c_void,
    _name: *const c_char,
    status: c_int,
    category: *const c_char,
    format: *const c_char,
    message: *const c_char,
) {
    let sink = unsafe { &*(env as *const L) };
    let text = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_string_lossy();
    assert_eq!(text(format), "%s", "the message must never be the format");
    sink.record(status, &text(category), &text(message));
}

/// Callbacks whose logger records into `sink`, which must outlive every instance given them.
pub fn logging_callbacks<L: LogSink>(sink: *const L) -> fmi2CallbackFunctions {
    type Variadic =
        unsafe extern "C" fn(*mut c_void, fmi2String, c_int, fmi2String, fmi2String, ...);
    type Fixed = extern "C" fn(
        *mut c_void,
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const c_char,
    );
    let f: Fixed = record::<L>;
    fmi2CallbackFunctions {
        logger: Some(unsafe { std::mem::transmute::<Fixed, Variadic>(f) }),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: sink as *mut c_void,
    }
}

/// Callbacks that log into `log`.
pub fn callbacks(log: &Arc<Log>) -> fmi2CallbackFunctions {
    logging_callbacks(Arc::as_ptr(log))
}

pub struct Fmu<M: Model = Trivial> {
    pub c: fmi2Component,
    pub log: Arc<Log>,
    pub desc: &'static Description,
    _functions: Box<fmi2CallbackFunctions>,
    _m: std::marker::PhantomData<M>,
}

pub fn cstr(s: &str) -> CString {
    CString::new(s).unwrap()
}

pub fn try_instantiate<M: Model>(
    describe: fn() -> &'static Description,
    name: &str,
    kind: c_int,
    guid: &str,
    resources: Option<&str>,
) -> (fmi2Component, Arc<Log>) {
    let log = Arc::new(Log::default());
    let functions = callbacks(&log);
    let (name, guid) = (cstr(name), cstr(guid));
    let res = resources.map(cstr);
    let c = unsafe {
        instantiate::<M>(
            describe,
            name.as_ptr(),
            kind,
            guid.as_ptr(),
            res.as_ref().map_or(null(), |r| r.as_ptr()),
            &functions,
            0,
            0,
        )
    };
    (c, log)
}

impl Default for Fmu<Trivial> {
    fn default() -> Self {
        Fmu::new()
    }
}

impl Fmu<Trivial> {
    pub fn new() -> Self {
        Fmu::instantiate(None).expect("Trivial instantiates")
    }

    /// Instantiated, experiment set up from 0 without stop time, initialized.
    pub fn running() -> Self {
        let f = Fmu::new();
        assert_eq!(f.setup(None), OK);
        assert_eq!(f.enter(), OK);
        assert_eq!(f.exit(), OK);
        f
    }
}

impl<M: Model> Fmu<M> {
    /// An instance of `M` named `inst` with its own GUID and `resources` (a URI) as the
    /// fmuResourceLocation, or None when fmi2Instantiate refuses.
    pub fn instantiate(resources: Option<&str>) -> Option<Self> {
        let log = Arc::new(Log::default());
        let functions = Box::new(callbacks(&log));
        let desc = description::<M>();
        let (name, guid) = (cstr("inst"), cstr(&desc.guid));
        let res = resources.map(cstr);
        let c = unsafe {
            instantiate::<M>(
                description::<M>,
                name.as_ptr(),
                1,
                guid.as_ptr(),
                res.as_ref().map_or(null(), |r| r.as_ptr()),
                &*functions,
                0,
                0,
            )
        };
        (!c.is_null()).then(|| Fmu {
            c,
            log,
            desc,
            _functions: functions,
            _m: std::marker::PhantomData,
        })
    }
}

impl<M: Model> Fmu<M> {
    pub fn setup(&self, stop: Option<f64>) -> c_int {
        self.setup_from(0.0, stop)
    }
    pub fn setup_from(&self, start: f64, stop: Option<f64>) -> c_int {
        unsafe {
            setup_experiment::<M>(
                self.desc,
                self.c,
                0,
                0.0,
                start,
                stop.is_some() as c_int,
                stop.unwrap_or(0.0),
            )
        }
    }
    pub fn enter(&self) -> c_int {
        unsafe { enter_initialization_mode::<M>(self.desc, self.c) }
    }
    pub fn exit(&self) -> c_int {
        unsafe { exit_initialization_mode::<M>(self.desc, self.c) }
    }
    pub fn set_reals(&self, vrs: &[u32], xs: &[f64]) -> c_int {
        unsafe { set_real::<M>(self.desc, self.c, vrs.as_ptr(), vrs.len(), xs.as_ptr()) }
    }
    pub fn set(&self, vr: u32, x: f64) -> c_int {
        self.set_reals(&[vr], &[x])
    }
    pub fn set_int(&self, vr: u32, x: i32) -> c_int {
        unsafe { set_integer::<M>(self.desc, self.c, &vr, 1, &x) }
    }
    pub fn set_bool(&self, vr: u32, x: bool) -> c_int {
        let x = fmi2Boolean::from(x);
        unsafe { set_boolean::<M>(self.desc, self.c, &vr, 1, &x) }
    }
    /// fmi2SetString of one value, as the master passes it (NULL or any bytes).
    pub fn set_str(&self, vr: u32, x: *const c_char) -> c_int {
        unsafe { set_string::<M>(self.desc, self.c, &vr, 1, &x) }
    }
    pub fn get(&self, vr: u32) -> f64 {
        let mut x = f64::NAN;
        assert_eq!(
            unsafe { get_real::<M>(self.desc, self.c, &vr, 1, &mut x) },
            OK
        );
        x
    }
    pub fn get_int(&self, vr: u32) -> i32 {
        let mut x = i32::MIN;
        assert_eq!(
            unsafe { get_integer::<M>(self.desc, self.c, &vr, 1, &mut x) },
            OK
        );
        x
    }
    pub fn get_bool(&self, vr: u32) -> bool {
        let mut x: fmi2Boolean = -1;
        assert_eq!(
            unsafe { get_boolean::<M>(self.desc, self.c, &vr, 1, &mut x) },
            OK
        );
        x != 0
    }
    pub fn get_status(&self, vr: u32) -> c_int {
        let mut x = 0.0;
        unsafe { get_real::<M>(self.desc, self.c, &vr, 1, &mut x) }
    }
    pub fn step(&self, t: f64, h: f64) -> c_int {
        unsafe { do_step::<M>(self.desc, self.c, t, h, 0) }
    }
    pub fn last_log(&self) -> String {
        self.log.lock().unwrap().last().cloned().unwrap_or_default()
    }
    pub fn logged(&self, needle: &str) -> bool {
        self.log.lock().unwrap().iter().any(|l| l.contains(needle))
    }
}

impl<M: Model> Drop for Fmu<M> {
    fn drop(&mut self) {
        unsafe { free_instance::<M>(self.desc, self.c) };
    }
}

/// An instance of `M` on the safe API, experiment set up from 0 and in initialization mode, with
/// `resources` as its resources directory, and its log.
pub fn instance<M: Model>(resources: Option<PathBuf>) -> (Instance<M>, Arc<Log>) {
    let log = Arc::new(Log::default());
    let lines = log.clone();
    let sink: Sink = Box::new(move |_, _, m| lines.lock().unwrap().push(m.to_owned()));
    let mut inst = Instance::new(
        description::<M>(),
        "inst",
        resources,
        Logger::new(Some(sink), false),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(inst.setup_experiment(0.0, None), fmi2_export::Status::Ok);
    assert_eq!(inst.enter_initialization_mode(), fmi2_export::Status::Ok);
    (inst, log)
}

/// The last line of a captured log.
pub fn last(log: &Log) -> String {
    log.lock().unwrap().last().cloned().unwrap_or_default()
}

/// Reads every `*.blob` in `dir`, the fuzz seeds of a `*_state` target (a mode byte 0, then a
/// whole serialized state), as fmi2DeSerializeFMUstate does, and returns how many there were;
/// panics naming the first one `M` refuses (stale after a change of its variables or of its
/// state's format), with the log line and the command that writes them again.
pub fn read_state_seeds<M: Model>(dir: &Path, resources: Option<PathBuf>) -> usize {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()))
        .map(|entry| entry.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "blob"))
        .collect();
    files.sort();
    for file in &files {
        let bytes = std::fs::read(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let Some((0, blob)) = bytes.split_first() else {
            panic!("{} is not a whole-state seed (mode byte 0)", file.display());
        };
        let (mut inst, log) = instance::<M>(resources.clone());
        if inst.deserialize(blob).is_err() {
            panic!(
                "{} no longer reads back ({}); run \
                 `cargo run --manifest-path fuzz/Cargo.toml --example seeds`",
                file.display(),
                last(&log)
            );
        }
    }
    files.len()
}
