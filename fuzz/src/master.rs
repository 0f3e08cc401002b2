//! A C-style master over the layer's ABI functions (`fmi2_export::abi`), which the exported
//! `fmi2*` symbols call one to one: the same code a master reaches through the shared object,
//! instrumented for coverage. Two FMUs cannot share one process's `fmi2*` symbols, which is why
//! the targets call these functions and not `dlopen` the packaged binaries.

use fmi2_export::abi::*;
use fmi2_export::Model;
use fmi2_testing::{logging_callbacks, LogSink};
use std::ffi::{c_int, CString};
use std::path::PathBuf;
use std::sync::Mutex;

pub const OK: c_int = 0;
pub const WARNING: c_int = 1;
pub const DISCARD: c_int = 2;
pub const ERROR: c_int = 3;
pub const FATAL: c_int = 4;

/// The model's description, built once per process as `export_fmi2!` builds it (so the GUID
/// is the shipped one).
pub use fmi2_testing::description as describe;

/// `fmu-plant/resources`, as the `file:` URI a master passes (the plant needs its resources).
pub fn resource_uri() -> CString {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../fmu-plant/resources");
    let dir = dir.canonicalize().expect("fmu-plant/resources exists");
    CString::new(format!("file://{}", dir.display())).unwrap()
}

/// One logged message: status, category, message.
pub type Line = (c_int, String, String);

/// What the FMU told the master.
#[derive(Default)]
pub struct Log(Mutex<Vec<Line>>);

impl Log {
    /// Everything logged since the last take.
    pub fn take(&self) -> Vec<Line> {
        std::mem::take(&mut *self.0.lock().unwrap())
    }

    /// Everything logged since the last take, left in place for the next check.
    pub fn peek(&self) -> Vec<Line> {
        self.0.lock().unwrap().clone()
    }
}

impl LogSink for Log {
    fn record(&self, status: c_int, category: &str, message: &str) {
        let line = (status, category.to_owned(), message.to_owned());
        self.0.lock().unwrap().push(line);
    }
}

/// The master: the logger and callbacks its instances share, at a fixed address.
pub struct Master {
    pub log: Box<Log>,
    functions: Box<fmi2CallbackFunctions>,
}

impl Default for Master {
    fn default() -> Self {
        let log = Box::<Log>::default();
        let functions = Box::new(logging_callbacks(&*log));
        Master { log, functions }
    }
}

impl Master {
    /// A Co-Simulation instance with the right GUID and resources; NULL if refused.
    pub fn instantiate<M: Model>(&self, logging_on: bool) -> fmi2Component {
        let desc = describe::<M>();
        let name = c"fuzz";
        let guid = CString::new(desc.guid.as_str()).unwrap();
        let resources = resource_uri();
        unsafe {
            instantiate::<M>(
                describe::<M>,
                name.as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                resources.as_ptr(),
                &*self.functions,
                0,
                c_int::from(logging_on),
            )
        }
    }
}

/// Asserts the standard's promise that every status but fmi2OK comes with a log line of that
/// status, and returns what was logged.
pub fn check_logged(log: &Log, function: &str, status: c_int) -> Vec<Line> {
    assert!(
        (OK..=FATAL).contains(&status),
        "{function} returned {status}, not an fmi2Status this FMU may return"
    );
    let lines = log.take();
    // Warnings come from the model, which does not know the function; refusals name it.
    let says_why = |(s, _, message): &Line| {
        *s == status && (status == WARNING || message.starts_with(function))
    };
    if status != OK {
        assert!(
            lines.iter().any(says_why),
            "{function} returned {status} without logging why (logged: {lines:?})"
        );
    }
    lines
}
