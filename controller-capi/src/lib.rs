//! C API of the four-wing MAV altitude controllers, for flight-controller firmware.
//!
//! The same [`mav_control::AltitudeController`] as the FMU, behind an opaque handle:
//! create it from a JSON configuration, step it once per control period, reset it, read the
//! learned fuzzy parameters, free it. The header `include/fwmav_controller.h` is generated
//! from this file by cbindgen (`cbindgen.toml`); `tests/header.rs` keeps it in step.
//!
//! No entry point lets a Rust panic unwind into C: each one runs under `catch_unwind` and
//! reports a panic as an error value. That needs the library built with `panic = "unwind"`
//! (the workspace's release profile); under `panic = "abort"` a panic aborts instead.

use std::ffi::{c_char, c_int, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

use mav_control as mc;
use serde_json::Value;

/// Status codes of the functions that return `int`. An enum rather than `#define`s so C
/// gets real constants (a macro `-1` misparses after a minus sign) that debuggers name.
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// Success.
    FWMAV_OK = 0,
    /// A required pointer argument was NULL; nothing was written.
    FWMAV_ERR_NULL = -1,
    /// The reference or a measurement was NaN or infinite. The controller state is
    /// unchanged and the output holds the previous command, so firmware may keep
    /// applying it.
    FWMAV_ERR_NONFINITE = -2,
    /// dt was not a finite number > 0. The controller state is unchanged and the output
    /// holds the previous command.
    FWMAV_ERR_DT = -3,
    /// An internal error (a Rust panic) interrupted the call. The controller may be
    /// half-updated, so it refuses to step until `fwmav_controller_reset` is called; the
    /// output holds the last good command.
    FWMAV_ERR_INTERNAL = -4,
}

pub use Status::*;

impl Status {
    /// The value a C caller sees.
    pub const fn code(self) -> c_int {
        self as c_int
    }
}

/// Gaussian sets per fuzzy input.
pub const FWMAV_SETS: usize = 5;
/// Fuzzy rules (FWMAV_SETS x FWMAV_SETS).
pub const FWMAV_RULES: usize = 25;

// cbindgen cannot evaluate another crate's constants, so the header gets literals and the
// compiler checks them here.
const _: () = assert!(FWMAV_SETS == mc::SETS && FWMAV_RULES == mc::RULES);

/// Algorithm codes, as the FMU's `algorithm` parameter and the JSON `algorithm` field.
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AlgorithmCode {
    /// Adaptive fuzzy (the default).
    FWMAV_ALGORITHM_ADAPTIVE_FUZZY = 0,
    /// PID.
    FWMAV_ALGORITHM_PID = 1,
    /// Fixed fuzzy: the adaptive controller's initial rule base with learning off.
    FWMAV_ALGORITHM_FIXED_FUZZY = 2,
}

/// Sensor values for one step. Angles in rad, rates in rad/s (FRD body frame), altitude in
/// m, positive up.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Measurement {
    /// Altitude, m (positive up).
    pub altitude: f64,
    /// Roll angle, rad (positive = right wing down).
    pub roll: f64,
    /// Pitch angle, rad (positive = nose up).
    pub pitch: f64,
    /// Body roll rate, rad/s.
    pub w_bx: f64,
    /// Body pitch rate, rad/s.
    pub w_by: f64,
    /// Body yaw rate, rad/s.
    pub w_bz: f64,
}

impl Measurement {
    fn to_rust(self) -> mc::Measurement {
        mc::Measurement {
            altitude: self.altitude,
            roll: self.roll,
            pitch: self.pitch,
            w_b: [self.w_bx, self.w_by, self.w_bz],
        }
    }

    fn is_finite(&self) -> bool {
        [
            self.altitude,
            self.roll,
            self.pitch,
            self.w_bx,
            self.w_by,
            self.w_bz,
        ]
        .iter()
        .all(|v| v.is_finite())
    }
}

