//! `FWMAVController`: the altitude controllers of `mav-control` behind the FMI 2.0 layer.
//!
//! Outputs are computed in `fmi2DoStep` from the inputs at the start of the step (so they do
//! not feed through within a step: `dependencies=""`); `reference_value` is the reference at
//! its end, the time the plant's outputs refer to when both have stepped. The FMU state is the whole controller,
//! including everything the adaptive laws learned.

mod variables;

use fmi2_export::{Context, Group, Model, ModelInfo, StepError, Values};
use mav_control::controller::GENERAL_KNOBS;
use mav_control::{
    AltitudeController, Command, ControllerConfig, Law, Measurement, Plumbing, Reference,
    ReferenceChoice,
};
use serde::{Deserialize, Serialize};
use variables::{Inputs, Outputs, Settings};

pub use variables::{combination_index, gain_knobs, gain_name, gain_starts};

pub const MODEL_IDENTIFIER: &str = "FWMAVController";

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct ControllerFmu {
    running: Option<Running>,
    /// The warning about a communication step other than the tuned one was given.
    step_warned: bool,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
struct Running {
    controller: AltitudeController,
    /// None: the `altitude_ref` input is the reference.
    reference: Option<Reference>,
}

/// The selected law on the selected plumbing with the gain parameters of that combination
/// (those of the others are not read).
fn config_from(settings: &Settings, io: &Values) -> Result<ControllerConfig, String> {
    let law = Law::from_code(settings.law)?;
    let plumbing = Plumbing::from_code(settings.plumbing)?;
    let mut c = ControllerConfig::tuned(law, plumbing);
    c.coupling_delay = settings.coupling_delay;
    for (i, k) in GENERAL_KNOBS.iter().enumerate() {
        (k.set)(&mut c, io.get(variables::general(i)));
    }
    let combination = combination_index(law, plumbing);
    for (i, k) in gain_knobs(law, plumbing).into_iter().enumerate() {
        (k.set)(&mut c, io.get(variables::gain(combination, i)));
    }
    c.validate().map_err(|e| {
        // Name the FMU parameter, not the library's knob path.
        let text = e.to_string();
        match gain_knobs(law, plumbing)
            .into_iter()
            .find(|k| text.contains(k.path))
        {
            Some(k) => text.replace(k.path, &gain_name(law, plumbing, k)),
            None => text,
        }
    })?;
    Ok(c)
}

/// The paper's references, shaped by the FMU's reference parameters.
fn reference_from(s: &Settings) -> Result<Option<Reference>, String> {
    let (amplitude, offset, time) = (s.ref_amplitude, s.ref_offset, s.ref_step_time);
    let choice = ReferenceChoice::from_code(s.reference)?;
    Ok(Some(match choice {
        ReferenceChoice::Input => return Ok(None),
        ReferenceChoice::Constant => Reference::Constant { level: s.ref_level },
        ReferenceChoice::Sine => Reference::Sine {
            amplitude,
            frequency: s.ref_sine_frequency,
            offset,
        },
        ReferenceChoice::Square => Reference::Square {
            amplitude,
            frequency: s.ref_square_frequency,
            offset,
        },
        ReferenceChoice::Step | ReferenceChoice::Staircase | ReferenceChoice::Crossing => {
            match choice.paper_index().and_then(Reference::paper) {
                Some(Reference::Step { before, after, .. }) => Reference::Step {
                    time,
                    before,
                    after,
                },
                other => unreachable!("{choice} is a step of the paper's, not {other:?}"),
            }
        }
    }))
}

fn measurement(i: &Inputs) -> Measurement {
    Measurement {
        altitude: i.altitude,
        roll: i.roll,
        pitch: i.pitch,
        w_b: i.w_b,
    }
}

fn outputs(c: &Command, reference: f64) -> Outputs {
    Outputs {
        amp: c.amp_deg,
        error: c.error,
        error_rate: c.error_rate,
        reference_value: reference,
    }
}

impl Running {
    fn reference_at(&self, t: f64, inputs: &Inputs) -> f64 {
        self.reference
            .as_ref()
            .map_or(inputs.altitude_ref, |r| r.value(t))
    }
}

impl Model for ControllerFmu {
    fn info() -> ModelInfo {
        variables::info()
    }

    fn instantiate(_ctx: &Context) -> Result<Self, String> {
        Ok(ControllerFmu::default())
    }

    fn initialize(&mut self, io: &mut Values, ctx: &Context) -> Result<(), String> {
        let settings = Settings::read(io);
        let controller = AltitudeController::new(config_from(&settings, io)?)?;
        let running = Running {
            reference: reference_from(&settings)?,
            controller,
        };
        let inputs = Inputs::read(io);
        // At the experiment's start, the time the plant's initial altitude refers to.
        let r = running.reference_at(ctx.time, &inputs);
        // Before the first step the wings hold the hover trim.
        let hover = running.controller.config().hover_amplitude_deg;
        let idle = Command {
            amp_deg: [hover; 4],
            collective_deg: hover,
            error: r - inputs.altitude,
            error_rate: 0.0,
            saturated: false,
        };
        outputs(&idle, r).write(io);
        self.running = Some(running);
        Ok(())
    }

    fn check_restored(&self) -> Result<(), String> {
        self.running
            .as_ref()
            .map_or(Ok(()), |r| r.controller.check_restored())
            .map_err(|e| e.to_string())
    }

    fn do_step(&mut self, t: f64, h: f64, io: &mut Values, ctx: &Context) -> Result<(), StepError> {
        let running = self
            .running
            .as_mut()
            .ok_or_else(|| StepError::Error("the controller was not initialized".into()))?;
        let tuned = mav_control::tuned::tuned_step();
        if !self.step_warned && (h - tuned).abs() > 1e-6 * tuned {
            self.step_warned = true;
            ctx.warn(&format!(
                "communication step {h} s: the shipped gains were tuned at {tuned} s; every law \
                 discretises with the actual step, but its margins were measured at {tuned} s \
                 (this warning is given once per instance)"
            ));
        }
        let inputs = Inputs::read(io);
        let command =
            running
                .controller
                .step(&measurement(&inputs), running.reference_at(t, &inputs), h);
        if running.controller.diverged() {
            return Err(StepError::Error(format!(
                "the controller's signals are not finite after a step of {h} s from t = {t} \
                 (a step far longer than {tuned} s, or a measurement beyond any physical \
                 range); its state is lost: restore a saved FMU state, or reset"
            )));
        }
        // The reference at the end of the step, the time the plant's altitude refers to after
        // the same step (an input reference is held over the step).
        outputs(&command, running.reference_at(t + h, &inputs)).write(io);
        Ok(())
    }
}

/// The examples of README.md, run as doctests so that they stay true.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
