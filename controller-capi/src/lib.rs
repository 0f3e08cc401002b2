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
    /// The step's signals came out NaN or infinite (a dt far longer than the laws can
    /// discretise, a measurement beyond any physical range): the controller's state is lost
    /// and every step returns this until `fwmav_controller_reset`; the output holds the
    /// last finite command.
    FWMAV_ERR_DIVERGED = -5,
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

/// Law codes, as the FMU's `law` parameter and the JSON `law` field (which also takes the
/// names `"adaptive_fuzzy"`, `"pid"`, ...).
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LawCode {
    /// Adaptive fuzzy (the default).
    FWMAV_LAW_ADAPTIVE_FUZZY = 0,
    /// PID.
    FWMAV_LAW_PID = 1,
    /// Fixed fuzzy: the adaptive law's rule base with learning off, tuned on its own.
    FWMAV_LAW_FIXED_FUZZY = 2,
    /// Linear active disturbance rejection control.
    FWMAV_LAW_ADRC = 3,
    /// The paper's fuzzy law as the paper states it.
    FWMAV_LAW_PAPER_FUZZY = 4,
}

/// Plumbing codes, as the FMU's `plumbing` parameter and the JSON `plumbing` field (names
/// `"plain"`, `"shared"`).
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlumbingCode {
    /// e and a filtered de/dt in, a collective linear in degrees out.
    FWMAV_PLUMBING_PLAIN = 0,
    /// Climb-rate observer, braking-curve demand, lift-law inversion, learned offset (the
    /// default).
    FWMAV_PLUMBING_SHARED = 1,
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

/// What a controller has learned or integrated: the rule base of a fuzzy law as it is now
/// (learned online by the adaptive laws, the initial FCM-placed one of the fixed law), the
/// plumbing's learned offset and the PID integrator.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Learned {
    /// 1 for the fuzzy laws; 0 for PID and ADRC, whose centres, widths and consequents are
    /// written as 0.
    pub has_rule_base: c_int,
    /// `centres[k][i]`: centre of set i of input k (0 = error, 1 = error rate), scaled units.
    pub centres: [[f64; 5]; 2],
    /// `widths[k][i]`: Gaussian sigma of set i of input k, scaled units.
    pub widths: [[f64; 5]; 2],
    /// consequents[5 a + b]: output of the rule for error set a and rate set b: a net
    /// vertical acceleration, m/s^2.
    pub consequents: [f64; 25],
    /// The plumbing's learned output offset, m/s^2 (0 on the plain plumbing).
    pub output_offset: f64,
    /// PID integrator state (integral of the error), m s; 0 for the other laws.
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

/// Why a controller could not be created; its message is what `err` receives.
#[derive(Debug, thiserror::Error)]
pub enum CapiError {
    #[error("configuration is not valid UTF-8: {0}")]
    Utf8(#[from] std::str::Utf8Error),
    #[error(transparent)]
    Config(#[from] mc::ConfigError),
    /// A Rust panic, caught at the C boundary.
    #[error("internal error: {0}")]
    Internal(String),
}

/// Parses a configuration: a JSON object with any subset of `ControllerConfig`'s fields,
/// over the shipped gains of its `law` and `plumbing` (names or integer codes).
pub fn parse_config(json: &str) -> Result<mc::ControllerConfig, CapiError> {
    Ok(mc::ControllerConfig::from_json(json)?)
}

fn into_handle(
    result: std::thread::Result<Result<mc::AltitudeController, CapiError>>,
) -> Result<*mut Controller, CapiError> {
    match result {
        Ok(Ok(inner)) => Ok(Box::into_raw(Box::new(Controller {
            inner,
            poisoned: false,
        }))),
        Ok(Err(e)) => Err(e),
        Err(payload) => Err(CapiError::Internal(panic_message(&*payload))),
    }
}

/// Creates a controller from a JSON configuration.
///
/// `config_json` is a NUL-terminated UTF-8 JSON object with any subset of the configuration
/// fields, e.g. `{"law": "pid", "plumbing": "plain", "pid": {"kp": 12}}`: the shipped gains
/// of that law on that plumbing with the given fields over them. NULL or an empty string
/// gives the default configuration (adaptive fuzzy on the shared plumbing). Unknown keys are
/// rejected. `law` is a `FWMAV_LAW_*` code or its name (`"adaptive_fuzzy"`, `"pid"`,
/// `"fixed_fuzzy"`, `"adrc"`, `"paper_fuzzy"`), `plumbing` a `FWMAV_PLUMBING_*` code or
/// `"plain"`, `"shared"`.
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
            CStr::from_ptr(config_json).to_str()?
        };
        Ok(mc::AltitudeController::new(parse_config(text)?)?)
    });
    match into_handle(result) {
        Ok(handle) => {
            write_err(err, err_len, "");
            handle
        }
        Err(e) => {
            write_err(err, err_len, &e.to_string());
            ptr::null_mut()
        }
    }
}

