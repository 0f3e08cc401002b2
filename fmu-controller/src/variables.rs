//! The variable table of FWMAVController, declared once.

use fmi2_export::{ModelInfo, Start, VarType, Variable};
use mav_control::ControllerConfig;

pub mod vr {
    pub const ALTITUDE_REF: u32 = 1;
    pub const ALTITUDE: u32 = 2;
    pub const ROLL: u32 = 3;
    pub const PITCH: u32 = 4;
    pub const RATES: [u32; 3] = [5, 6, 7];
    pub const AMPS: [u32; 4] = [100, 101, 102, 103];
    pub const ERROR: u32 = 104;
    pub const ERROR_RATE: u32 = 105;
    pub const REFERENCE_VALUE: u32 = 106;
    pub const ALGORITHM: u32 = 200;
    pub const REFERENCE: u32 = 201;
    pub const REF_LEVEL: u32 = 300;
    pub const REF_AMPLITUDE: u32 = 301;
    pub const REF_SINE_FREQUENCY: u32 = 302;
    pub const REF_SQUARE_FREQUENCY: u32 = 303;
    pub const REF_OFFSET: u32 = 304;
    pub const REF_STEP_TIME: u32 = 305;
    const CONFIG_BASE: u32 = 400;

    /// The value reference of `CONFIG_PARAMS[i]`.
    pub const fn config(i: usize) -> u32 {
        CONFIG_BASE + i as u32
    }
}

/// A controller setting exposed as a Real parameter.
pub struct ConfigParam {
    pub name: &'static str,
    pub unit: &'static str,
    pub description: &'static str,
    pub get: fn(&ControllerConfig) -> f64,
    pub set: fn(&mut ControllerConfig, f64),
}

macro_rules! config_params {
    ($($name:literal, $unit:literal, $desc:literal, $($field:ident).+;)*) => {
        pub const CONFIG_PARAMS: &[ConfigParam] = &[$(ConfigParam {
            name: $name,
            unit: $unit,
            description: $desc,
            get: |c| c.$($field).+,
            set: |c, x| c.$($field).+ = x,
        }),*];
    };
}

config_params! {
    "hover_amplitude", "deg", "Hover-trim feedforward: the collective amplitude that holds the default vehicle at rest", hover_amplitude_deg;
    "amplitude_limit", "deg", "Actuator range [-limit, limit] of every output amplitude (at most 90)", amplitude_limit_deg;
    "actuator_time_constant", "s", "Wing-amplitude lag the fuzzy law's climb-rate observer assumes (the plant's actuator_time_constant)", actuator_time_constant;
    "pid_kp", "", "PID proportional gain, deg per m of error", pid.kp;
    "pid_ki", "", "PID integral gain, deg per m.s of error", pid.ki;
    "pid_kd", "", "PID derivative gain, deg per m/s of error rate", pid.kd;
    "pid_integral_limit", "deg", "PID anti-windup: bound on the integral term", pid.integral_limit_deg;
    "pid_derivative_time_constant", "s", "PID error-rate filter time constant", pid.derivative_time_constant;
    "fuzzy_closing_gain", "1/s", "Slope of the closing-speed demand f(e) near the target", fuzzy.closing_gain;
    "fuzzy_braking_fraction", "", "Fraction of the braking authority the demand f(e) plans with", fuzzy.braking_fraction;
    "fuzzy_rate_scale", "s/m", "Fuzzy input scaling of the closing speeds f(e) and de/dt", fuzzy.rate_scale;
    "fuzzy_output_scale", "m/s2", "Slope of the initial fuzzy surface per unit of scaled input", fuzzy.output_scale;
    "fuzzy_consequent_limit", "m/s2", "Bound on every rule consequent", fuzzy.consequent_limit;
    "fuzzy_width_scale", "", "Multiplier on the FCM-derived MF widths", fuzzy.width_scale;
    "fuzzy_derivative_time_constant", "s", "Time constant of the reference-rate filter", fuzzy.derivative_time_constant;
    "fuzzy_observer_bandwidth", "1/s", "Bandwidth of the climb-rate observer", fuzzy.observer_bandwidth;
    "fuzzy_rate_consequent", "", "Consequent learning rate, (m/s2) per (m/s) per s", fuzzy.rate_consequent;
    "fuzzy_rate_centre", "", "MF centre learning rate", fuzzy.rate_centre;
    "fuzzy_rate_width", "", "MF width learning rate", fuzzy.rate_width;
    "fuzzy_rate_bias", "", "Learning rate of the shared output offset, (m/s2) per (m/s) per s", fuzzy.rate_bias;
    "fuzzy_bias_limit", "m/s2", "Bound on the learned output offset", fuzzy.bias_limit;
    "fuzzy_teach_limit", "m/s", "Width of the zone around the sliding surface: the law learns only while the sliding error is below this, the far-field term acts beyond it, and a reference moving this fast turns both off", fuzzy.teach_limit;
    "fuzzy_leakage", "1/s", "Leakage of the learned parameters toward the initial rule base", fuzzy.leakage;
    "fuzzy_far_gain", "", "Extra loop gain on the sliding error's excess over fuzzy_teach_limit, as a multiple of fuzzy_output_scale * fuzzy_rate_scale, faded out as the reference rate approaches fuzzy_teach_limit", fuzzy.far_gain;
}