/// Actuator commands and the altitude loop's signals for one step.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Command {
    /// Flapping amplitudes of wings 1..4 (front-left, rear-left, front-right, rear-right),
    /// deg, always within the configured actuator range.
    pub amp: [f64; 4],
    /// Collective amplitude after hover trim, tilt compensation and clamping, deg.
    pub collective: f64,
    /// Altitude error e = reference - altitude, m.
    pub error: f64,
    /// Filtered de/dt, m/s.
    pub error_rate: f64,
    /// 1 when the altitude law's output was clipped to the actuator range this step, else 0.
    pub saturated: c_int,
}

impl From<&mc::Command> for Command {
    fn from(c: &mc::Command) -> Self {
        Self {
            amp: c.amp_deg,
            collective: c.collective_deg,
            error: c.error,
            error_rate: c.error_rate,
            saturated: c_int::from(c.saturated),
        }
    }
}

/// The fuzzy rule base as it is now: learned online under the adaptive fuzzy algorithm,
/// the initial (FCM-placed) one otherwise. Plus the PID integrator.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Learned {
    /// `centres[k][i]`: centre of set i of input k (0 = error, 1 = error rate), scaled units.
    pub centres: [[f64; 5]; 2],
    /// `widths[k][i]`: Gaussian sigma of set i of input k, scaled units.
    pub widths: [[f64; 5]; 2],
    /// consequents[5 a + b]: output of the rule for error set a and rate set b: a net
    /// vertical acceleration, m/s^2.
    pub consequents: [f64; 25],
    /// The learned offset added to every rule's output, m/s^2.
    pub output_offset: f64,
    /// PID integrator state (integral of the error), m s; 0 unless the PID algorithm runs.
    pub pid_integral: f64,
}

/// Opaque controller handle. Not safe for concurrent calls on one handle; separate
/// handles are independent.
pub struct Controller {
    inner: mc::AltitudeController,
    /// Set when a panic interrupted a call that mutates `inner`, whose invariants may then
    /// be broken; `fwmav_controller_reset` clears it.
    poisoned: bool,
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic payload".into())
}

/// Copies `msg` into the caller's buffer, truncated at a UTF-8 boundary so the C string
/// stays valid UTF-8, and always NUL-terminated.
unsafe fn write_err(err: *mut c_char, err_len: usize, msg: &str) {
    if err.is_null() || err_len == 0 {
        return;
    }
    let mut n = msg.len().min(err_len - 1);
    while !msg.is_char_boundary(n) {
        n -= 1;
    }
    ptr::copy_nonoverlapping(msg.as_ptr().cast::<c_char>(), err, n);
    *err.add(n) = 0;
}

/// Rejects keys the configuration does not have: serde's defaults would otherwise drop a
/// misspelt gain silently and fly with the default, which on a vehicle is worse than
/// refusing to start. `reference` is the serialized default configuration, which has
/// every key.
fn check_keys(given: &Value, reference: &Value, path: &str) -> Result<(), String> {
    if let (Value::Object(g), Value::Object(r)) = (given, reference) {
        for (k, v) in g {
            let p = if path.is_empty() {
                k.clone()
            } else {
                format!("{path}.{k}")
            };
            match r.get(k) {
                Some(rv) => check_keys(v, rv, &p)?,
                None => return Err(format!("unknown configuration key `{p}`")),
            }
        }
    }
    Ok(())
}

/// Parses a configuration: a JSON object with any subset of `ControllerConfig`'s fields
/// (the rest default). `algorithm` may be the enum name or the integer code the FMU uses.
pub fn parse_config(json: &str) -> Result<mc::ControllerConfig, String> {
    if json.trim().is_empty() {
        return Ok(mc::ControllerConfig::default());
    }
    let mut value: Value =
        serde_json::from_str(json).map_err(|e| format!("configuration is not valid JSON: {e}"))?;
    if !value.is_object() {
        return Err("configuration must be a JSON object".into());
    }
    let reference = serde_json::to_value(mc::ControllerConfig::default())
        .map_err(|e| format!("cannot serialize the default configuration: {e}"))?;
    check_keys(&value, &reference, "")?;
    if let Some(code) = value.get("algorithm").and_then(Value::as_i64) {
        let code =
            i32::try_from(code).map_err(|_| format!("algorithm code {code} out of range"))?;
        let name = serde_json::to_value(mc::Algorithm::from_code(code)?)
            .map_err(|e| format!("cannot serialize the algorithm: {e}"))?;
        value["algorithm"] = name;
    }
    serde_json::from_value(value).map_err(|e| format!("invalid configuration: {e}"))
}

