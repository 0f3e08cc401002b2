//! One FMU instance in safe Rust: the FMI 2.0 co-simulation state machine, every argument check,
//! and the calls into the model. The C ABI in `abi` only converts pointers and catches panics.

use crate::description::Description;
use crate::logger::Logger;
use crate::model::{Context, Model, StepError};
use crate::state_blob;
use crate::values::Values;
use crate::variables::{Causality, ValueRef, VarType, Variable};
use crate::Status;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// The FMI 2.0 co-simulation states (the spec's state machine, without the asynchronous ones).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum FsmState {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}

impl FsmState {
    const fn bit(self) -> u32 {
        1 << self as u32
    }
}

const INSTANTIATED: u32 = FsmState::Instantiated.bit();
const INIT: u32 = FsmState::InitializationMode.bit();
const STEP_COMPLETE: u32 = FsmState::StepComplete.bit();
const STEP_FAILED: u32 = FsmState::StepFailed.bit();
const TERMINATED: u32 = FsmState::Terminated.bit();
const ERROR: u32 = FsmState::Error.bit();
const ANY: u32 = INSTANTIATED | INIT | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR;
const GET: u32 = INIT | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR;
const SET: u32 = INSTANTIATED | INIT | STEP_COMPLETE;
const STATUS: u32 = STEP_COMPLETE | STEP_FAILED | TERMINATED;

/// Everything that defines where a simulation is: what an FMU state copies.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(bound = "M: Model")]
pub struct Snapshot<M> {
    model: M,
    values: Values,
    state: FsmState,
    time: f64,
    stop_time: Option<f64>,
    last_successful_time: f64,
    /// Parameters changed since the outputs were computed.
    stale: bool,
}

impl<M: Model> Snapshot<M> {
    /// Whether `payload`, this snapshot's JSON, reads back. JSON has no NaN or infinity
    /// (serde_json writes them as null), so a snapshot holding one does not, and a model may
    /// refuse other values as it reads them. The variable values, most of the blob, are checked
    /// in memory instead of parsed again: only a Real that is not finite stops them reading back.
    fn reads_back(&self, payload: &[u8], desc: &Description) -> Result<(), String> {
        if let Some(what) = non_finite(&self.values, desc) {
            return Err(what);
        }
        serde_json::from_slice::<ReadBack<M>>(payload)
            .map(drop)
            .map_err(|e| e.to_string())
    }
}

/// The first Real that is NaN or infinite, as "name is value".
fn non_finite(values: &Values, desc: &Description) -> Option<String> {
    let (vr, x) = values.non_finite_real()?;
    Some(match desc.variable(VarType::Real, vr) {
        Some(v) => format!("{} is {x}", v.name),
        None => format!("the Real of value reference {vr} is {x}"),
    })
}

/// What of a [`Snapshot`]'s JSON is read back to check it: every field but the variable
/// values, which serde skips as a field this struct does not name.
#[derive(Deserialize)]
#[serde(bound = "M: Model")]
#[expect(dead_code, reason = "read only to be checked")]
struct ReadBack<M> {
    model: M,
    state: FsmState,
    time: f64,
    stop_time: Option<f64>,
    last_successful_time: f64,
    stale: bool,
}

/// A failed call: the status it returns and the message it logs.
pub struct Failure {
    status: Status,
    message: String,
}

impl From<String> for Failure {
    fn from(message: String) -> Self {
        Failure {
            status: Status::Error,
            message,
        }
    }
}

impl From<&str> for Failure {
    fn from(message: &str) -> Self {
        message.to_owned().into()
    }
}

type Outcome = Result<Status, Failure>;

pub struct Instance<M: Model> {
    desc: &'static Description,
    name: String,
    resources: Option<PathBuf>,
    logger: Logger,
    now: Snapshot<M>,
}

impl<M: Model> Instance<M> {
    /// fmi2Instantiate after the C arguments were checked.
    pub fn new(
        desc: &'static Description,
        name: &str,
        resources: Option<PathBuf>,
        logger: Logger,
    ) -> Result<Self, String> {
        let model = M::instantiate(&Context::new(name, resources.as_deref(), 0.0, &logger))?;
        Ok(Instance {
            desc,
            name: name.to_owned(),
            resources,
            now: Self::fresh(desc, model),
            logger,
        })
    }

    fn fresh(desc: &Description, model: M) -> Snapshot<M> {
        Snapshot {
            model,
            values: Values::from_starts(desc),
            state: FsmState::Instantiated,
            time: 0.0,
            stop_time: None,
            last_successful_time: 0.0,
            stale: true,
        }
    }

