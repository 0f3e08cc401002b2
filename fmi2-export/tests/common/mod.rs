//! A minimal C-style master over the layer's ABI functions, shared by the integration tests.
#![allow(dead_code)]

use fmi2_export::abi::*;
use fmi2_export::trivial::Trivial;
use fmi2_export::{Context, Description, Model, ModelInfo, StepError, Values};
use serde::{Deserialize, Serialize};
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::ptr::null;
use std::sync::{Arc, Mutex, OnceLock};

pub const OK: c_int = 0;
pub const DISCARD: c_int = 2;
pub const ERROR: c_int = 3;

pub fn describe() -> &'static Description {
    static D: OnceLock<Description> = OnceLock::new();
    D.get_or_init(|| Description::new(Trivial::info()).unwrap())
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
    static D: OnceLock<Description> = OnceLock::new();
    D.get_or_init(|| Description::new(NeedsResources::info()).unwrap())
}

pub type Log = Mutex<Vec<String>>;

// A master's logger is C-variadic; Rust cannot define one, but with one pointer argument after
// the format this signature is call-compatible on the 64-bit System V and AAPCS ABIs.
extern "C" fn record(
    env: *mut c_void,
    _name: *const c_char,
    status: c_int,
    category: *const c_char,
    format: *const c_char,
    message: *const c_char,
) {
    let log = unsafe { &*(env as *const Log) };
    let (format, category, message) = unsafe {
        (
            CStr::from_ptr(format).to_str().unwrap(),
            CStr::from_ptr(category).to_string_lossy(),
            CStr::from_ptr(message).to_string_lossy(),
        )
    };
    assert_eq!(format, "%s", "the message must never be the format");
    log.lock()
        .unwrap()
        .push(format!("{status} {category}: {message}"));
}

pub fn callbacks(log: &Arc<Log>) -> fmi2CallbackFunctions {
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
    let f: Fixed = record;
    fmi2CallbackFunctions {
        logger: Some(unsafe { std::mem::transmute::<Fixed, Variadic>(f) }),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: Arc::as_ptr(log) as *mut c_void,
    }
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

impl Fmu<Trivial> {
    pub fn new() -> Self {
        let log = Arc::new(Log::default());
        let functions = Box::new(callbacks(&log));
        let (name, guid) = (cstr("inst"), cstr(&describe().guid));
        let c = unsafe {
            instantiate::<Trivial>(
                describe,
                name.as_ptr(),
                1,
                guid.as_ptr(),
                null(),
                &*functions,
                0,
                0,
            )
        };
        assert!(!c.is_null());
        Fmu {
            c,
            log,
            desc: describe(),
            _functions: functions,
            _m: std::marker::PhantomData,
        }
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
    pub fn setup(&self, stop: Option<f64>) -> c_int {
        unsafe {
            setup_experiment::<M>(
                self.desc,
                self.c,
                0,
                0.0,
                0.0,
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
    pub fn get(&self, vr: u32) -> f64 {
        let mut x = f64::NAN;
        assert_eq!(
            unsafe { get_real::<M>(self.desc, self.c, &vr, 1, &mut x) },
            OK
        );
        x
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