fn into_handle(
    result: std::thread::Result<Result<mc::AltitudeController, String>>,
) -> Result<*mut Controller, String> {
    match result {
        Ok(Ok(inner)) => Ok(Box::into_raw(Box::new(Controller {
            inner,
            poisoned: false,
        }))),
        Ok(Err(msg)) => Err(msg),
        Err(payload) => Err(format!("internal error: {}", panic_message(&*payload))),
    }
}

/// Creates a controller from a JSON configuration.
///
/// `config_json` is a NUL-terminated UTF-8 JSON object with any subset of the configuration
/// fields (missing ones take their defaults), e.g. `{"algorithm": 1, "pid": {"kp": 40}}`;
/// NULL or an empty string gives the default configuration (adaptive fuzzy). Unknown keys
/// are rejected. `algorithm` is 0 (adaptive fuzzy), 1 (PID), 2 (fixed fuzzy) or the name
/// "AdaptiveFuzzy", "Pid", "FixedFuzzy".
///
/// On failure returns NULL and, if `err` is not NULL and `err_len` > 0, writes a
/// NUL-terminated message (truncated to `err_len` bytes) naming the problem; on success
/// `err` receives the empty string.
/// Free the result with `fwmav_controller_free`.
///
/// # Safety
/// `config_json` is NULL or a valid NUL-terminated string; `err` is NULL or points to at
/// least `err_len` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn fwmav_controller_new(
    config_json: *const c_char,
    err: *mut c_char,
    err_len: usize,
) -> *mut Controller {
    let result = catch_unwind(|| {
        let text = if config_json.is_null() {
            ""
        } else {
            CStr::from_ptr(config_json)
                .to_str()
                .map_err(|e| format!("configuration is not valid UTF-8: {e}"))?
        };
        mc::AltitudeController::new(parse_config(text)?)
    });
    match into_handle(result) {
        Ok(handle) => {
            write_err(err, err_len, "");
            handle
        }
        Err(msg) => {
            write_err(err, err_len, &msg);
            ptr::null_mut()
        }
    }
}

/// Creates a controller with the default configuration of one algorithm: 0 adaptive
/// fuzzy, 1 PID, 2 fixed fuzzy. Returns NULL for any other code.
/// Free the result with `fwmav_controller_free`.
#[no_mangle]
pub extern "C" fn fwmav_controller_new_default(algorithm: c_int) -> *mut Controller {
    let result = catch_unwind(|| {
        let algorithm = mc::Algorithm::from_code(algorithm)?;
        mc::AltitudeController::new(mc::ControllerConfig {
            algorithm,
            ..mc::ControllerConfig::default()
        })
    });
    into_handle(result).unwrap_or(ptr::null_mut())
}

