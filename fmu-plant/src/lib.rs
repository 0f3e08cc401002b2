//! `FWMAVPlant`: the four-wing flapping-wing MAV of `mav-physics` behind the FMI 2.0 layer.
//!
//! This crate holds the variable table and the adapter between [`fmi2_export::Values`] and
//! [`mav_physics::Plant`]; `fmu-plant/binary` exports it as `FWMAVPlant.so`. Every physical
//! parameter of [`mav_physics::PARAMS`] becomes a fixed Real parameter of the FMU.

mod variables;

use fmi2_export::{Context, Model, ModelInfo, StepError, Values};
use mav_physics::{AeroMode, Plant, PlantInputs, PlantParams, PARAMS};
use serde::{Deserialize, Serialize};
use variables::vr;

pub const MODEL_IDENTIFIER: &str = "FWMAVPlant";

/// The FMU's model: the plant, built from the parameters at initialization.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct PlantFmu {
    plant: Option<Plant>,
    /// Clamping is reported once per instance, not at every step.
    clamp_reported: bool,
}

fn params_from(io: &Values) -> PlantParams {
    let mut p = PlantParams::default();
    for (i, spec) in PARAMS.iter().enumerate() {
        (spec.set)(&mut p, io.real(vr::param(i)));
    }
    p
}

fn write_outputs(plant: &Plant, io: &mut Values) {
    let o = plant.outputs();
    let values = [
        o.v_b[0], o.v_b[1], o.v_b[2], o.w_b[0], o.w_b[1], o.w_b[2], o.altitude, o.x, o.y, o.roll,
        o.pitch, o.yaw,
    ];
    for (vr, x) in vr::OUTPUTS.iter().zip(values) {
        io.set_real(*vr, x);
    }
}

impl Model for PlantFmu {
    fn info() -> ModelInfo {
        variables::info()
    }

    fn instantiate(_ctx: &Context) -> Result<Self, String> {
        Ok(PlantFmu::default())
    }

    fn initialize(&mut self, io: &mut Values, _ctx: &Context) -> Result<(), String> {
        let aero = match io.integer(vr::AERO) {
            0 => AeroMode::Instantaneous,
            1 => AeroMode::CycleAveraged,
            other => {
                return Err(format!(
                    "aero = {other}: use 0 (instantaneous) or 1 (cycle-averaged)"
                ))
            }
        };
        match io.integer(vr::MODEL) {
            0 => {}
            1 => {
                return Err(
                    "model = 1 (the identified fuzzy model) is not available in this build yet: \
                            use model = 0 (physics)"
                        .into(),
                )
            }
            other => {
                return Err(format!(
                    "model = {other}: use 0 (physics) or 1 (identified fuzzy model)"
                ))
            }
        }
        let plant = Plant::new(params_from(io), aero)?;
        write_outputs(&plant, io);
        self.plant = Some(plant);
        self.clamp_reported = false;
        Ok(())
    }

    fn do_step(
        &mut self,
        _t: f64,
        h: f64,
        io: &mut Values,
        ctx: &Context,
    ) -> Result<(), StepError> {
        let plant = self
            .plant
            .as_mut()
            .ok_or_else(|| StepError::Error("the plant was not initialized".into()))?;
        let inputs = PlantInputs {
            amp_deg: vr::AMPS.map(|v| io.real(v)),
            wind: vr::WIND.map(|v| io.real(v)),
            payload: io.real(vr::PAYLOAD),
        };
        let report = plant.step(&inputs, h).map_err(StepError::Error)?;
        if report.clamped && !self.clamp_reported {
            self.clamp_reported = true;
            ctx.warn(&format!(
                "amplitude input {:?} deg (or payload {} kg) is outside its range and was clamped; \
                 this warning is given once per instance",
                inputs.amp_deg, inputs.payload
            ));
        }
        write_outputs(plant, io);
        let o = plant.outputs();
        if !(o.altitude.is_finite() && o.v_b.iter().chain(&o.w_b).all(|x| x.is_finite())) {
            return Err(StepError::Discard(
                "the plant state diverged (non-finite)".into(),
            ));
        }
        Ok(())
    }
}
