//! The plant: state, inputs, outputs and the fixed-step integrator behind `step`.

use nalgebra::{UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::aero::{AeroModel, PhaseFactors, Wrench};
use crate::error::PhysicsError;
use crate::params::PlantParams;
use crate::pose::Pose;
use crate::rigid_body::{
    quaternion_of, rates_of, rk4_step, velocity_of, BodyState, RigidBody, StateVec,
};

/// Inputs outside [-AMPLITUDE_LIMIT_DEG, AMPLITUDE_LIMIT_DEG] are clamped.
pub const AMPLITUDE_LIMIT_DEG: f64 = 90.0;

/// Guards against a caller passing a huge communication step by mistake: the most sub-steps
/// (or, for a sampled model, samples) one step may take.
pub const MAX_SUBSTEPS: f64 = 1.0e7;

/// How the wingbeat enters the force model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum AeroMode {
    /// Wingbeat resolved in time by RK4 sub-steps of at most `h_max_instantaneous`.
    Instantaneous,
    /// Wingbeat-averaged forces in closed form, including the flapping counter-force and
    /// counter-torque of body motion; sub-steps of at most `h_max_cycle_averaged`.
    CycleAveraged,
}

impl AeroMode {
    /// Every mode, in code order.
    pub const ALL: [AeroMode; 2] = [AeroMode::Instantaneous, AeroMode::CycleAveraged];

    /// The code of the plant FMU's `aero` parameter.
    pub fn code(self) -> i32 {
        match self {
            AeroMode::Instantaneous => 0,
            AeroMode::CycleAveraged => 1,
        }
    }

    pub fn from_code(code: i32) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.code() == code)
    }

    /// snake_case, for files and the FMU's Enumeration items.
    pub fn name(self) -> &'static str {
        match self {
            AeroMode::Instantaneous => "instantaneous",
            AeroMode::CycleAveraged => "cycle_averaged",
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            AeroMode::Instantaneous => "instantaneous: the wingbeat resolved by internal sub-steps",
            AeroMode::CycleAveraged => "cycle-averaged: the exact wingbeat mean of the same forces",
        }
    }
}

/// Inputs, held constant over one `step`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PlantInputs {
    /// deg, signed peak-to-peak flapping amplitude command of wings 1-4 (front-left,
    /// rear-left, front-right, rear-right), range [-90, 90].
    pub amp_deg: [f64; 4],
    /// m/s, wind velocity in the NED world frame (the velocity of the air, so
    /// [1, 0, 0] blows towards north).
    pub wind: [f64; 3],
    /// kg, extra mass carried at the CG (>= 0).
    pub payload: f64,
}

/// Outputs at the current time.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PlantOutputs {
    /// m/s, velocity relative to the ground in body FRD axes.
    pub v_b: [f64; 3],
    /// rad/s, body rates (p, q, r) in FRD axes.
    pub w_b: [f64; 3],
    /// m, positive up (= -z_NED).
    pub altitude: f64,
    /// m, north.
    pub x: f64,
    /// m, east.
    pub y: f64,
    /// rad, ZYX Euler angles.
    pub roll: f64,
    pub pitch: f64,
    pub yaw: f64,
    /// deg, actual (lagged) amplitude of each wing.
    pub amp_deg: [f64; 4],
}

/// What `step` did besides integrating.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StepReport {
    /// Some input was outside its range and was clamped.
    pub clamped: bool,
    /// Which amplitude commands were clamped to [-90, 90] deg.
    pub amp_clamped: [bool; 4],
    /// A negative payload was clamped to 0.
    pub payload_clamped: bool,
    /// Number of internal RK4 steps taken.
    pub substeps: u32,
}

/// The simulated vehicle. Serializing it (serde) captures the complete simulation state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plant {
    params: PlantParams,
    mode: AeroMode,
    state: BodyState,
    t: f64,
    /// Cached because it costs a quadrature when the pitch oscillates.
    mean_factors: PhaseFactors,
}

