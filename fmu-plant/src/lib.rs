//! `FWMAVPlant`: the four-wing flapping-wing MAV of `mav-physics` behind the FMI 2.0 layer.
//!
//! This crate holds the variable table and the adapter between [`fmi2_export::Values`] and
//! [`mav_physics::Plant`]; `fmu-plant/binary` exports it as `FWMAVPlant.so`. Every physical
//! parameter of [`mav_physics::PARAMS`] becomes a fixed Real parameter of the FMU.

pub mod identified;
mod variables;

use fmi2_export::{Context, Group, Model, ModelInfo, StepError, Values};
use identified::{IdentifiedVehicle, PlantModel, VehicleChange};
use mav_physics::{AeroMode, Plant, PlantInputs, PlantParams, Pose, PARAMS};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use variables::{Inputs, Outputs, ParamHandle, Settings};

pub const MODEL_IDENTIFIER: &str = "FWMAVPlant";

/// The identified model shipped in the FMU's resources/.
pub const DEFAULT_MODEL_FILE: &str = "identified_model.json";

/// What simulates the vehicle: the plant FMU's `model` parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ModelKind {
    /// `mav_physics::Plant`.
    Physics,
    /// The identified Takagi-Sugeno fuzzy model ([`identified`]).
    Identified,
}

impl ModelKind {
    /// Every kind, in code order.
    pub const ALL: [ModelKind; 2] = [ModelKind::Physics, ModelKind::Identified];

    pub fn code(self) -> i32 {
        match self {
            ModelKind::Physics => 0,
            ModelKind::Identified => 1,
        }
    }

    pub fn from_code(code: i32) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.code() == code)
    }

    /// snake_case, as in result files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Physics => "physics",
            ModelKind::Identified => "identified",
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            ModelKind::Physics => "the physics simulator",
            ModelKind::Identified => "the identified Takagi-Sugeno fuzzy model",
        }
    }
}

/// The FMU's model: the plant, built from the parameters at initialization.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct PlantFmu {
    running: Option<Running>,
    /// The shipped model file, read when `model = identified` is initialized without a
    /// `model_file` of its own.
    default_model: Option<PathBuf>,
    /// Clamping is reported once per instance, not at every step.
    clamp_reported: bool,
    /// Wind given to the identified model, which has no such input: said once.
    ignored_reported: bool,
}

// One instance holds one variant for its whole life, so the size difference costs nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, Serialize, Deserialize)]
enum Running {
    Physics(Plant),
    Identified(IdentifiedVehicle),
}

fn load_model(path: &Path) -> Result<PlantModel, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read the identified model {}: {e}", path.display()))?;
    PlantModel::from_json(&text).map_err(|e| format!("identified model {}: {e}", path.display()))
}

fn params_from(io: &Values) -> PlantParams {
    let mut p = PlantParams::default();
    for (i, spec) in PARAMS.iter().enumerate() {
        (spec.set)(&mut p, ParamHandle::of(i, spec).read(io));
    }
    p
}

impl Running {
    fn outputs(&self) -> Outputs {
        let (v, w, pose): ([f64; 3], [f64; 3], &Pose) = match self {
            Running::Physics(p) => {
                let s = p.state();
                (s.v_b.into(), s.w_b.into(), &s.pose)
            }
            Running::Identified(vehicle) => {
                let p = &vehicle.plant;
                (p.v_b(), p.w_b(), p.pose())
            }
        };
        let (roll, pitch, yaw) = pose.euler();
        Outputs {
            v_bx: v[0],
            v_by: v[1],
            v_bz: v[2],
            w_bx: w[0],
            w_by: w[1],
            w_bz: w[2],
            altitude: pose.altitude(),
            x: pose.x(),
            y: pose.y(),
            roll,
            pitch,
            yaw,
        }
    }
}

impl Inputs {
    /// The payload the identified vehicle flies: a negative one counts as none, as the
    /// physics plant (`mav_physics::Plant::step`) counts it.
    fn payload_flown(&self) -> f64 {
        self.payload.max(0.0)
    }
}

