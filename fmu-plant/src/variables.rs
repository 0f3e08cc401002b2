//! The variable table of FWMAVPlant: names, value references, units and starts, declared once.

use crate::ModelKind;
use fmi2_export::{group, Boolean, Enumeration, Group, Integer, ModelInfo, Real, Values, Variable};
use mav_physics::{
    hover_amplitude_cycle_averaged, AeroMode, CoefficientSet, ParamKind, ParamSpec, PlantParams,
    PARAMS,
};

/// The four wings, in the order of the amplitude inputs.
const WINGS: [&str; 4] = ["front-left", "rear-left", "front-right", "rear-right"];

group! {
    /// The inputs, read at every step.
    pub struct Inputs {
        pub amp: [f64; 4] = [1, 2, 3, 4] => |name, h| {
            let start = fmu_defaults().amplitude_0;
            h.into_iter().zip(WINGS).enumerate().map(move |(i, (h, wing))| {
                Variable::input(&format!("{name}_{}", i + 1), h, start)
                    .unit("deg")
                    .range(-90.0, 90.0)
                    .describe(&format!(
                        "Flapping amplitude (peak-to-peak) of wing {} ({wing}); negative reverses the stroke phase and the lift; clamped to [-90, 90]; starts at the hover trim",
                        i + 1
                    ))
            })
        },
        pub wind: [f64; 3] = [5, 6, 7] => |name, h| {
            h.into_iter().zip(["x", "y", "z"]).map(move |(h, axis)| {
                Variable::input(&format!("{name}_{axis}"), h, 0.0)
                    .unit("m/s")
                    .describe(&format!("Wind velocity, world frame (NED) {axis} component"))
            })
        },
        pub payload: f64 = 8 => |name, h| {
            Variable::input(name, h, 0.0)
                .unit("kg")
                .min(0.0)
                .describe("Extra payload mass at the centre of gravity; may change during a run")
        },
    }
}

/// A Real output with its unit and description.
fn output(name: &str, h: Real, unit: &str, description: &str) -> Variable {
    Variable::output(name, h).unit(unit).describe(description)
}

group! {
    /// The outputs, written after initialization and every step.
    pub struct Outputs {
        pub v_bx: f64 = 100 => |name, h| {
            output(name, h, "m/s", "Body-frame velocity, x forward (FRD body axes)")
        },
        pub v_by: f64 = 101 => |name, h| output(name, h, "m/s", "Body-frame velocity, y right"),
        pub v_bz: f64 = 102 => |name, h| output(name, h, "m/s", "Body-frame velocity, z down"),
        pub w_bx: f64 = 103 => |name, h| {
            output(name, h, "rad/s", "Body roll rate (about x forward)")
        },
        pub w_by: f64 = 104 => |name, h| {
            output(name, h, "rad/s", "Body pitch rate (about y right)")
        },
        pub w_bz: f64 = 105 => |name, h| output(name, h, "rad/s", "Body yaw rate (about z down)"),
        pub altitude: f64 = 106 => |name, h| {
            output(name, h, "m", "Altitude above the world origin, positive up")
        },
        pub x: f64 = 107 => |name, h| output(name, h, "m", "World position north"),
        pub y: f64 = 108 => |name, h| output(name, h, "m", "World position east"),
        pub roll: f64 = 109 => |name, h| {
            output(name, h, "rad", "Roll angle (ZYX Euler), positive = right wing down")
        },
        pub pitch: f64 = 110 => |name, h| {
            output(name, h, "rad", "Pitch angle (ZYX Euler), positive = nose up")
        },
        pub yaw: f64 = 111 => |name, h| {
            output(name, h, "rad", "Yaw angle (ZYX Euler), positive = nose right")
        },
    }
}

group! {
    /// What to simulate, read at initialization.
    pub struct Settings {
        pub model: i32 = 200 => |name, h| {
            Variable::parameter(name, h, ModelKind::Physics.code())
                .enumeration(models())
                .describe("The physics, or the identified model (on which mass, lift_scale, flap_frequency, actuator_time_constant and payload act through the lift-to-weight ratio at its amplitude inputs, and wind does not act)")
        },
        pub model_file: String = 250 => |name, h| {
            Variable::parameter(name, h, String::new()).describe(
                "model = 1: path of an identified-plant JSON file (from `fwmav identify`); empty = the model shipped in resources/identified_model.json",
            )
        },
        pub aero: i32 = 201 => |name, h| {
            Variable::parameter(name, h, AeroMode::CycleAveraged.code())
                .enumeration(aero_modes())
                .describe("The force model of the physics (model = physics)")
        },
    }
}

/// The handle of `mav_physics::PARAMS[i]`, of the type its kind shows it as: a Real within
/// its range, a Boolean switch or an Enumeration of coefficient sets.
#[derive(Clone, Copy)]
pub enum ParamHandle {
    Number(Real),
    Switch(Boolean),
    CoefficientSet(Integer),
}

impl ParamHandle {
    pub fn of(i: usize, spec: &ParamSpec) -> Self {
        const BASE: u32 = 300;
        let vr = BASE + i as u32;
        match spec.kind {
            ParamKind::Number => ParamHandle::Number(Real::new(vr)),
            ParamKind::Switch => ParamHandle::Switch(Boolean::new(vr)),
            ParamKind::CoefficientSet => ParamHandle::CoefficientSet(Integer::new(vr)),
        }
    }

    /// The value as the parameter table holds it (a switch as 0 or 1, a set by its code).
    pub fn read(self, io: &Values) -> f64 {
        match self {
            ParamHandle::Number(h) => io.get(h),
            ParamHandle::Switch(h) => f64::from(u8::from(io.get(h))),
            ParamHandle::CoefficientSet(h) => f64::from(io.get(h)),
        }
    }
}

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

/// A physical parameter, starting at its value in `defaults`.
fn param_variable(i: usize, spec: &ParamSpec, defaults: &PlantParams) -> Variable {
    let x = (spec.get)(defaults);
    let v = match ParamHandle::of(i, spec) {
        ParamHandle::Number(h) => Variable::parameter(spec.name, h, x)
            .unit(spec.unit)
            .range(spec.min, spec.max),
        ParamHandle::Switch(h) => Variable::parameter(spec.name, h, x != 0.0),
        ParamHandle::CoefficientSet(h) => {
            Variable::parameter(spec.name, h, x as i32).enumeration(coefficient_sets())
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
    let mut v = Inputs::variables();
    v.extend(Outputs::variables());
    v.extend(Settings::variables());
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
