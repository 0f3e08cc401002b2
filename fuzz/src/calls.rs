//! A byte string decoded into a sequence of FMI 2.0 calls against one FMU, checked against the
//! standard's Co-Simulation state machine as a master sees it:
//!
//! - nothing crashes, hangs or leaks (libFuzzer, its timeout, LeakSanitizer);
//! - every status but fmi2OK comes with a log line of that status;
//! - a call the state machine does not allow in the current state is refused (fmi2Error);
//! - after a refused call the instance either still works in the state it was in, or is in
//!   the Error state; which one is asked with fmi2GetFMUstate, which the layer refuses only in
//!   the Error state, and every later call is then checked against that state;
//! - fmi2Discard comes only from fmi2DoStep, and leaves the instance in StepFailed.
//!
//! The states the calls are allowed in are those of FMI 2.0.4, section 4.2.4 (the table of
//! the Co-Simulation state machine), as the Modelica Association's Reference FMUs check them;
//! fmi2GetFMUstate is not allowed in the Error state (the standard's "fmi2GetFMUstate was
//! called before in non-erroneous state").

use crate::bytes::Bytes;
use crate::master::{check_logged, describe, Master, DISCARD, ERROR, OK, WARNING};
use crate::state::{deserialize_unchecked, try_serialize};
use fmi2_export::abi::*;
use fmi2_export::{Description, Model, Start, VarType, Variable};
use std::ffi::{c_int, CString};
use std::ptr::{null, null_mut};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum S {
    Instantiated,
    Init,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}

use S::*;

const ANY: &[S] = &[
    Instantiated,
    Init,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
];
const SET: &[S] = &[Instantiated, Init, StepComplete];
const GET: &[S] = &[Init, StepComplete, StepFailed, Terminated, Error];
const STATUS: &[S] = &[StepComplete, StepFailed, Terminated];
const NOT_ERROR: &[S] = &[Instantiated, Init, StepComplete, StepFailed, Terminated];

/// Calls per input at most: enough for every path, short enough for many executions.
const MAX_CALLS: usize = 64;
/// FMU states and serialized blobs a sequence keeps at once.
const SLOTS: usize = 3;

/// What the master knows of the instance: the state machine's state, the time the next
/// step starts at, and whether a step was discarded since it was last (re)instantiated: a
/// diverged step's NaN stays in the state until fmi2Reset, through fmi2Terminate too, and no
/// blob carries it.
#[derive(Clone, Copy)]
struct Shadow {
    state: S,
    time: f64,
    discarded: bool,
}

struct Run<'a, M: Model> {
    master: &'a Master,
    desc: &'static Description,
    c: fmi2Component,
    now: Shadow,
    states: [(fmi2FMUstate, Shadow); SLOTS],
    blobs: Vec<(Vec<u8>, Shadow)>,
    _m: std::marker::PhantomData<M>,
}

/// String values worth trying: empty (the default), the shipped model, files that are no
/// model, a directory, a path that does not exist.
fn string_values() -> Vec<CString> {
    let resources = crate::master::resource_uri();
    let dir = resources.to_str().unwrap().trim_start_matches("file://");
    [
        String::new(),
        format!("{dir}/identified_model.json"),
        format!("{dir}/../Cargo.toml"),
        dir.to_owned(),
        "/nonexistent/model.json".to_owned(),
    ]
    .into_iter()
    .map(|s| CString::new(s).unwrap())
    .collect()
}

/// With FWMAV_FUZZ_TRACE set, each call and its arguments on stderr, to read a find by.
fn trace(line: impl FnOnce() -> String) {
    if std::env::var_os("FWMAV_FUZZ_TRACE").is_some() {
        eprintln!("{}", line());
    }
}

/// A new instance, or one after fmi2Reset.
fn fresh() -> Shadow {
    Shadow {
        state: Instantiated,
        time: 0.0,
        discarded: false,
    }
}