/// Runs one control step of `dt` seconds toward the altitude `reference` (m) and writes
/// the command into `out`.
///
/// Returns `FWMAV_OK`, or: `FWMAV_ERR_NULL` if `controller`, `m` or `out` is NULL (nothing
/// written); `FWMAV_ERR_NONFINITE` if the reference or a measurement is NaN or infinite and
/// `FWMAV_ERR_DT` if `dt` is not finite and > 0 (state unchanged, `out` holds the previous
/// command); `FWMAV_ERR_INTERNAL` after an internal error (see its description).
///
/// # Safety
/// Each pointer is NULL or valid for the access its type implies; `controller` came from
/// `fwmav_controller_new*` and has not been freed.
#[no_mangle]
pub unsafe extern "C" fn fwmav_controller_step(
    controller: *mut Controller,
    m: *const Measurement,
    reference: f64,
    dt: f64,
    out: *mut Command,
) -> c_int {
    let (Some(c), Some(m), Some(out)) = (controller.as_mut(), m.as_ref(), out.as_mut()) else {
        return FWMAV_ERR_NULL.code();
    };
    let status = if c.poisoned {
        FWMAV_ERR_INTERNAL
    } else if !(reference.is_finite() && m.is_finite()) {
        FWMAV_ERR_NONFINITE
    } else if !(dt.is_finite() && dt > 0.0) {
        // The Rust controller accepts dt = 0 (a repeated sample); for firmware a zero or
        // negative period is a timer bug worth reporting rather than absorbing.
        FWMAV_ERR_DT
    } else {
        let m = m.to_rust();
        match catch_unwind(AssertUnwindSafe(|| c.inner.step(&m, reference, dt))) {
            Ok(cmd) => {
                *out = Command::from(&cmd);
                return FWMAV_OK.code();
            }
            Err(_) => {
                c.poisoned = true;
                FWMAV_ERR_INTERNAL
            }
        }
    };
    // Holding the last good command lets firmware apply `out` whatever the status.
    *out = Command::from(c.inner.last_command());
    status.code()
}

/// Clears filters and integrators and returns the fuzzy rule base to its initial state,
/// as at creation. Also clears the `FWMAV_ERR_INTERNAL` state. NULL is ignored.
///
/// # Safety
/// `controller` is NULL or came from `fwmav_controller_new*` and has not been freed.
#[no_mangle]
pub unsafe extern "C" fn fwmav_controller_reset(controller: *mut Controller) {
    if let Some(c) = controller.as_mut() {
        let ok = catch_unwind(AssertUnwindSafe(|| c.inner.reset())).is_ok();
        c.poisoned = !ok;
    }
}

/// Frees a controller. NULL is ignored.
///
/// # Safety
/// `controller` is NULL or came from `fwmav_controller_new*` and has not been freed; it
/// must not be used afterwards.
#[no_mangle]
pub unsafe extern "C" fn fwmav_controller_free(controller: *mut Controller) {
    if !controller.is_null() {
        // A panicking destructor would leak the handle, which beats unwinding into C.
        let _ = catch_unwind(AssertUnwindSafe(|| drop(Box::from_raw(controller))));
    }
}

/// Copies the current fuzzy rule base and PID integrator into `out`.
/// Returns `FWMAV_OK` or `FWMAV_ERR_NULL` (nothing written).
///
/// # Safety
/// `controller` is NULL or a live handle; `out` is NULL or valid for writing.
#[no_mangle]
pub unsafe extern "C" fn fwmav_controller_learned(
    controller: *const Controller,
    out: *mut Learned,
) -> c_int {
    let (Some(c), Some(out)) = (controller.as_ref(), out.as_mut()) else {
        return FWMAV_ERR_NULL.code();
    };
    let learned = catch_unwind(AssertUnwindSafe(|| Learned {
        centres: *c.inner.centres(),
        widths: *c.inner.widths(),
        consequents: *c.inner.consequents(),
        output_offset: c.inner.output_offset(),
        pid_integral: c.inner.pid_integral(),
    }));
    match learned {
        Ok(l) => {
            *out = l;
            FWMAV_OK.code()
        }
        Err(_) => FWMAV_ERR_INTERNAL.code(),
    }
}

/// The algorithm code of a controller (0 adaptive fuzzy, 1 PID, 2 fixed fuzzy), or
/// `FWMAV_ERR_NULL`.
///
/// # Safety
/// `controller` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn fwmav_controller_algorithm(controller: *const Controller) -> c_int {
    match controller.as_ref() {
        Some(c) => c.inner.algorithm().code(),
        None => FWMAV_ERR_NULL.code(),
    }
}