impl Plant {
    /// Validates `params` and starts at rest, level, heading `yaw_0`, at
    /// (`x_0`, `y_0`, `altitude_0`), with every amplitude state at `amplitude_0`; t = 0.
    pub fn new(params: PlantParams, mode: AeroMode) -> Result<Plant, PhysicsError> {
        params.validate()?;
        let p = &params;
        let amp0 = p.amplitude_0.to_radians();
        let state = BodyState {
            pose: Pose::new(p.x_0, p.y_0, p.altitude_0, 0.0, 0.0, p.yaw_0.to_radians()),
            v_b: Vector3::zeros(),
            w_b: Vector3::zeros(),
            amp: [amp0; 4],
        };
        let mean_factors = AeroModel::new(p).mean;
        Ok(Plant {
            params,
            mode,
            state,
            t: 0.0,
            mean_factors,
        })
    }

    /// Advances by `h` seconds (h >= 0) with `inputs` held constant, in
    /// ceil(h / h_max) equal RK4 sub-steps. Non-finite inputs or `h` are an error and leave
    /// the state untouched; so does a state that would become non-finite.
    pub fn step(&mut self, inputs: &PlantInputs, h: f64) -> Result<StepReport, PhysicsError> {
        if !h.is_finite() || h < 0.0 {
            return Err(PhysicsError::InvalidStep { h });
        }
        check_finite("amp_deg", &inputs.amp_deg)?;
        check_finite("wind", &inputs.wind)?;
        check_finite("payload", &[inputs.payload])?;

        let mut report = StepReport::default();
        let mut cmd = [0.0; 4];
        for (i, &a) in inputs.amp_deg.iter().enumerate() {
            let c = a.clamp(-AMPLITUDE_LIMIT_DEG, AMPLITUDE_LIMIT_DEG);
            report.amp_clamped[i] = c != a;
            cmd[i] = c.to_radians();
        }
        let payload = inputs.payload.max(0.0);
        report.payload_clamped = payload != inputs.payload;
        report.clamped = report.payload_clamped || report.amp_clamped.iter().any(|&c| c);
        if h == 0.0 {
            return Ok(report);
        }

        let p = &self.params;
        let h_max = match self.mode {
            AeroMode::Instantaneous => p.h_max_instantaneous,
            AeroMode::CycleAveraged => p.h_max_cycle_averaged,
        };
        let ratio = h / h_max;
        // Shave rounding so that h = 20 h_max gives 20 sub-steps, not 21.
        let n = (ratio * (1.0 - 1e-9)).ceil().max(1.0);
        if n > MAX_SUBSTEPS {
            return Err(PhysicsError::TooManySubsteps {
                h,
                substeps: n,
                h_max,
            });
        }
        let n = n as u32;
        let h_int = h / f64::from(n);

        let aero = AeroModel::with_mean(p, self.mean_factors);
        let body = RigidBody::new(p, payload);
        let wind_w = Vector3::from(inputs.wind);
        let tau = p.actuator_time_constant;
        let mode = self.mode;
        let ground = p.ground_contact_enabled().then_some(-p.ground_altitude);

        let mut x = self.state.to_vec();
        if tau == 0.0 {
            x[13..17].copy_from_slice(&cmd);
        }
        let mut rhs = |t: f64, x: &StateVec, dx: &mut StateVec| {
            let q = UnitQuaternion::new_normalize(quaternion_of(x));
            let wind_b = q.inverse_transform_vector(&wind_w);
            let v_rel = velocity_of(x) - wind_b;
            let w = rates_of(x);
            let amp = [x[13], x[14], x[15], x[16]];
            let wrench = match mode {
                AeroMode::Instantaneous => aero.instantaneous_wrench(t, &amp, &v_rel, &w),
                AeroMode::CycleAveraged => aero.cycle_averaged_wrench(&amp, &v_rel, &w),
            };
            body.derivative(x, &q, &wind_b, &wrench, dx);
            for i in 0..4 {
                dx[13 + i] = if tau > 0.0 {
                    (cmd[i] - amp[i]) / tau
                } else {
                    0.0
                };
            }
        };

        let t0 = self.t;
        for k in 0..n {
            // Times from t0, not accumulated, so that sub-step grids of different
            // communication steps land on the same wingbeat phases.
            let t = t0 + f64::from(k) * h_int;
            x = rk4_step(&mut rhs, t, &x, h_int);
            normalize_quaternion(&mut x);
            if let Some(z_ground) = ground {
                apply_ground(&mut x, z_ground);
            }
        }
        if x.iter().any(|v| !v.is_finite()) {
            return Err(PhysicsError::Diverged { t: t0 });
        }
        self.state = BodyState::from_vec(&x);
        self.t = t0 + h;
        report.substeps = n;
        Ok(report)
    }

