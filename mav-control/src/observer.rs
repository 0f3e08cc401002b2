//! Vertical-velocity estimate for the fuzzy law: an extended state observer.
//!
//! A filtered derivative of a noisy altitude trades lag for noise: the time constant that
//! keeps sensor noise out of the actuator delays the rate by about that much, and a law that
//! brakes late on a braking curve needs the rate now. The observer uses what the controller
//! already knows, the acceleration it commanded through the lift law, and estimates the rest
//! (drag, lift-gain and trim errors, payload, actuator lag) as one lumped disturbance d:
//!   z' = v,  v' = a_cmd + d,  d' = 0,
//! corrected by the altitude innovation with gains (3 w, 3 w^2, w^3), all three observer
//! poles at -w (the bandwidth). A constant disturbance leaves no velocity error, which a
//! two-state observer would have. The estimate only feeds the rate input: the disturbance is
//! not fed forward, so correcting offsets stays the job of the adaptation.

use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct VerticalObserver {
    /// rad/s.
    pub bandwidth: f64,
    /// (altitude, velocity, disturbance) once primed by the first measurement.
    state: Option<[f64; 3]>,
}

impl VerticalObserver {
    pub fn new(bandwidth: f64) -> Self {
        Self {
            bandwidth,
            state: None,
        }
    }

    /// Advances by `dt` with the acceleration `accel` commanded over the last step and
    /// returns the vertical-velocity estimate, m/s. The first call primes the altitude.
    pub fn update(&mut self, altitude: f64, accel: f64, dt: f64) -> f64 {
        let Some([z, v, d]) = self.state else {
            self.state = Some([altitude, 0.0, 0.0]);
            return 0.0;
        };
        let w = self.bandwidth;
        // Sub-steps keep forward Euler well inside its stability region for any bandwidth
        // the configuration allows (w h <= 0.1).
        let n = ((w * dt / 0.1).ceil() as usize).max(1);
        let h = dt / n as f64;
        let (mut z, mut v, mut d) = (z, v, d);
        for _ in 0..n {
            let eps = altitude - z;
            z += h * (v + 3.0 * w * eps);
            v += h * (accel + d + 3.0 * w * w * eps);
            d += h * (w * w * w * eps);
        }
        self.state = Some([z, v, d]);
        v
    }

    pub fn velocity(&self) -> f64 {
        self.state.map_or(0.0, |s| s[1])
    }

    /// The lumped disturbance estimate d, m/s^2.
    pub fn disturbance(&self) -> f64 {
        self.state.map_or(0.0, |s| s[2])
    }

    pub fn reset(&mut self) {
        self.state = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tracks_a_constant_acceleration_climb_with_an_unknown_disturbance() {
        // True motion: a = 3 m/s^2 of which the observer is told only 5 (d = -2 unknown).
        let mut o = VerticalObserver::new(10.0);
        let (mut z, mut v) = (0.0, 0.0);
        let dt = 0.01;
        for _ in 0..300 {
            o.update(z, 5.0, dt);
            v += 3.0 * dt;
            z += v * dt;
        }
        assert!((o.velocity() - v).abs() < 0.05, "{} vs {v}", o.velocity());
    }
}