/// The library version, a static NUL-terminated string such as "0.1.0".
#[no_mangle]
pub extern "C" fn fwmav_version() -> *const c_char {
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr().cast()
}

impl Controller {
    /// The wrapped Rust controller, for Rust code that also holds C handles (tests,
    /// mixed-language firmware).
    pub fn inner(&self) -> &mc::AltitudeController {
        &self.inner
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::CString;

    fn new(json: Option<&str>) -> Result<*mut Controller, String> {
        let cfg = json.map(|j| CString::new(j).unwrap());
        let mut err = [0 as c_char; 256];
        let h = unsafe {
            fwmav_controller_new(
                cfg.as_ref().map_or(ptr::null(), |c| c.as_ptr()),
                err.as_mut_ptr(),
                err.len(),
            )
        };
        let msg = unsafe { CStr::from_ptr(err.as_ptr()) }
            .to_str()
            .unwrap()
            .to_owned();
        if h.is_null() {
            assert!(!msg.is_empty());
            Err(msg)
        } else {
            assert!(msg.is_empty(), "success left a message: {msg}");
            Ok(h)
        }
    }

    fn meas(altitude: f64) -> Measurement {
        Measurement {
            altitude,
            roll: 0.02,
            pitch: -0.01,
            w_bx: 0.1,
            w_by: 0.0,
            w_bz: -0.05,
        }
    }

    #[test]
    fn null_and_empty_config_are_defaults() {
        for json in [None, Some(""), Some("  "), Some("{}")] {
            let h = new(json).unwrap();
            unsafe {
                assert_eq!(*(*h).inner().config(), mc::ControllerConfig::default());
                fwmav_controller_free(h);
            }
        }
    }

    #[test]
    fn partial_config_and_algorithm_codes() {
        let h = new(Some(r#"{"algorithm": 1, "pid": {"kp": 40.0}}"#)).unwrap();
        let cfg = unsafe { (*h).inner().config().clone() };
        assert_eq!(cfg.algorithm, mc::Algorithm::Pid);
        assert_eq!(cfg.pid.kp, 40.0);
        assert_eq!(cfg.pid.ki, mc::PidConfig::default().ki);
        assert_eq!(unsafe { fwmav_controller_algorithm(h) }, 1);
        unsafe { fwmav_controller_free(h) };

        let h = new(Some(r#"{"algorithm": "FixedFuzzy"}"#)).unwrap();
        assert_eq!(unsafe { fwmav_controller_algorithm(h) }, 2);
        unsafe { fwmav_controller_free(h) };

        for code in 0..3 {
            let h = fwmav_controller_new_default(code);
            assert!(!h.is_null());
            assert_eq!(unsafe { fwmav_controller_algorithm(h) }, code);
            unsafe { fwmav_controller_free(h) };
        }
        assert!(fwmav_controller_new_default(3).is_null());
        assert!(fwmav_controller_new_default(-1).is_null());
    }

    #[test]
    fn bad_configs_name_the_problem() {
        let cases = [
            (r#"{"pid": {"kp": }"#, "not valid JSON"),
            ("[1, 2]", "must be a JSON object"),
            (r#"{"pid": {"kpp": 1.0}}"#, "`pid.kpp`"),
            (r#"{"hover_amplitud_deg": 50}"#, "`hover_amplitud_deg`"),
            (r#"{"algorithm": 7}"#, "got 7"),
            (r#"{"algorithm": "Bang"}"#, "Bang"),
            (r#"{"pid": {"kp": "fast"}}"#, "invalid configuration"),
            (r#"{"pid": {"kp": -1.0}}"#, "pid.kp"),
            (r#"{"amplitude_limit_deg": 120}"#, "amplitude_limit_deg"),
        ];
        for (json, needle) in cases {
            let msg = new(Some(json)).unwrap_err();
            assert!(msg.contains(needle), "{json}: {msg:?} lacks {needle:?}");
        }
    }

    #[test]
    fn error_message_truncates_on_char_boundary() {
        let cfg = CString::new(r#"{"pid": {"kp": "é"}}"#).unwrap();
        let mut err = [0x55 as c_char; 8];
        let h = unsafe { fwmav_controller_new(cfg.as_ptr(), err.as_mut_ptr(), err.len()) };
        assert!(h.is_null());
        let msg = unsafe { CStr::from_ptr(err.as_ptr()) };
        assert_eq!(msg.to_bytes(), b"invalid");
        // A NULL or empty buffer is just not written.
        let h = unsafe { fwmav_controller_new(cfg.as_ptr(), ptr::null_mut(), 64) };
        assert!(h.is_null());
        let h = unsafe { fwmav_controller_new(cfg.as_ptr(), err.as_mut_ptr(), 0) };
        assert!(h.is_null());

        let mut w = [0x55 as c_char; 4];
        unsafe { write_err(w.as_mut_ptr(), w.len(), "aé€") };
        // "aé" is 3 bytes, the euro sign would not fit: cut before it.
        assert_eq!(
            unsafe { CStr::from_ptr(w.as_ptr()) }.to_str().unwrap(),
            "aé"
        );
    }

    #[test]
    fn non_utf8_config_is_rejected() {
        let cfg = CString::new(vec![b'{', 0xff, b'}']).unwrap();
        let mut err = [0 as c_char; 128];
        let h = unsafe { fwmav_controller_new(cfg.as_ptr(), err.as_mut_ptr(), err.len()) };
        assert!(h.is_null());
        let msg = unsafe { CStr::from_ptr(err.as_ptr()) }.to_str().unwrap();
        assert!(msg.contains("UTF-8"), "{msg}");
    }

    #[test]
    fn null_pointers_are_reported_not_dereferenced() {
        let h = fwmav_controller_new_default(0);
        let m = meas(0.0);
        let mut out = Command::default();
        let mut l = Learned::default();
        unsafe {
            assert_eq!(
                fwmav_controller_step(ptr::null_mut(), &m, 1.0, 0.01, &mut out),
                FWMAV_ERR_NULL.code()
            );
            assert_eq!(
                fwmav_controller_step(h, ptr::null(), 1.0, 0.01, &mut out),
                FWMAV_ERR_NULL.code()
            );
            assert_eq!(
                fwmav_controller_step(h, &m, 1.0, 0.01, ptr::null_mut()),
                FWMAV_ERR_NULL.code()
            );
            assert_eq!(out, Command::default());
            assert_eq!(
                fwmav_controller_learned(ptr::null(), &mut l),
                FWMAV_ERR_NULL.code()
            );
            assert_eq!(
                fwmav_controller_learned(h, ptr::null_mut()),
                FWMAV_ERR_NULL.code()
            );
            assert_eq!(
                fwmav_controller_algorithm(ptr::null()),
                FWMAV_ERR_NULL.code()
            );
            fwmav_controller_reset(ptr::null_mut());
            fwmav_controller_free(ptr::null_mut());
            fwmav_controller_free(h);
        }
    }

    /// The C entry points and the Rust controller give the same numbers, step for step,
    /// through bad inputs and a reset.
    #[test]
    fn round_trip_matches_rust_controller() {
        for code in 0..3 {
            let algorithm = mc::Algorithm::from_code(code).unwrap();
            let mut rust = mc::AltitudeController::new(mc::ControllerConfig {
                algorithm,
                ..Default::default()
            })
            .unwrap();
            let h = fwmav_controller_new_default(code);
            let mut z = 0.0;
            for k in 0..300 {
                let m = meas(z);
                let r = if k < 150 { 1.0 } else { 0.3 };
                let mut out = Command::default();
                let status = unsafe { fwmav_controller_step(h, &m, r, 0.01, &mut out) };
                assert_eq!(status, FWMAV_OK.code());
                let want = rust.step(&m.to_rust(), r, 0.01);
                assert_eq!(out, Command::from(&want), "algorithm {code}, step {k}");
                z += 0.01 * (out.collective - mc::DEFAULT_HOVER_AMPLITUDE_DEG) * 0.05;
                if k == 200 {
                    unsafe { fwmav_controller_reset(h) };
                    rust.reset();
                }
            }

            let before = *rust.last_command();
            let mut out = Command::default();
            let bad = Measurement {
                pitch: f64::NAN,
                ..meas(z)
            };
            let s = unsafe { fwmav_controller_step(h, &bad, 1.0, 0.01, &mut out) };
            assert_eq!(s, FWMAV_ERR_NONFINITE.code());
            assert_eq!(out, Command::from(&before));
            let s = unsafe { fwmav_controller_step(h, &meas(z), f64::INFINITY, 0.01, &mut out) };
            assert_eq!(s, FWMAV_ERR_NONFINITE.code());
            for dt in [0.0, -0.01, f64::NAN, f64::INFINITY] {
                let s = unsafe { fwmav_controller_step(h, &meas(z), 1.0, dt, &mut out) };
                assert_eq!(s, FWMAV_ERR_DT.code(), "dt {dt}");
                assert_eq!(out, Command::from(&before));
            }
            // The rejected steps left no trace: both still agree.
            let s = unsafe { fwmav_controller_step(h, &meas(z), 1.0, 0.01, &mut out) };
            assert_eq!(s, FWMAV_OK.code());
            assert_eq!(
                out,
                Command::from(&rust.step(&meas(z).to_rust(), 1.0, 0.01))
            );

            let mut l = Learned::default();
            assert_eq!(
                unsafe { fwmav_controller_learned(h, &mut l) },
                FWMAV_OK.code()
            );
            assert_eq!(&l.centres, rust.centres());
            assert_eq!(&l.widths, rust.widths());
            assert_eq!(&l.consequents, rust.consequents());
            assert_eq!(l.pid_integral, rust.pid_integral());
            if algorithm == mc::Algorithm::AdaptiveFuzzy {
                assert_ne!(rust.consequents(), &rust.initial_rule_base().consequents);
            }
            if algorithm == mc::Algorithm::Pid {
                assert_ne!(l.pid_integral, 0.0);
            }
            unsafe { fwmav_controller_free(h) };
        }
    }

    #[test]
    fn poisoned_controller_holds_until_reset() {
        let h = fwmav_controller_new_default(1);
        let mut out = Command::default();
        unsafe {
            assert_eq!(
                fwmav_controller_step(h, &meas(0.0), 1.0, 0.01, &mut out),
                FWMAV_OK.code()
            );
            let held = out;
            (*h).poisoned = true;
            let mut o2 = Command::default();
            assert_eq!(
                fwmav_controller_step(h, &meas(0.0), 1.0, 0.01, &mut o2),
                FWMAV_ERR_INTERNAL.code()
            );
            assert_eq!(o2, held);
            fwmav_controller_reset(h);
            assert_eq!(
                fwmav_controller_step(h, &meas(0.0), 1.0, 0.01, &mut o2),
                FWMAV_OK.code()
            );
            fwmav_controller_free(h);
        }
    }

    #[test]
    fn algorithm_codes_match_the_rust_enum() {
        use AlgorithmCode::*;
        for (c, a) in [
            (FWMAV_ALGORITHM_ADAPTIVE_FUZZY, mc::Algorithm::AdaptiveFuzzy),
            (FWMAV_ALGORITHM_PID, mc::Algorithm::Pid),
            (FWMAV_ALGORITHM_FIXED_FUZZY, mc::Algorithm::FixedFuzzy),
        ] {
            assert_eq!(c as i32, a.code());
        }
    }

    #[test]
    fn version_is_the_crate_version() {
        let v = unsafe { CStr::from_ptr(fwmav_version()) };
        assert_eq!(v.to_str().unwrap(), env!("CARGO_PKG_VERSION"));
    }
}