/// Creates a controller with the shipped gains of a law (`FWMAV_LAW_*`) on a plumbing
/// (`FWMAV_PLUMBING_*`). Returns NULL for any other code.
/// Free the result with `fwmav_controller_free`.
#[no_mangle]
pub extern "C" fn fwmav_controller_new_default(law: c_int, plumbing: c_int) -> *mut Controller {
    let result = catch_unwind(|| {
        let law = mc::Law::from_code(law)?;
        let plumbing = mc::Plumbing::from_code(plumbing)?;
        Ok(mc::AltitudeController::new(mc::ControllerConfig::tuned(
            law, plumbing,
        ))?)
    });
    into_handle(result).unwrap_or(ptr::null_mut())
}

/// Runs one control step of `dt` seconds toward the altitude `reference` (m) and writes
/// the command into `out`.
///
/// Returns `FWMAV_OK`, or: `FWMAV_ERR_NULL` if `controller`, `m` or `out` is NULL (nothing
/// written); `FWMAV_ERR_NONFINITE` if the reference or a measurement is NaN or infinite and
/// `FWMAV_ERR_DT` if `dt` is not finite and > 0 (state unchanged, `out` holds the previous
/// command); `FWMAV_ERR_INTERNAL` after an internal error and `FWMAV_ERR_DIVERGED` once the
/// state is lost (see their descriptions).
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
            Ok(_) if c.inner.diverged() => FWMAV_ERR_DIVERGED,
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
    let learned = catch_unwind(AssertUnwindSafe(|| {
        let rules = c.inner.rule_base();
        let none = mc::RuleBase {
            centres: [[0.0; FWMAV_SETS]; 2],
            widths: [[0.0; FWMAV_SETS]; 2],
            consequents: [0.0; FWMAV_RULES],
        };
        let rb = rules.unwrap_or(&none);
        Learned {
            has_rule_base: c_int::from(rules.is_some()),
            centres: rb.centres,
            widths: rb.widths,
            consequents: rb.consequents,
            output_offset: c.inner.output_offset(),
            pid_integral: c.inner.pid_integral(),
        }
    }));
    match learned {
        Ok(l) => {
            *out = l;
            FWMAV_OK.code()
        }
        Err(_) => FWMAV_ERR_INTERNAL.code(),
    }
}

/// The law code of a controller (`FWMAV_LAW_*`), or `FWMAV_ERR_NULL`.
///
/// # Safety
/// `controller` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn fwmav_controller_law(controller: *const Controller) -> c_int {
    match controller.as_ref() {
        Some(c) => c.inner.law().code(),
        None => FWMAV_ERR_NULL.code(),
    }
}