fn write_outputs(running: &Running, io: &mut Values) -> Result<(), StepError> {
    let outputs = running.outputs();
    outputs.write(io);
    if outputs.is_finite() {
        Ok(())
    } else {
        Err(StepError::Discard(
            "the plant state diverged (non-finite)".into(),
        ))
    }
}

impl Model for PlantFmu {
    fn info() -> ModelInfo {
        variables::info()
    }

    fn instantiate(ctx: &Context) -> Result<Self, String> {
        let resources = ctx
            .resources
            .ok_or("the FMU's resources/ directory was not given (fmuResourceLocation)")?;
        // Not read here: the physics plant does not need it, and a damaged or missing file is
        // reported, naming it, by the initialization that asks for the identified model.
        Ok(PlantFmu {
            default_model: Some(resources.join(DEFAULT_MODEL_FILE)),
            ..PlantFmu::default()
        })
    }

    fn initialize(&mut self, io: &mut Values, _ctx: &Context) -> Result<(), String> {
        let settings = Settings::read(io);
        // fmi2SetInteger admits only the items: these cannot fail unless the tables disagree.
        let aero = AeroMode::from_code(settings.aero)
            .ok_or_else(|| format!("aero = {} is no AeroMode", settings.aero))?;
        let model = ModelKind::from_code(settings.model)
            .ok_or_else(|| format!("model = {} is no ModelKind", settings.model))?;
        let params = params_from(io);
        let running = match model {
            ModelKind::Physics => Running::Physics(Plant::new(params, aero)?),
            ModelKind::Identified => {
                params.validate()?;
                let file = match settings.model_file.as_str() {
                    "" => self
                        .default_model
                        .clone()
                        .ok_or("no identified model was shipped with this FMU")?,
                    path => PathBuf::from(path),
                };
                let pose = Pose::new(
                    params.x_0,
                    params.y_0,
                    params.altitude_0,
                    0.0,
                    0.0,
                    params.yaw_0.to_radians(),
                );
                Running::Identified(IdentifiedVehicle::new(
                    load_model(&file)?,
                    pose,
                    VehicleChange::from_params(&params),
                    params.amplitude_0,
                    Inputs::read(io).payload_flown(),
                )?)
            }
        };
        write_outputs(&running, io).map_err(|_| "the initial state is not finite".to_string())?;
        self.running = Some(running);
        self.clamp_reported = false;
        self.ignored_reported = false;
        Ok(())
    }

    fn do_step(
        &mut self,
        _t: f64,
        h: f64,
        io: &mut Values,
        ctx: &Context,
    ) -> Result<(), StepError> {
        let running = self
            .running
            .as_mut()
            .ok_or_else(|| StepError::Error("the plant was not initialized".into()))?;
        let read = Inputs::read(io);
        let inputs = PlantInputs {
            amp_deg: read.amp,
            wind: read.wind,
            payload: read.payload,
        };
        let clamped = match running {
            Running::Physics(plant) => {
                plant
                    .step(&inputs, h)
                    .map_err(|e| StepError::Error(e.to_string()))?
                    .clamped
            }
            Running::Identified(vehicle) => {
                let limit = mav_physics::AMPLITUDE_LIMIT_DEG;
                let amps = inputs.amp_deg.map(|a| a.clamp(-limit, limit));
                if inputs.wind.iter().any(|w| *w != 0.0) && !self.ignored_reported {
                    self.ignored_reported = true;
                    ctx.warn(
                        "wind does not act on the identified model (model = 1); \
                         this warning is given once per instance",
                    );
                }
                let payload = read.payload_flown();
                vehicle.step(amps, payload, h).map_err(StepError::Error)?;
                amps != inputs.amp_deg || payload != inputs.payload
            }
        };
        if clamped && !self.clamp_reported {
            self.clamp_reported = true;
            ctx.warn(&format!(
                "amplitude input {:?} deg (or payload {} kg) is outside its range and was clamped; \
                 this warning is given once per instance",
                inputs.amp_deg, inputs.payload
            ));
        }
        write_outputs(running, io)
    }
}

/// The examples of README.md, run as doctests so that they stay true.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
