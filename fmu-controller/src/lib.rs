//! `FWMAVController`: the altitude controllers of `mav-control` behind the FMI 2.0 layer.
//!
//! Outputs are computed in `fmi2DoStep` from the inputs at the start of the step (so they do
//! not feed through within a step: `dependencies=""`). The FMU state is the whole controller,
//! including everything the adaptive law learned.

mod variables;

use fmi2_export::{Context, Model, ModelInfo, StepError, Values};
use mav_control::{AltitudeController, Command, ControllerConfig, Measurement, Reference};
use serde::{Deserialize, Serialize};
use variables::vr;

pub use variables::CONFIG_PARAMS;

pub const MODEL_IDENTIFIER: &str = "FWMAVController";

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct ControllerFmu {
    running: Option<Running>,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
struct Running {
    controller: AltitudeController,
    /// None: the `altitude_ref` input is the reference.
    reference: Option<Reference>,
}

fn config_from(io: &Values) -> Result<ControllerConfig, String> {
    let mut c = ControllerConfig {
        algorithm: mav_control::controller::Algorithm::from_code(io.integer(vr::ALGORITHM))?,
        ..ControllerConfig::default()
    };
    for (i, p) in CONFIG_PARAMS.iter().enumerate() {
        (p.set)(&mut c, io.real(vr::config(i)));
    }
    c.validate()?;
    Ok(c)
}

/// The paper's references, shaped by the FMU's reference parameters.
fn reference_from(io: &Values) -> Result<Option<Reference>, String> {
    let (amplitude, offset, time) = (
        io.real(vr::REF_AMPLITUDE),
        io.real(vr::REF_OFFSET),
        io.real(vr::REF_STEP_TIME),
    );
    Ok(Some(match io.integer(vr::REFERENCE) {
        0 => return Ok(None),
        1 => Reference::Constant {
            level: io.real(vr::REF_LEVEL),
        },
        2 => Reference::Sine {
            amplitude,
            frequency: io.real(vr::REF_SINE_FREQUENCY),
            offset,
        },
        3 => Reference::Square {
            amplitude,
            frequency: io.real(vr::REF_SQUARE_FREQUENCY),
            offset,
        },
        k @ 4..=6 => match Reference::paper(k as usize - 1) {
            Some(Reference::Step { before, after, .. }) => Reference::Step {
                time,
                before,
                after,
            },
            _ => unreachable!("paper references 4..6 are steps"),
        },
        other => {
            return Err(format!(
                "reference = {other}: use 0 (the altitude_ref input) or 1..6"
            ))
        }
    }))
}

fn measurement(io: &Values) -> Measurement {
    Measurement {
        altitude: io.real(vr::ALTITUDE),
        roll: io.real(vr::ROLL),
        pitch: io.real(vr::PITCH),
        w_b: vr::RATES.map(|v| io.real(v)),
    }
}

fn write(io: &mut Values, c: &Command, reference: f64) {
    for (v, a) in vr::AMPS.iter().zip(c.amp_deg) {
        io.set_real(*v, a);
    }
    io.set_real(vr::ERROR, c.error);
    io.set_real(vr::ERROR_RATE, c.error_rate);
    io.set_real(vr::REFERENCE_VALUE, reference);
}

impl Running {
    fn reference_at(&self, t: f64, io: &Values) -> f64 {
        self.reference
            .as_ref()
            .map_or_else(|| io.real(vr::ALTITUDE_REF), |r| r.value(t))
    }
}

impl Model for ControllerFmu {
    fn info() -> ModelInfo {
        variables::info()
    }

    fn instantiate(_ctx: &Context) -> Result<Self, String> {
        Ok(ControllerFmu::default())
    }

    fn initialize(&mut self, io: &mut Values, _ctx: &Context) -> Result<(), String> {
        let controller = AltitudeController::new(config_from(io)?)?;
        let running = Running {
            reference: reference_from(io)?,
            controller,
        };
        let r = running.reference_at(0.0, io);
        // Before the first step the wings hold the hover trim.
        let hover = running.controller.config().hover_amplitude_deg;
        let idle = Command {
            amp_deg: [hover; 4],
            collective_deg: hover,
            error: r - io.real(vr::ALTITUDE),
            error_rate: 0.0,
            saturated: false,
        };
        write(io, &idle, r);
        self.running = Some(running);
        Ok(())
    }

    fn do_step(
        &mut self,
        t: f64,
        h: f64,
        io: &mut Values,
        _ctx: &Context,
    ) -> Result<(), StepError> {
        let running = self
            .running
            .as_mut()
            .ok_or_else(|| StepError::Error("the controller was not initialized".into()))?;
        let r = running.reference_at(t, io);
        let command = running.controller.step(&measurement(io), r, h);
        write(io, &command, r);
        Ok(())
    }
}