pub fn info() -> ModelInfo {
    let mut v = vec![
        Variable::input("altitude_ref", vr::ALTITUDE_REF, Start::Real(0.0))
            .unit("m")
            .describe("Altitude reference, used when reference = 0"),
        Variable::input("altitude", vr::ALTITUDE, Start::Real(0.0))
            .unit("m")
            .describe("Measured altitude, positive up (connect the plant's altitude)"),
        Variable::input("roll", vr::ROLL, Start::Real(0.0))
            .unit("rad")
            .describe("Measured roll, positive = right wing down"),
        Variable::input("pitch", vr::PITCH, Start::Real(0.0))
            .unit("rad")
            .describe("Measured pitch, positive = nose up"),
    ];
    for (&r, axis) in vr::RATES.iter().zip(["x (roll)", "y (pitch)", "z (yaw)"]) {
        let name = format!("w_b{}", &axis[..1]);
        v.push(
            Variable::input(&name, r, Start::Real(0.0))
                .unit("rad/s")
                .describe(&format!("Measured body rate about {axis}, FRD body frame")),
        );
    }
    let wings = ["front-left", "rear-left", "front-right", "rear-right"];
    for (i, (&r, wing)) in vr::AMPS.iter().zip(wings).enumerate() {
        v.push(
            Variable::output(&format!("amp_{}", i + 1), r, VarType::Real)
                .unit("deg")
                .describe(&format!(
                    "Flapping amplitude command of wing {} ({wing})",
                    i + 1
                )),
        );
    }
    v.push(
        Variable::output("error", vr::ERROR, VarType::Real)
            .unit("m")
            .describe("e = z_ref - z"),
    );
    v.push(
        Variable::output("error_rate", vr::ERROR_RATE, VarType::Real)
            .unit("m/s")
            .describe("de/dt as the active law sees it: filtered derivative of the error (PID), reference rate minus the observer climb rate (fuzzy)"),
    );
    v.push(
        Variable::output("reference_value", vr::REFERENCE_VALUE, VarType::Real)
            .unit("m")
            .describe("The altitude reference in use"),
    );
    v.push(
        Variable::parameter("algorithm", vr::ALGORITHM, Start::Integer(0))
            .range(0.0, 2.0)
            .describe("0 = FCM-based adaptive fuzzy, 1 = PID, 2 = fixed fuzzy (adaptation off)"),
    );
    v.push(
        Variable::parameter("reference", vr::REFERENCE, Start::Integer(0))
            .range(0.0, 6.0)
            .describe("0 = the altitude_ref input; 1 constant; 2 sine; 3 square; 4 10u(t-T); 5 5u(t)+5u(t-T); 6 -5u(t)+10u(t-T)"),
    );
    let refs: [(&str, u32, f64, &str, &str); 6] = [
        (
            "ref_level",
            vr::REF_LEVEL,
            10.0,
            "m",
            "Level of reference 1 (constant)",
        ),
        (
            "ref_amplitude",
            vr::REF_AMPLITUDE,
            1.0,
            "m",
            "Amplitude of references 2 (sine) and 3 (square)",
        ),
        (
            "ref_sine_frequency",
            vr::REF_SINE_FREQUENCY,
            1.0,
            "Hz",
            "Frequency of reference 2 (sine)",
        ),
        (
            "ref_square_frequency",
            vr::REF_SQUARE_FREQUENCY,
            0.1,
            "Hz",
            "Frequency of reference 3 (square)",
        ),
        (
            "ref_offset",
            vr::REF_OFFSET,
            0.0,
            "m",
            "Offset of references 2 (sine) and 3 (square)",
        ),
        (
            "ref_step_time",
            vr::REF_STEP_TIME,
            20.0,
            "s",
            "Step time T of references 4-6",
        ),
    ];
    for (name, r, start, unit, description) in refs {
        v.push(
            Variable::parameter(name, r, Start::Real(start))
                .unit(unit)
                .describe(description),
        );
    }
    let defaults = ControllerConfig::default();
    for (i, p) in CONFIG_PARAMS.iter().enumerate() {
        v.push(
            Variable::parameter(p.name, vr::config(i), Start::Real((p.get)(&defaults)))
                .unit(p.unit)
                .describe(p.description),
        );
    }
    ModelInfo {
        model_identifier: crate::MODEL_IDENTIFIER,
        model_name: "FWMAVController".into(),
        description: "Altitude controller of the four-wing flapping MAV: FCM-based adaptive fuzzy, PID or fixed fuzzy, with attitude hold and mixer".into(),
        author: "fwmav".into(),
        version: env!("CARGO_PKG_VERSION").into(),
        variables: v,
        needs_resources: false,
        default_stop_time: 40.0,
        default_step_size: 0.01,
    }
}
