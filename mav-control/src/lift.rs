//! The lift law the fuzzy law is linearised with.
//!
//! Vertical lift is proportional to a |a| for collective amplitude a and balances gravity
//! at the hover trim h, so at level attitude a collective a gives the thrust acceleration
//! g a |a| / h^2, and the net vertical acceleration g (a |a| / h^2 - 1). The fuzzy law
//! commands that net acceleration; [`LiftLaw::collective`] inverts the map. Only the trim
//! (already the controller's feedforward) and the shape a |a| (the plant's known structure)
//! enter, not any identified coefficient: a wrong trim or a changed lift gain is an error in
//! the loop gain and offset, which is what the adaptation learns.

use serde::{Deserialize, Serialize};

/// Standard gravity, m/s^2.
pub const GRAVITY: f64 = 9.80665;

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LiftLaw {
    /// Collective that hovers, deg.
    pub hover_deg: f64,
    /// Actuator range [-limit, limit], deg.
    pub limit_deg: f64,
}

impl LiftLaw {
    /// Net vertical acceleration range (lo < 0 < hi), m/s^2, for a collective limited to
    /// `limit_deg / tilt` (tilt >= 1 is the tilt compensation factor).
    pub fn acceleration_range(&self, tilt: f64) -> (f64, f64) {
        let r = self.limit_deg / (tilt * self.hover_deg);
        let q = r * r;
        (-GRAVITY * (q + 1.0), GRAVITY * (q - 1.0))
    }

    /// d(net acceleration) / d(collective) at the hover trim, (m/s^2) per deg: 2 g / hover.
    /// The linear output map divides by it, so a law's command means the same acceleration
    /// near hover on either plumbing.
    pub fn hover_slope(&self) -> f64 {
        2.0 * GRAVITY / self.hover_deg
    }

    /// The collective (deg, before tilt compensation) that gives net acceleration `accel`.
    pub fn collective(&self, accel: f64) -> f64 {
        let q = 1.0 + accel / GRAVITY;
        self.hover_deg * q.signum() * q.abs().sqrt()
    }
}