    pub fn state(&self) -> FsmState {
        self.now.state
    }

    pub fn description(&self) -> &'static Description {
        self.desc
    }

    pub fn logger(&self) -> &Logger {
        &self.logger
    }

    /// Log a failure with the function's name; pass successes through.
    pub fn report(&self, function: &str, outcome: Outcome) -> Status {
        match outcome {
            Ok(status) => status,
            Err(f) => {
                let category = Logger::status_category(f.status);
                self.logger
                    .log(f.status, category, &format!("{function}: {}", f.message));
                f.status
            }
        }
    }

    /// A panic inside a call: the instance can no longer be trusted.
    pub fn panicked(&mut self, function: &str, message: &str) -> Status {
        self.now.state = FsmState::Error;
        self.report(
            function,
            Err(format!("internal error (panic: {message}); the instance is now in the Error state, call fmi2Reset or fmi2FreeInstance").into()),
        )
    }

    fn require(&self, function: &str, allowed: u32) -> Result<(), Failure> {
        if self.now.state.bit() & allowed != 0 {
            Ok(())
        } else {
            Err(format!("{function} is not allowed in state {:?}", self.now.state).into())
        }
    }

    fn trace(&self, call: impl FnOnce() -> String) {
        if self.logger.debug_on() && self.logger.enabled("logCalls") {
            self.logger.log(Status::Ok, "logCalls", &call());
        }
    }

    fn with_ctx<R>(&mut self, f: impl FnOnce(&mut Snapshot<M>, &Context) -> R) -> (R, bool) {
        let ctx = Context::new(
            &self.name,
            self.resources.as_deref(),
            self.now.time,
            &self.logger,
        );
        let r = f(&mut self.now, &ctx);
        (r, ctx.warned())
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Status {
        let r = self
            .logger
            .set_debug_logging(on, categories)
            .map(|_| Status::Ok)
            .map_err(Failure::from);
        self.report("fmi2SetDebugLogging", r)
    }

    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Status {
        self.trace(|| format!("fmi2SetupExperiment(start={start}, stop={stop:?})"));
        let r = self
            .require("fmi2SetupExperiment", INSTANTIATED)
            .and_then(|_| {
                if !start.is_finite() {
                    return Err(format!("startTime {start} is not finite").into());
                }
                if let Some(stop) = stop {
                    if !(stop.is_finite() && stop >= start) {
                        return Err(format!(
                            "stopTime {stop} must be finite and not before startTime {start}"
                        )
                        .into());
                    }
                }
                self.now.time = start;
                self.now.last_successful_time = start;
                self.now.stop_time = stop;
                Ok(Status::Ok)
            });
        self.report("fmi2SetupExperiment", r)
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        self.trace(|| "fmi2EnterInitializationMode".into());
        let r = self
            .require("fmi2EnterInitializationMode", INSTANTIATED)
            .map(|_| {
                self.now.state = FsmState::InitializationMode;
                Status::Ok
            });
        self.report("fmi2EnterInitializationMode", r)
    }

    /// Compute outputs from the parameters if they changed since the last time.
    fn refresh(&mut self) -> Outcome {
        if !self.now.stale {
            return Ok(Status::Ok);
        }
        // A refused initialization leaves the instance as it was, to be corrected: what the
        // model wrote before it refused (a NaN, say, that no state could carry) is undone.
        let before = (self.now.model.clone(), self.now.values.clone());
        let (r, warned) = self.with_ctx(|now, ctx| now.model.initialize(&mut now.values, ctx));
        // Inputs and parameters are refused unless finite, so a NaN here is the model's: an
        // output that no master can use and no serialized state can carry.
        let r = r.and_then(|()| match non_finite(&self.now.values, self.desc) {
            Some(what) => Err(format!("initialization left {what}")),
            None => Ok(()),
        });
        if let Err(message) = r {
            (self.now.model, self.now.values) = before;
            return Err(message.into());
        }
        self.now.stale = false;
        Ok(if warned { Status::Warning } else { Status::Ok })
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        self.trace(|| "fmi2ExitInitializationMode".into());
        let r = self
            .require("fmi2ExitInitializationMode", INIT)
            .and_then(|_| {
                // A refused parameter set leaves the instance in initialization mode to be corrected.
                let status = self.refresh()?;
                self.now.state = FsmState::StepComplete;
                Ok(status)
            });
        self.report("fmi2ExitInitializationMode", r)
    }

    pub fn terminate(&mut self) -> Status {
        self.trace(|| "fmi2Terminate".into());
        let r = self
            .require("fmi2Terminate", STEP_COMPLETE | STEP_FAILED)
            .map(|_| {
                self.now.state = FsmState::Terminated;
                Status::Ok
            });
        self.report("fmi2Terminate", r)
    }

    pub fn reset(&mut self) -> Status {
        self.trace(|| "fmi2Reset".into());
        let ctx = Context::new(&self.name, self.resources.as_deref(), 0.0, &self.logger);
        let r = M::instantiate(&ctx).map_err(Failure::from).map(|model| {
            self.now = Self::fresh(self.desc, model);
            Status::Ok
        });
        self.report("fmi2Reset", r)
    }

    fn variable(&self, t: VarType, vr: ValueRef) -> Result<&'static Variable, Failure> {
        self.desc.variable(t, vr).ok_or_else(|| {
            format!(
                "unknown {} value reference {vr} in {}",
                t.xml_name(),
                self.desc.model_identifier()
            )
            .into()
        })
    }

    /// Checks of a set call that do not depend on the values.
    fn settable(&self, t: VarType, vr: ValueRef) -> Result<&'static Variable, Failure> {
        let v = self.variable(t, vr)?;
        let ok = match self.now.state {
            FsmState::StepComplete => v.settable_during_simulation(),
            _ => v.settable_before_initialization(),
        };
        if ok {
            return Ok(v);
        }
        let why = match v.causality {
            Causality::Parameter if v.settable_before_initialization() => {
                "is a fixed parameter: set it before fmi2ExitInitializationMode (or fmi2Reset first)"
            }
            Causality::Output => "is an output: outputs cannot be set",
            _ => "cannot be set",
        };
        Err(format!("{} {why}", v.name).into())
    }

    fn check_set<T: Copy>(
        &self,
        function: &str,
        t: VarType,
        vrs: &[ValueRef],
        values: &[T],
        check: impl Fn(&Variable, T) -> Result<(), String>,
    ) -> Result<(), Failure> {
        self.require(function, SET)?;
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = self.settable(t, vr)?;
            check(v, x).map_err(|m| format!("{}: {m}", v.name))?;
        }
        Ok(())
    }

    fn after_set(&mut self) -> Status {
        if self.now.state != FsmState::StepComplete {
            self.now.stale = true;
        }
        Status::Ok
    }

    /// All values are checked before any is written, so a refused call changes nothing.
    pub fn set_real(&mut self, vrs: &[ValueRef], values: &[f64]) -> Status {
        self.trace(|| format!("fmi2SetReal({vrs:?}, {values:?})"));
        let r = self
            .check_set("fmi2SetReal", VarType::Real, vrs, values, |v, x| {
                if !x.is_finite() {
                    return Err(format!("value {x} is not finite"));
                }
                in_range(v, x)
            })
            .map(|_| {
                for (&vr, &x) in vrs.iter().zip(values) {
                    self.now.values.set_real(vr, x);
                }
                self.after_set()
            });
        self.report("fmi2SetReal", r)
    }

    pub fn set_integer(&mut self, vrs: &[ValueRef], values: &[i32]) -> Status {
        self.trace(|| format!("fmi2SetInteger({vrs:?}, {values:?})"));
        let r = self
            .check_set(
                "fmi2SetInteger",
                VarType::Integer,
                vrs,
                values,
                // An Enumeration's items hold for inputs too.
                |v, x| match v.enumeration {
                    Some(_) => v.admits(f64::from(x)),
                    None => in_range(v, f64::from(x)),
                },
            )
            .map(|_| {
                for (&vr, &x) in vrs.iter().zip(values) {
                    self.now.values.set_integer(vr, x);
                }
                self.after_set()
            });
        self.report("fmi2SetInteger", r)
    }

    pub fn set_boolean(&mut self, vrs: &[ValueRef], values: &[bool]) -> Status {
        self.trace(|| format!("fmi2SetBoolean({vrs:?}, {values:?})"));
        let r = self
            .check_set("fmi2SetBoolean", VarType::Boolean, vrs, values, |_, _| {
                Ok(())
            })
            .map(|_| {
                for (&vr, &x) in vrs.iter().zip(values) {
                    self.now.values.set_boolean(vr, x);
                }
                self.after_set()
            });
        self.report("fmi2SetBoolean", r)
    }

    pub fn set_string(&mut self, vrs: &[ValueRef], values: &[&str]) -> Status {
        self.trace(|| format!("fmi2SetString({vrs:?}, {values:?})"));
        let r = self
            .check_set("fmi2SetString", VarType::String, vrs, values, |_, _| Ok(()))
            .map(|_| {
                for (&vr, &x) in vrs.iter().zip(values) {
                    self.now.values.set_string(vr, x);
                }
                self.after_set()
            });
        self.report("fmi2SetString", r)
    }

    fn check_get(&mut self, function: &str, t: VarType, vrs: &[ValueRef]) -> Outcome {
        self.require(function, GET)?;
        for &vr in vrs {
            self.variable(t, vr)?;
        }
        if self.now.state == FsmState::InitializationMode {
            return self.refresh();
        }
        Ok(Status::Ok)
    }

    pub fn get_real(&mut self, vrs: &[ValueRef], out: &mut [f64]) -> Status {
        let r = self
            .check_get("fmi2GetReal", VarType::Real, vrs)
            .inspect(|_| {
                for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
                    *o = self.now.values.real(vr);
                }
            });
        self.report("fmi2GetReal", r)
    }

    pub fn get_integer(&mut self, vrs: &[ValueRef], out: &mut [i32]) -> Status {
        let r = self
            .check_get("fmi2GetInteger", VarType::Integer, vrs)
            .inspect(|_| {
                for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
                    *o = self.now.values.integer(vr);
                }
            });
        self.report("fmi2GetInteger", r)
    }

    pub fn get_boolean(&mut self, vrs: &[ValueRef], out: &mut [bool]) -> Status {
        let r = self
            .check_get("fmi2GetBoolean", VarType::Boolean, vrs)
            .inspect(|_| {
                for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
                    *o = self.now.values.boolean(vr);
                }
            });
        self.report("fmi2GetBoolean", r)
    }

    /// The strings are borrowed from the instance until its next call.
    pub fn get_string(&mut self, vrs: &[ValueRef]) -> Result<Vec<&str>, Status> {
        let r = self.check_get("fmi2GetString", VarType::String, vrs);
        match r {
            Ok(_) => Ok(vrs.iter().map(|&vr| self.now.values.string(vr)).collect()),
            Err(f) => Err(self.report("fmi2GetString", Err(f))),
        }
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        self.trace(|| format!("fmi2DoStep(t={t}, h={h})"));
        let r = self.try_step(t, h);
        self.report("fmi2DoStep", r)
    }

    fn try_step(&mut self, t: f64, h: f64) -> Outcome {
        self.require("fmi2DoStep", STEP_COMPLETE)?;
        if !(h.is_finite() && h > 0.0) {
            return Err(format!("communicationStepSize {h} must be finite and > 0").into());
        }
        let tol = 1e-9 * t.abs().max(1.0);
        if !t.is_finite() || (t - self.now.time).abs() > tol {
            return Err(format!(
                "currentCommunicationPoint {t} is not where the last step ended ({})",
                self.now.time
            )
            .into());
        }
        if let Some(stop) = self.now.stop_time {
            if t + h > stop + 1e-9 * stop.abs().max(1.0) {
                return Err(format!("a step from {t} by {h} passes the stop time {stop}").into());
            }
        }
        let (r, warned) = self.with_ctx(|now, ctx| now.model.do_step(t, h, &mut now.values, ctx));
        match r {
            Ok(()) => {
                if let Some(what) = non_finite(&self.now.values, self.desc) {
                    self.now.state = FsmState::Error;
                    return Err(format!("the step from {t} by {h} left {what}").into());
                }
                self.now.time = t + h;
                self.now.last_successful_time = self.now.time;
                Ok(if warned { Status::Warning } else { Status::Ok })
            }
            Err(StepError::Discard(message)) => {
                self.now.state = FsmState::StepFailed;
                Err(Failure {
                    status: Status::Discard,
                    message,
                })
            }
            Err(StepError::Error(message)) => {
                self.now.state = FsmState::Error;
                Err(message.into())
            }
        }
    }

    pub fn get_fmu_state(&mut self) -> Result<Snapshot<M>, Status> {
        self.trace(|| "fmi2GetFMUstate".into());
        match self.require("fmi2GetFMUstate", ANY & !ERROR) {
            Ok(()) => Ok(self.now.clone()),
            Err(f) => Err(self.report("fmi2GetFMUstate", Err(f))),
        }
    }

    pub fn set_fmu_state(&mut self, snapshot: &Snapshot<M>) -> Status {
        self.trace(|| "fmi2SetFMUstate".into());
        let r = self.require("fmi2SetFMUstate", ANY).map(|_| {
            self.now.clone_from(snapshot);
            Status::Ok
        });
        self.report("fmi2SetFMUstate", r)
    }

    /// The blob of `snapshot`; a refusal is logged under `function`, the call that asked.
    pub fn serialize(&mut self, function: &str, snapshot: &Snapshot<M>) -> Result<Vec<u8>, Status> {
        let r = serde_json::to_vec(snapshot)
            .map_err(|e| format!("cannot serialize the state: {e}"))
            .and_then(|payload| match snapshot.reads_back(&payload, self.desc) {
                Ok(()) => Ok(payload),
                Err(e) => Err(format!(
                    "the state holds a value the serialized format cannot carry (a NaN or an \
                     infinity: {e}); it stays usable in memory with fmi2SetFMUstate"
                )),
            })
            .map_err(Failure::from);
        match r {
            Ok(payload) => Ok(state_blob::encode(
                self.desc.model_identifier(),
                &self.desc.guid,
                &payload,
            )),
            Err(f) => Err(self.report(function, Err(f))),
        }
    }

    pub fn deserialize(&mut self, bytes: &[u8]) -> Result<Snapshot<M>, Status> {
        let r = state_blob::decode(bytes, self.desc.model_identifier(), &self.desc.guid)
            .and_then(|payload| {
                serde_json::from_slice::<Snapshot<M>>(payload)
                    .map_err(|e| format!("serialized state does not parse: {e}"))
            })
            .and_then(|s| {
                if s.values.fits(self.desc) {
                    Ok(s)
                } else {
                    Err("serialized state does not fit this FMU's variables".into())
                }
            })
            .and_then(|s| match s.model.check_restored() {
                Ok(()) => Ok(s),
                Err(e) => Err(format!(
                    "serialized state is not one this FMU can be in: {e}"
                )),
            });
        r.map_err(|m| self.report("fmi2DeSerializeFMUstate", Err(m.into())))
    }

    /// A function this FMU does not provide (declared so in modelDescription.xml).
    pub fn unsupported(&self, function: &str, why: &str) -> Status {
        self.report(function, Err(format!("not supported: {why}").into()))
    }

    pub fn status_check(&self, function: &str) -> Status {
        let r = self.require(function, STATUS).map(|_| Status::Ok);
        self.report(function, r)
    }

    pub fn last_successful_time(&self) -> f64 {
        self.now.last_successful_time
    }

    pub fn time(&self) -> f64 {
        self.now.time
    }
}