/// The plumbing code of a controller (`FWMAV_PLUMBING_*`), or `FWMAV_ERR_NULL`.
///
/// # Safety
/// `controller` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn fwmav_controller_plumbing(controller: *const Controller) -> c_int {
    match controller.as_ref() {
        Some(c) => c.inner.plumbing().code(),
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
    fn partial_config_and_law_codes() {
        let h = new(Some(r#"{"law": 1, "plumbing": 0, "pid": {"kp": 40.0}}"#)).unwrap();
        let cfg = unsafe { (*h).inner().config().clone() };
        assert_eq!((cfg.law, cfg.plumbing), (mc::Law::Pid, mc::Plumbing::Plain));
        assert_eq!(cfg.pid.kp, 40.0);
        let shipped = mc::ControllerConfig::tuned(mc::Law::Pid, mc::Plumbing::Plain);
        assert_eq!(cfg.pid.ki, shipped.pid.ki);
        assert_eq!(unsafe { fwmav_controller_law(h) }, 1);
        assert_eq!(unsafe { fwmav_controller_plumbing(h) }, 0);
        unsafe { fwmav_controller_free(h) };

        let h = new(Some(r#"{"law": "fixed_fuzzy"}"#)).unwrap();
        assert_eq!(unsafe { fwmav_controller_law(h) }, 2);
        assert_eq!(unsafe { fwmav_controller_plumbing(h) }, 1);
        unsafe { fwmav_controller_free(h) };

        for &law in mc::Law::ALL {
            for &plumbing in mc::Plumbing::ALL {
                let h = fwmav_controller_new_default(law.code(), plumbing.code());
                assert!(!h.is_null());
                assert_eq!(unsafe { fwmav_controller_law(h) }, law.code());
                assert_eq!(unsafe { fwmav_controller_plumbing(h) }, plumbing.code());
                assert_eq!(
                    unsafe { (*h).inner().config() },
                    &mc::ControllerConfig::tuned(law, plumbing)
                );
                unsafe { fwmav_controller_free(h) };
            }
        }
        assert!(fwmav_controller_new_default(5, 1).is_null());
        assert!(fwmav_controller_new_default(-1, 1).is_null());
        assert!(fwmav_controller_new_default(0, 2).is_null());
    }

    #[test]
    fn bad_configs_name_the_problem() {
        let cases = [
            (r#"{"pid": {"kp": }"#, "not valid JSON"),
            ("[1, 2]", "must be a JSON object"),
            (r#"{"pid": {"kpp": 1.0}}"#, "\"pid.kpp\""),
            (r#"{"hover_amplitud_deg": 50}"#, "\"hover_amplitud_deg\""),
            (r#"{"law": 7}"#, "law = 7"),
            (r#"{"law": "Bang"}"#, "\"Bang\""),
            (r#"{"plumbing": "pipes"}"#, "\"pipes\""),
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
        let h = fwmav_controller_new_default(0, 1);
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
            assert_eq!(fwmav_controller_law(ptr::null()), FWMAV_ERR_NULL.code());
            assert_eq!(
                fwmav_controller_plumbing(ptr::null()),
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
        for &plumbing in mc::Plumbing::ALL {
            for &law in mc::Law::ALL {
                let config = mc::ControllerConfig::tuned(law, plumbing);
                let mut rust = mc::AltitudeController::new(config).unwrap();
                let h = fwmav_controller_new_default(law.code(), plumbing.code());
                let mut z = 0.0;
                for k in 0..300 {
                    let m = meas(z);
                    let r = if k < 150 { 1.0 } else { 0.3 };
                    let mut out = Command::default();
                    let status = unsafe { fwmav_controller_step(h, &m, r, 0.01, &mut out) };
                    assert_eq!(status, FWMAV_OK.code());
                    let want = rust.step(&m.to_rust(), r, 0.01);
                    assert_eq!(out, Command::from(&want), "{law}/{plumbing}, step {k}");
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
                let s =
                    unsafe { fwmav_controller_step(h, &meas(z), f64::INFINITY, 0.01, &mut out) };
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
                match rust.rule_base() {
                    Some(rb) => {
                        assert_eq!(l.has_rule_base, 1);
                        assert_eq!(l.centres, rb.centres);
                        assert_eq!(l.widths, rb.widths);
                        assert_eq!(l.consequents, rb.consequents);
                    }
                    None => {
                        assert_eq!(l.has_rule_base, 0);
                        assert!(l.consequents.iter().all(|&c| c == 0.0));
                    }
                }
                assert_eq!(l.pid_integral, rust.pid_integral());
                assert_eq!(l.output_offset, rust.output_offset());
                if law == mc::Law::AdaptiveFuzzy {
                    assert_ne!(rust.rule_base(), rust.initial_rule_base());
                }
                if law == mc::Law::Pid {
                    assert_ne!(l.pid_integral, 0.0);
                }
                if plumbing == mc::Plumbing::Shared {
                    assert_ne!(l.output_offset, 0.0, "{law}");
                }
                unsafe { fwmav_controller_free(h) };
            }
        }
    }

    #[test]
    fn poisoned_controller_holds_until_reset() {
        let h = fwmav_controller_new_default(1, 0);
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

    /// The observer of the shared plumbing cannot take a step of 1e190 s (the first crash
    /// `scripts/fuzz` found, through the controller FMU): the state is lost, and says so
    /// until a reset.
    #[test]
    fn a_diverged_controller_says_so_until_reset() {
        for law in mc::Law::ALL {
            let h = fwmav_controller_new_default(law.code(), mc::Plumbing::Shared.code());
            let mut out = Command::default();
            unsafe {
                for _ in 0..6 {
                    let s = fwmav_controller_step(h, &meas(0.0), 1.0, 0.01, &mut out);
                    assert_eq!(s, FWMAV_OK.code());
                }
                let held = out;
                for dt in [1.184_461_842_281_160_5e190, 0.01] {
                    let s = fwmav_controller_step(h, &meas(0.0), 1.0, dt, &mut out);
                    assert_eq!(s, FWMAV_ERR_DIVERGED.code(), "{law}, dt {dt}");
                    assert_eq!(out, held, "{law}: the last finite command is held");
                }
                fwmav_controller_reset(h);
                let s = fwmav_controller_step(h, &meas(0.0), 1.0, 0.01, &mut out);
                assert_eq!(s, FWMAV_OK.code(), "{law}");
                assert!(out.collective.is_finite());
                fwmav_controller_free(h);
            }
        }
    }

    #[test]
    fn law_and_plumbing_codes_match_the_rust_enums() {
        use LawCode::*;
        use PlumbingCode::*;
        let laws = [
            FWMAV_LAW_ADAPTIVE_FUZZY,
            FWMAV_LAW_PID,
            FWMAV_LAW_FIXED_FUZZY,
            FWMAV_LAW_ADRC,
            FWMAV_LAW_PAPER_FUZZY,
        ];
        assert_eq!(laws.len(), mc::Law::ALL.len());
        for (c, l) in laws.iter().zip(mc::Law::ALL) {
            assert_eq!(*c as i32, l.code());
            assert!(
                format!("{c:?}").ends_with(&l.slug().to_uppercase()),
                "{c:?}"
            );
        }
        let plumbings = [FWMAV_PLUMBING_PLAIN, FWMAV_PLUMBING_SHARED];
        assert_eq!(plumbings.len(), mc::Plumbing::ALL.len());
        for (c, p) in plumbings.iter().zip(mc::Plumbing::ALL) {
            assert_eq!(*c as i32, p.code());
            assert!(
                format!("{c:?}").ends_with(&p.slug().to_uppercase()),
                "{c:?}"
            );
        }
    }

    #[test]
    fn version_is_the_crate_version() {
        let v = unsafe { CStr::from_ptr(fwmav_version()) };
        assert_eq!(v.to_str().unwrap(), env!("CARGO_PKG_VERSION"));
    }
}
