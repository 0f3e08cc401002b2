//! What the controller reads and writes each step.

use serde::{Deserialize, Serialize};

/// Sensor values the controller consumes. Angles in rad, rates in rad/s (FRD body frame),
/// altitude in m (positive up), matching `mav-physics` outputs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Measurement {
    pub altitude: f64,
    /// Positive = right wing down.
    pub roll: f64,
    /// Positive = nose up.
    pub pitch: f64,
    /// Body rates (w_bx, w_by, w_bz).
    pub w_b: [f64; 3],
}

/// Actuator commands and the altitude loop's internal signals.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Command {
    /// Flapping amplitudes of wings 1..4 (front-left, rear-left, front-right, rear-right), deg,
    /// always within the actuator range.
    pub amp_deg: [f64; 4],
    /// Collective amplitude after trim, tilt compensation and clamping, deg.
    pub collective_deg: f64,
    /// e = z_ref - z, m.
    pub error: f64,
    /// Filtered de/dt, m/s.
    pub error_rate: f64,
    /// True when the altitude law's output was clipped this step.
    pub saturated: bool,
}
