//! The variable table of FWMAVPlant: names, value references, units and starts, declared once.

use crate::ModelKind;
use fmi2_export::{Enumeration, ModelInfo, Start, VarType, Variable};
use mav_physics::{
    hover_amplitude_cycle_averaged, AeroMode, CoefficientSet, ParamKind, ParamSpec, PlantParams,
    PARAMS,
};

pub mod vr {
    pub const AMPS: [u32; 4] = [1, 2, 3, 4];
    pub const WIND: [u32; 3] = [5, 6, 7];
    pub const PAYLOAD: u32 = 8;
    /// v_bx v_by v_bz w_bx w_by w_bz altitude x y roll pitch yaw, in this order.
    pub const OUTPUTS: [u32; 12] = [100, 101, 102, 103, 104, 105, 106, 107, 108, 109, 110, 111];
    pub const MODEL: u32 = 200;
    pub const AERO: u32 = 201;
    pub const MODEL_FILE: u32 = 250;
    const PARAM_BASE: u32 = 300;

    /// The value reference of `mav_physics::PARAMS[i]`.
    pub const fn param(i: usize) -> u32 {
        PARAM_BASE + i as u32
    }
}

const OUTPUTS: [(&str, &str, &str); 12] = [
    (
        "v_bx",
        "m/s",
        "Body-frame velocity, x forward (FRD body axes)",
    ),
    ("v_by", "m/s", "Body-frame velocity, y right"),
    ("v_bz", "m/s", "Body-frame velocity, z down"),
    ("w_bx", "rad/s", "Body roll rate (about x forward)"),
    ("w_by", "rad/s", "Body pitch rate (about y right)"),
    ("w_bz", "rad/s", "Body yaw rate (about z down)"),
    (
        "altitude",
        "m",
        "Altitude above the world origin, positive up",
    ),
    ("x", "m", "World position north"),
    ("y", "m", "World position east"),
    (
        "roll",
        "rad",
        "Roll angle (ZYX Euler), positive = right wing down",
    ),
    (
        "pitch",
        "rad",
        "Pitch angle (ZYX Euler), positive = nose up",
    ),
    ("yaw", "rad", "Yaw angle (ZYX Euler), positive = nose right"),
];

fn models() -> Enumeration {
    Enumeration::new(
        "fmu_plant.ModelKind",
        "What simulates the vehicle",
        &ModelKind::ALL,
        |m| (m.code(), m.name(), m.label()),
    )
}

fn aero_modes() -> Enumeration {
    Enumeration::new(
        "mav_physics.AeroMode",
        "How the wingbeat enters the force model",
        &AeroMode::ALL,
        |m| (m.code(), m.name(), m.label()),
    )
}

fn coefficient_sets() -> Enumeration {
    Enumeration::new(
        "mav_physics.CoefficientSet",
        "Quasi-steady lift and drag coefficient fits",
        &CoefficientSet::ALL,
        |c| (c.code() as i32, c.name(), c.label()),
    )
}

/// A physical parameter as its kind shows it: a Real within its range, a Boolean switch or an
/// Enumeration of coefficient sets, starting at its value in `defaults`.
fn param_variable(i: usize, spec: &ParamSpec, defaults: &PlantParams) -> Variable {
    let x = (spec.get)(defaults);
    let v = match spec.kind {
        ParamKind::Number => Variable::parameter(spec.name, vr::param(i), Start::Real(x))
            .unit(spec.unit)
            .range(spec.min, spec.max),
        ParamKind::Switch => Variable::parameter(spec.name, vr::param(i), Start::Boolean(x != 0.0)),
        ParamKind::CoefficientSet => {
            Variable::parameter(spec.name, vr::param(i), Start::Integer(x as i32))
                .enumeration(coefficient_sets())
        }
    };
    v.describe(spec.description)
}

/// The parameters the FMU starts from: the physics' defaults with the wings at the hover trim, so
/// that its default experiment hovers at rest instead of falling from wings at 0 deg.
pub fn fmu_defaults() -> PlantParams {
    let params = PlantParams::default();
    PlantParams {
        amplitude_0: hover_amplitude_cycle_averaged(&params),
        ..params
    }
}

pub fn info() -> ModelInfo {
    let defaults = fmu_defaults();
    let mut v = Vec::new();
    let wings = ["front-left", "rear-left", "front-right", "rear-right"];
    for (i, (&vr, wing)) in vr::AMPS.iter().zip(wings).enumerate() {
        v.push(
            Variable::input(&format!("amp_{}", i + 1), vr, Start::Real(defaults.amplitude_0))
                .unit("deg")
                .range(-90.0, 90.0)
                .describe(&format!(
                    "Flapping amplitude (peak-to-peak) of wing {} ({wing}); negative reverses the stroke phase and the lift; clamped to [-90, 90]; starts at the hover trim",
                    i + 1
                )),
        );
    }
    for (&vr, axis) in vr::WIND.iter().zip(["x", "y", "z"]) {
        v.push(
            Variable::input(&format!("wind_{axis}"), vr, Start::Real(0.0))
                .unit("m/s")
                .describe(&format!(
                    "Wind velocity, world frame (NED) {axis} component"
                )),
        );
    }
    v.push(
        Variable::input("payload", vr::PAYLOAD, Start::Real(0.0))
            .unit("kg")
            .min(0.0)
            .describe("Extra payload mass at the centre of gravity; may change during a run"),
    );
    for (&vr, (name, unit, description)) in vr::OUTPUTS.iter().zip(OUTPUTS) {
        v.push(
            Variable::output(name, vr, VarType::Real)
                .unit(unit)
                .describe(description),
        );
    }
    v.push(
        Variable::parameter("model", vr::MODEL, Start::Integer(ModelKind::Physics.code()))
            .enumeration(models())
            .describe("The physics, or the identified model (on which mass, lift_scale, flap_frequency, actuator_time_constant and payload act through the lift-to-weight ratio at its amplitude inputs, and wind does not act)"),
    );
    v.push(
        Variable::parameter("model_file", vr::MODEL_FILE, Start::String(String::new())).describe(
            "model = 1: path of an identified-plant JSON file (from `fwmav identify`); empty = the model shipped in resources/identified_model.json",
        ),
    );
    v.push(
        Variable::parameter(
            "aero",
            vr::AERO,
            Start::Integer(AeroMode::CycleAveraged.code()),
        )
        .enumeration(aero_modes())
        .describe("The force model of the physics (model = physics)"),
    );
    for (i, spec) in PARAMS.iter().enumerate() {
        v.push(param_variable(i, spec, &defaults));
    }
    ModelInfo {
        model_identifier: crate::MODEL_IDENTIFIER,
        model_name: "FWMAVPlant".into(),
        description: "Four-wing flapping-wing micro air vehicle: quasi-steady blade-element aerodynamics on a 6-DOF rigid body".into(),
        author: "fwmav".into(),
        version: env!("CARGO_PKG_VERSION").into(),
        variables: v,
        needs_resources: true,
        // The closed loop's experiment (the controller's and the SSP's too): the paper's runs,
        // at the step the controller was tuned at.
        default_stop_time: 40.0,
        default_step_size: 0.01,
    }
}