fn in_range(v: &Variable, x: f64) -> Result<(), String> {
    // Inputs are the model's to clamp or refuse; parameters outside their range are refused here.
    if v.causality != Causality::Parameter {
        return Ok(());
    }
    v.admits(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trivial::{Trivial, X};

    /// The check reads back the model and the times, and looks at the Reals in memory: a
    /// value JSON cannot carry is caught in either.
    #[test]
    fn a_snapshot_reads_back_unless_its_model_or_a_real_is_not_finite() {
        let desc = Description::new(Trivial::info()).unwrap();
        let snapshot = |model: &str, x: f64| {
            let mut values = Values::from_starts(&desc);
            values.set(X, x);
            Snapshot::<Trivial> {
                model: serde_json::from_str(model).unwrap(),
                values,
                state: FsmState::StepComplete,
                time: 0.0,
                stop_time: None,
                last_successful_time: 0.0,
                stale: false,
            }
        };
        let check = |s: &Snapshot<Trivial>| s.reads_back(&serde_json::to_vec(s).unwrap(), &desc);
        assert_eq!(check(&snapshot(r#"{"x": 1.5}"#, 1.5)), Ok(()));
        assert_eq!(
            check(&snapshot(r#"{"x": 1.5}"#, f64::NAN)),
            Err("x is NaN".into())
        );
        // A model's infinity is written as null, as serde_json writes it.
        let finite = snapshot(r#"{"x": 1.5}"#, 1.5);
        let mut json = serde_json::to_value(&finite).unwrap();
        json["model"]["x"] = serde_json::Value::Null;
        let err = finite.reads_back(&serde_json::to_vec(&json).unwrap(), &desc);
        assert!(err.unwrap_err().contains("null"));
    }
}
