//! Attitude hold shared by every altitude algorithm: PD on roll and pitch angle with body-rate
//! damping, and yaw-rate damping. Outputs are differential amplitudes (deg) for the
//! [`crate::mixer::Mixer`], signed so that a positive roll command rolls right, a positive
//! pitch command pitches up and a positive yaw command drives w_bz positive.

use serde::{Deserialize, Serialize};

use crate::knob::{knob, Knob};
use crate::signals::Measurement;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct AttitudeConfig {
    /// deg of differential amplitude per rad of roll.
    pub kp_roll: f64,
    /// deg per rad/s of w_bx.
    pub kd_roll: f64,
    /// deg per rad of pitch.
    pub kp_pitch: f64,
    /// deg per rad/s of w_by.
    pub kd_pitch: f64,
    /// deg per rad/s of w_bz.
    pub kd_yaw: f64,
    /// Bound on each differential command, deg.
    pub limit_deg: f64,
}

impl Default for AttitudeConfig {
    /// Placed by hand for a closed-loop natural frequency of about 8 rad/s on the default
    /// 40 g plant at hover (roll: about 38 rad/s^2 per deg of differential amplitude,
    /// pitch: about 10 rad/s^2 per deg), below the 0.05 s actuator lag's corner.
    fn default() -> Self {
        Self {
            kp_roll: 1.7,
            kd_roll: 0.35,
            kp_pitch: 6.0,
            kd_pitch: 1.2,
            kd_yaw: 2.0,
            limit_deg: 20.0,
        }
    }
}

/// The attitude hold's knobs: placed by hand (see [`AttitudeConfig::default`]), not tuned,
/// and not FMU parameters; `attitude.*` in JSON configurations and `key=value` edits.
#[rustfmt::skip]
pub const ATTITUDE_KNOBS: &[Knob] = &[
    knob!("kp_roll", attitude.kp_roll, "deg/rad", (0.0, 1e3), Fixed,
        "Attitude hold: differential amplitude per rad of roll"),
    knob!("kd_roll", attitude.kd_roll, "deg.s/rad", (0.0, 1e3), Fixed,
        "Attitude hold: differential amplitude per rad/s of roll rate (w_bx)"),
    knob!("kp_pitch", attitude.kp_pitch, "deg/rad", (0.0, 1e3), Fixed,
        "Attitude hold: differential amplitude per rad of pitch"),
    knob!("kd_pitch", attitude.kd_pitch, "deg.s/rad", (0.0, 1e3), Fixed,
        "Attitude hold: differential amplitude per rad/s of pitch rate (w_by)"),
    knob!("kd_yaw", attitude.kd_yaw, "deg.s/rad", (0.0, 1e3), Fixed,
        "Attitude hold: differential amplitude per rad/s of yaw rate (w_bz)"),
    knob!("limit", attitude.limit_deg, "deg", (0.0, 90.0), Fixed,
        "Attitude hold: bound on each differential command"),
];

/// (roll, pitch, yaw) differential commands, deg.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct AttitudeCommand {
    pub roll: f64,
    pub pitch: f64,
    pub yaw: f64,
}

/// Stateless apart from its configuration: the loops are PD and rate damping on measured
/// rates, so there is nothing to wind up or to learn.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct AttitudeHold {
    pub config: AttitudeConfig,
}

impl AttitudeHold {
    pub fn new(config: AttitudeConfig) -> Self {
        Self { config }
    }

    /// Holds level (roll = pitch = 0) and zero yaw rate.
    pub fn step(&self, meas: &Measurement) -> AttitudeCommand {
        let c = &self.config;
        let l = c.limit_deg;
        AttitudeCommand {
            roll: (-(c.kp_roll * meas.roll + c.kd_roll * meas.w_b[0])).clamp(-l, l),
            pitch: (-(c.kp_pitch * meas.pitch + c.kd_pitch * meas.w_b[1])).clamp(-l, l),
            yaw: (-c.kd_yaw * meas.w_b[2]).clamp(-l, l),
        }
    }
}