    pub fn outputs(&self) -> PlantOutputs {
        let s = &self.state;
        let (roll, pitch, yaw) = s.pose.euler();
        PlantOutputs {
            v_b: s.v_b.into(),
            w_b: s.w_b.into(),
            altitude: s.pose.altitude(),
            x: s.pose.x(),
            y: s.pose.y(),
            roll,
            pitch,
            yaw,
            amp_deg: s.amp.map(f64::to_degrees),
        }
    }

    /// s, simulated time since `new`.
    pub fn time(&self) -> f64 {
        self.t
    }

    pub fn params(&self) -> &PlantParams {
        &self.params
    }

    pub fn aero_mode(&self) -> AeroMode {
        self.mode
    }

    pub fn state(&self) -> &BodyState {
        &self.state
    }

    pub fn aero_model(&self) -> AeroModel {
        AeroModel::with_mean(&self.params, self.mean_factors)
    }

    /// Aerodynamic wrench (body frame) at the current state and time in the plant's mode,
    /// for the given world-frame wind.
    pub fn aero_wrench(&self, wind: [f64; 3]) -> Wrench {
        let aero = self.aero_model();
        let s = &self.state;
        let v_rel = s.v_b - s.pose.world_to_body(&Vector3::from(wind));
        match self.mode {
            AeroMode::Instantaneous => aero.instantaneous_wrench(self.t, &s.amp, &v_rel, &s.w_b),
            AeroMode::CycleAveraged => aero.cycle_averaged_wrench(&s.amp, &v_rel, &s.w_b),
        }
    }
}

fn check_finite(name: &'static str, values: &[f64]) -> Result<(), PhysicsError> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(PhysicsError::NonFiniteInput {
            name,
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}

fn normalize_quaternion(x: &mut StateVec) {
    let n = (x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6]).sqrt();
    for v in &mut x[3..7] {
        *v /= n;
    }
}

/// Inelastic, sticking ground: a vehicle pressed into the ground is put back on it and
/// stops; it lifts off as soon as its own motion points up.
fn apply_ground(x: &mut StateVec, z_ground: f64) {
    if x[2] <= z_ground {
        return;
    }
    x[2] = z_ground;
    let q = UnitQuaternion::new_normalize(quaternion_of(x));
    if q.transform_vector(&velocity_of(x)).z > 0.0 {
        x[7..13].fill(0.0);
    }
}

/// Amplitude (deg, all four wings equal) at which the cycle-averaged vertical force of the
/// vehicle at rest and level balances its weight (no payload):
/// Phi = (2 / omega) sqrt(m g / (4 k2 (<C_L sin^2> cos beta + <s C_D sin^2> sin beta))).
/// For omega = 2 pi f and constant pitch, it solves 4 (pi^2/4) rho C_L S R^2 r2^2 f^2 Phi^2
/// = m g. NaN if the wings cannot produce upward force. Not clamped to 90 deg.
pub fn hover_amplitude_cycle_averaged(params: &PlantParams) -> f64 {
    let aero = AeroModel::new(params);
    let beta = params.stroke_plane_inclination.to_radians();
    let g = aero.mean.lift * beta.cos() + aero.mean.drag * beta.sin();
    if g <= 0.0 || aero.k2 <= 0.0 {
        return f64::NAN;
    }
    let big_a = (params.mass * params.gravity / (4.0 * aero.k2 * g)).sqrt();
    (2.0 * big_a / aero.schedule.omega).to_degrees()
}
