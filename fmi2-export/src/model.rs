//! The small trait a model implements to become an FMU.

use crate::description::ModelInfo;
use crate::logger::Logger;
use crate::values::Values;
use crate::Status;
use serde::de::DeserializeOwned;
use serde::Serialize;
use std::cell::Cell;
use std::path::Path;

/// What a model sees of its instance while it runs: its name, its resources, and the logger.
pub struct Context<'a> {
    pub instance_name: &'a str,
    /// The FMU's `resources/` directory, when the master gave a resolvable location.
    pub resources: Option<&'a Path>,
    /// The instance's time: fmi2SetupExperiment's startTime during initialization (0 if it
    /// was not called), the communication point during a step.
    pub time: f64,
    logger: &'a Logger,
    warned: Cell<bool>,
}

impl<'a> Context<'a> {
    pub(crate) fn new(
        instance_name: &'a str,
        resources: Option<&'a Path>,
        time: f64,
        logger: &'a Logger,
    ) -> Self {
        Context {
            instance_name,
            resources,
            time,
            logger,
            warned: Cell::new(false),
        }
    }

    /// A debug message in the `logEvents` category.
    pub fn event(&self, message: &str) {
        self.logger.log(Status::Ok, "logEvents", message);
    }

    /// A warning: logged, and the current call returns fmi2Warning.
    pub fn warn(&self, message: &str) {
        self.warned.set(true);
        self.logger
            .log(Status::Warning, "logStatusWarning", message);
    }

    pub(crate) fn warned(&self) -> bool {
        self.warned.get()
    }
}

/// Why a step did not complete.
#[derive(Debug, Clone, PartialEq)]
pub enum StepError {
    /// The step cannot be done (e.g. the state diverged); the master may retry from a saved state.
    Discard(String),
    /// The instance cannot go on.
    Error(String),
}

/// A model the layer can export. Its whole simulation state is `Self` (cloned for
/// fmi2GetFMUstate, serialized with serde for fmi2SerializeFMUstate); the variables' values live
/// in [`Values`], owned by the layer, which handles every get/set and its checks.
pub trait Model: Clone + Serialize + DeserializeOwned + Send + 'static {
    /// The variable table and everything else modelDescription.xml says.
    fn info() -> ModelInfo;

    /// A fresh model (fmi2Instantiate and fmi2Reset). An error refuses instantiation.
    fn instantiate(ctx: &Context) -> Result<Self, String>;

    /// Parameters are final: check them, build the simulation and write the initial outputs.
    /// Called on fmi2ExitInitializationMode and when outputs are read during initialization,
    /// so it must start from the parameters each time (idempotent).
    fn initialize(&mut self, io: &mut Values, ctx: &Context) -> Result<(), String>;

    /// Advance from `t` by `h` > 0 with the inputs in `io`, and write the outputs to `io`.
    fn do_step(&mut self, t: f64, h: f64, io: &mut Values, ctx: &Context) -> Result<(), StepError>;

    /// A model read back by fmi2DeSerializeFMUstate parses, but may still be one this model
    /// cannot be in (the blob came from elsewhere, or was edited): an error refuses it. Every
    /// model that parses is accepted unless the model says otherwise.
    fn check_restored(&self) -> Result<(), String> {
        Ok(())
    }
}