pub fn run<M: Model>(data: &[u8]) {
    let master = Master::default();
    let mut b = Bytes::new(data);
    let logging_on = b.one_in(2);
    let c = master.instantiate::<M>(logging_on);
    assert!(!c.is_null(), "instantiation: {:?}", master.log.take());
    master.log.take();
    let fresh = fresh();
    let mut r = Run::<M> {
        master: &master,
        desc: describe::<M>(),
        c,
        now: fresh,
        states: [(null_mut(), fresh); SLOTS],
        blobs: Vec::new(),
        _m: std::marker::PhantomData,
    };
    let strings = string_values();
    for _ in 0..MAX_CALLS {
        if b.is_empty() {
            break;
        }
        r.call(&mut b, &strings);
    }
    r.finish();
}

impl<M: Model> Run<'_, M> {
    /// Check a call's status against the state machine and move the shadow state on.
    /// `to` is where a successful call leads.
    fn expect(&mut self, function: &str, allowed: &[S], st: c_int, to: Option<Shadow>) {
        trace(|| format!("{function} in {:?} -> {st}", self.now.state));
        check_logged(&self.master.log, function, st);
        let before = self.now.state;
        if !allowed.contains(&before) {
            assert_eq!(st, ERROR, "{function} in state {before:?} must be refused");
            return;
        }
        match st {
            OK | WARNING => {
                if let Some(to) = to {
                    self.now = to;
                }
            }
            DISCARD => {
                assert_eq!(function, "fmi2DoStep", "only fmi2DoStep may discard");
                self.now.state = StepFailed;
                self.now.discarded = true;
            }
            ERROR => {
                if before != Error && self.in_error_state() {
                    self.now.state = Error;
                }
            }
            _ => panic!("{function} returned {st} in state {before:?}"),
        }
    }

    /// Ask the instance whether it is in the Error state: fmi2GetFMUstate works in every
    /// other state.
    fn in_error_state(&mut self) -> bool {
        let mut probe: fmi2FMUstate = null_mut();
        let st = unsafe { get_fmu_state::<M>(self.desc, self.c, &mut probe) };
        check_logged(&self.master.log, "fmi2GetFMUstate", st);
        if st == OK {
            let st = unsafe { free_fmu_state::<M>(self.desc, self.c, &mut probe) };
            check_logged(&self.master.log, "fmi2FreeFMUstate", st);
            assert_eq!(st, OK);
            false
        } else {
            assert_eq!(st, ERROR);
            true
        }
    }

    fn at(&self, state: S) -> Option<Shadow> {
        Some(Shadow { state, ..self.now })
    }

    fn vrs(&self, b: &mut Bytes, t: VarType) -> Vec<u32> {
        let known: Vec<&Variable> = self
            .desc
            .info
            .variables
            .iter()
            .filter(|v| v.var_type == t)
            .collect();
        (0..b.choose(4))
            .map(|_| {
                if known.is_empty() || b.one_in(8) {
                    b.u32() % 2048
                } else {
                    known[b.choose(known.len()).min(known.len() - 1)].vr
                }
            })
            .collect()
    }

    /// A variable's start, bounds, zero, or any bit pattern.
    fn real(&self, b: &mut Bytes, vr: u32) -> f64 {
        let v = self.desc.variable(VarType::Real, vr);
        let start = match v.and_then(|v| v.start.as_ref()) {
            Some(Start::Real(x)) => *x,
            _ => 0.0,
        };
        match b.choose(6) {
            0 => start,
            1 => v.and_then(|v| v.min).unwrap_or(-1.0),
            2 => v.and_then(|v| v.max).unwrap_or(1.0),
            3 => start * (1.0 + f64::from(b.u8() as i8) / 64.0),
            4 => f64::from(b.u8() as i8),
            _ => b.f64(),
        }
    }

    fn integer(&self, b: &mut Bytes, vr: u32) -> i32 {
        let v = self.desc.variable(VarType::Integer, vr);
        match b.choose(4) {
            0 => match v.and_then(|v| v.start.as_ref()) {
                Some(Start::Integer(x)) => *x,
                _ => 0,
            },
            1 => i32::from(b.u8() % 10) - 2,
            // One past the largest allowed value: the declared max, or an Enumeration's last
            // item (which has no max).
            2 => {
                v.map_or(0, |v| {
                    let last = v.enumeration.as_ref().and_then(|e| e.items.last());
                    last.map_or(v.max.unwrap_or(0.0) as i32, |i| i.value)
                }) + 1
            }
            _ => b.u32() as i32,
        }
    }

    /// A null array now and then: the FMU must refuse it when it holds values.
    fn ptr<T>(b: &mut Bytes, v: &[T]) -> *const T {
        if b.one_in(16) {
            null()
        } else {
            v.as_ptr()
        }
    }

    fn call(&mut self, b: &mut Bytes, strings: &[CString]) {
        let (desc, c) = (self.desc, self.c);
        let h0 = desc.info.default_step_size;
        match b.choose(22) {
            0 => {
                let start = match b.choose(3) {
                    0 => 0.0,
                    1 => f64::from(b.u8()),
                    _ => b.f64(),
                };
                let stop = match b.choose(3) {
                    0 => None,
                    1 => Some(start + h0 * f64::from(b.u8())),
                    _ => Some(b.f64()),
                };
                trace(|| format!("setup_experiment start = {start:e}, stop = {stop:?}"));
                let st = unsafe {
                    setup_experiment::<M>(
                        desc,
                        c,
                        0,
                        0.0,
                        start,
                        c_int::from(stop.is_some()),
                        stop.unwrap_or(0.0),
                    )
                };
                let to = Some(Shadow {
                    state: Instantiated,
                    time: start,
                    ..self.now
                });
                self.expect("fmi2SetupExperiment", &[Instantiated], st, to);
            }
            1 => {
                let st = unsafe { enter_initialization_mode::<M>(desc, c) };
                let to = self.at(Init);
                self.expect("fmi2EnterInitializationMode", &[Instantiated], st, to);
            }
            2 => {
                let st = unsafe { exit_initialization_mode::<M>(desc, c) };
                let to = self.at(StepComplete);
                self.expect("fmi2ExitInitializationMode", &[Init], st, to);
            }
            3 => {
                let t = match b.choose(4) {
                    0 => b.f64(),
                    1 => self.now.time + f64::from(b.u8() as i8) * 1e-12,
                    _ => self.now.time,
                };
                // Steps of up to two default steps, or sizes that must be refused: a long
                // legal step is work in proportion to its length, not a hang.
                let h = match b.choose(4) {
                    0 => {
                        let x = b.f64();
                        if x > 0.0 && x < 1e5 {
                            h0 * x.fract()
                        } else {
                            x
                        }
                    }
                    1 => h0 * 2.0,
                    _ => h0,
                };
                trace(|| format!("do_step t = {t:e}, h = {h:e}"));
                let st = unsafe { do_step::<M>(desc, c, t, h, 0) };
                let to = Some(Shadow {
                    state: StepComplete,
                    time: t + h,
                    ..self.now
                });
                self.expect("fmi2DoStep", &[StepComplete], st, to);
            }
            4 => {
                let vrs = self.vrs(b, VarType::Real);
                let xs: Vec<f64> = vrs.iter().map(|&vr| self.real(b, vr)).collect();
                let (pv, px) = (Self::ptr(b, &vrs), Self::ptr(b, &xs));
                trace(|| format!("set_real {vrs:?} = {xs:?}"));
                let st = unsafe { set_real::<M>(desc, c, pv, vrs.len(), px) };
                self.expect("fmi2SetReal", SET, st, None);
            }
            5 => {
                let vrs = self.vrs(b, VarType::Integer);
                let xs: Vec<i32> = vrs.iter().map(|&vr| self.integer(b, vr)).collect();
                trace(|| format!("set_integer {vrs:?} = {xs:?}"));
                let (pv, px) = (Self::ptr(b, &vrs), Self::ptr(b, &xs));
                let st = unsafe { set_integer::<M>(desc, c, pv, vrs.len(), px) };
                self.expect("fmi2SetInteger", SET, st, None);
            }
            6 => {
                let vrs = self.vrs(b, VarType::Boolean);
                let xs: Vec<c_int> = vrs.iter().map(|_| c_int::from(b.u8() % 3)).collect();
                trace(|| format!("set_boolean {vrs:?} = {xs:?}"));
                let (pv, px) = (Self::ptr(b, &vrs), Self::ptr(b, &xs));
                let st = unsafe { set_boolean::<M>(desc, c, pv, vrs.len(), px) };
                self.expect("fmi2SetBoolean", SET, st, None);
            }
            7 => {
                let vrs = self.vrs(b, VarType::String);
                let own: Vec<CString> = vrs
                    .iter()
                    .map(|_| {
                        let i = b.choose(strings.len() + 1);
                        strings.get(i).cloned().unwrap_or_else(|| {
                            let raw: Vec<u8> =
                                b.bytes(24).iter().copied().filter(|&x| x != 0).collect();
                            CString::new(raw).unwrap()
                        })
                    })
                    .collect();
                let xs: Vec<fmi2String> = own.iter().map(|s| s.as_ptr()).collect();
                let (pv, px) = (Self::ptr(b, &vrs), Self::ptr(b, &xs));
                let st = unsafe { set_string::<M>(desc, c, pv, vrs.len(), px) };
                self.expect("fmi2SetString", SET, st, None);
            }
            8 => {
                let vrs = self.vrs(b, VarType::Real);
                let mut out = vec![f64::NAN; vrs.len()];
                let pv = Self::ptr(b, &vrs);
                let st = unsafe { get_real::<M>(desc, c, pv, vrs.len(), out.as_mut_ptr()) };
                self.expect("fmi2GetReal", GET, st, None);
            }
            9 => {
                let vrs = self.vrs(b, VarType::Integer);
                let mut out = vec![0; vrs.len()];
                let pv = Self::ptr(b, &vrs);
                let st = unsafe { get_integer::<M>(desc, c, pv, vrs.len(), out.as_mut_ptr()) };
                self.expect("fmi2GetInteger", GET, st, None);
            }
            10 => {
                let vrs = self.vrs(b, VarType::Boolean);
                let mut out = vec![7; vrs.len()];
                let pv = Self::ptr(b, &vrs);
                let st = unsafe { get_boolean::<M>(desc, c, pv, vrs.len(), out.as_mut_ptr()) };
                if st == OK {
                    assert!(out.iter().all(|&x| x == 0 || x == 1), "fmi2Boolean {out:?}");
                }
                self.expect("fmi2GetBoolean", GET, st, None);
            }
            11 => {
                let vrs = self.vrs(b, VarType::String);
                let mut out = vec![null(); vrs.len()];
                let pv = Self::ptr(b, &vrs);
                let st = unsafe { get_string::<M>(desc, c, pv, vrs.len(), out.as_mut_ptr()) };
                if st == OK {
                    assert!(out.iter().all(|p| !p.is_null()), "fmi2GetString gave NULL");
                }
                self.expect("fmi2GetString", GET, st, None);
            }
            12 => {
                let i = b.choose(SLOTS);
                let st = unsafe { get_fmu_state::<M>(desc, c, &mut self.states[i].0) };
                self.expect("fmi2GetFMUstate", NOT_ERROR, st, None);
                if st == OK {
                    self.states[i].1 = self.now;
                }
            }
            13 => {
                let i = b.choose(SLOTS);
                let (state, saved) = self.states[i];
                let st = unsafe { set_fmu_state::<M>(desc, c, state) };
                if state.is_null() {
                    check_logged(&self.master.log, "fmi2SetFMUstate", st);
                    assert_eq!(st, ERROR, "fmi2SetFMUstate(NULL) must be refused");
                } else {
                    self.expect("fmi2SetFMUstate", ANY, st, Some(saved));
                }
            }
            14 => {
                let i = b.choose(SLOTS);
                let st = unsafe { free_fmu_state::<M>(desc, c, &mut self.states[i].0) };
                self.expect("fmi2FreeFMUstate", ANY, st, None);
                assert!(
                    st != OK || self.states[i].0.is_null(),
                    "fmi2FreeFMUstate must set the state to NULL"
                );
            }
            15 => {
                let (state, saved) = self.states[b.choose(SLOTS)];
                if !state.is_null() {
                    let blob = match try_serialize::<M>(self.master, c, state) {
                        Ok(blob) => blob,
                        Err(st) => {
                            // Only a state taken after fmi2Discard may hold what no blob
                            // carries (a diverged step's NaN).
                            assert!(
                                saved.discarded,
                                "a state taken in {:?}, with no step discarded before, must serialize (status {st})",
                                saved.state
                            );
                            // Refused with its reason logged (try_serialize checked it): the
                            // instance works on, or is in the Error state.
                            assert_eq!(st, ERROR);
                            if self.in_error_state() {
                                self.now.state = Error;
                            }
                            return;
                        }
                    };
                    if self.blobs.len() == SLOTS {
                        self.blobs.remove(0);
                    }
                    self.blobs.push((blob, saved));
                }
            }
            16 => {
                let Some((blob, saved)) = self.blobs.get(b.choose(SLOTS)).cloned() else {
                    return;
                };
                let mut blob = blob;
                let damaged = !blob.is_empty() && b.one_in(4);
                if damaged {
                    let at = b.u32() as usize % blob.len();
                    blob[at] ^= b.u8() | 1;
                }
                let i = b.choose(SLOTS);
                let st = deserialize_unchecked::<M>(c, &blob, &mut self.states[i].0);
                if damaged {
                    check_logged(&self.master.log, "fmi2DeSerializeFMUstate", st);
                    assert_eq!(st, ERROR, "a damaged blob must be refused");
                } else {
                    let lines = self.master.log.peek();
                    self.expect("fmi2DeSerializeFMUstate", ANY, st, None);
                    assert_eq!(
                        st, OK,
                        "the FMU refused a blob it serialized itself: {lines:?}"
                    );
                    self.states[i].1 = saved;
                }
            }
            17 => {
                let st = unsafe { reset::<M>(desc, c) };
                self.expect("fmi2Reset", ANY, st, Some(fresh()));
            }
            18 => {
                let st = unsafe { terminate::<M>(desc, c) };
                let to = self.at(Terminated);
                self.expect("fmi2Terminate", &[StepComplete, StepFailed], st, to);
            }
            19 => {
                // fmi2FreeInstance, and a new instance for the rest of the sequence; FMU
                // states outlive the instance that made them and are freed by the next.
                unsafe { free_instance::<M>(desc, c) };
                self.c = self.master.instantiate::<M>(b.one_in(2));
                assert!(
                    !self.c.is_null(),
                    "instantiation: {:?}",
                    self.master.log.take()
                );
                check_logged(&self.master.log, "fmi2Instantiate", OK);
                self.now = fresh();
            }
            20 => {
                // The debug categories and one that does not exist; the logStatus* categories
                // are never switched off, since the check that every refusal is logged needs
                // them on.
                let names = [c"logEvents", c"logCalls", c"logNothing"];
                let chosen: Vec<fmi2String> = (0..b.choose(3))
                    .map(|_| names[b.choose(names.len())].as_ptr())
                    .collect();
                let on = c_int::from(b.one_in(2));
                let st =
                    unsafe { set_debug_logging::<M>(desc, c, on, chosen.len(), chosen.as_ptr()) };
                self.expect("fmi2SetDebugLogging", ANY, st, None);
            }
            _ => {
                let kind = b.choose(5) as c_int;
                if b.one_in(2) {
                    let mut x = f64::NAN;
                    let st = unsafe { get_real_status::<M>(desc, c, kind, &mut x) };
                    let allowed = if kind == FMI2_LAST_SUCCESSFUL_TIME {
                        STATUS
                    } else {
                        &[]
                    };
                    if st == OK {
                        assert_eq!(x, self.now.time, "fmi2LastSuccessfulTime");
                    }
                    self.expect("fmi2GetRealStatus", allowed, st, None);
                } else {
                    let mut x = 7;
                    let st = unsafe { get_boolean_status::<M>(desc, c, kind, &mut x) };
                    let allowed = if kind == FMI2_TERMINATED { STATUS } else { &[] };
                    self.expect("fmi2GetBooleanStatus", allowed, st, None);
                }
            }
        }
    }

    /// Free every FMU state and the instance, as a master ends.
    fn finish(mut self) {
        for i in 0..SLOTS {
            let st = unsafe { free_fmu_state::<M>(self.desc, self.c, &mut self.states[i].0) };
            check_logged(&self.master.log, "fmi2FreeFMUstate", st);
            assert_eq!(st, OK);
        }
        unsafe { free_instance::<M>(self.desc, self.c) };
    }
}
