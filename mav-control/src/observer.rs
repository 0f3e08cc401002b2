//! Vertical-velocity estimate for the fuzzy law: an extended state observer.
//!
//! A filtered derivative of a noisy altitude trades lag for noise: the time constant that
//! keeps sensor noise out of the actuator delays the rate by about that much, and a law that
//! brakes late on a braking curve needs the rate now. The observer uses what the controller
//! already knows, the acceleration it commanded through the lift law, and estimates the rest
//! (drag, lift-gain and trim errors, payload, actuator lag) as one lumped disturbance d:
//!   z' = v,  v' = a_cmd + d,  d' = 0,
//! corrected by the altitude innovation with all three observer poles at -w (the
//! bandwidth), discretised exactly for the communication step (see
//! [`VerticalObserver::update`]). A constant disturbance leaves no velocity error, which a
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

    /// Advances by `dt` with the acceleration `accel` the wings gave over the step and
    /// returns the vertical-velocity estimate, m/s. The first call primes the altitude.
    ///
    /// Discretised exactly for the step actually taken: the model z' = v, v' = a + d, d' = 0
    /// propagated over dt with a and d held, then corrected by the innovation at the new
    /// sample with the gains that put all three poles of the sampled error dynamics at
    /// p = exp(-w dt), the image of the continuous design's -w: l = (1 - p^3,
    /// 3 (1 - p)^2 (1 + p) / (2 dt), (1 - p)^3 / dt^2) (-> (3 w, 3 w^2, w^3) dt as dt -> 0).
    /// So the observer behaves the same at every communication step and is stable at all of
    /// them.
    pub fn update(&mut self, altitude: f64, accel: f64, dt: f64) -> f64 {
        let Some([z, v, d]) = self.state else {
            self.state = Some([altitude, 0.0, 0.0]);
            return 0.0;
        };
        if dt <= 0.0 {
            return v;
        }
        let a = accel + d;
        let (z, v) = (z + dt * (v + 0.5 * dt * a), v + dt * a);
        let p = (-self.bandwidth * dt).exp();
        let q = 1.0 - p;
        let eps = altitude - z;
        let state = [
            z + (1.0 - p * p * p) * eps,
            v + 1.5 * q * q * (1.0 + p) / dt * eps,
            d + q * q * q / (dt * dt) * eps,
        ];
        self.state = Some(state);
        state[1]
    }

    pub fn velocity(&self) -> f64 {
        self.state.map_or(0.0, |s| s[1])
    }

    /// The altitude and climb rate `horizon` seconds ahead if the wings give `accel` over it
    /// (with the estimated disturbance): where a command computed now starts to act when the
    /// master delivers it a step late. None before the first measurement.
    pub fn predict(&self, horizon: f64, accel: f64) -> Option<(f64, f64)> {
        let [z, v, d] = self.state?;
        let a = accel + d;
        Some((z + horizon * (v + 0.5 * horizon * a), v + horizon * a))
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
        // True motion z = 1.5 t^2: a = 3 m/s^2 of which the observer is told 5 (d = -2
        // unknown). The model is exact for held inputs, so at any step the estimates converge
        // as exp(-w t) (here e^-30 after 3 s).
        for dt in [0.002, 0.01, 0.05] {
            let mut o = VerticalObserver::new(10.0);
            let steps = (3.0 / dt) as usize;
            for k in 0..=steps {
                let t = k as f64 * dt;
                o.update(1.5 * t * t, 5.0, dt);
            }
            let t = steps as f64 * dt;
            assert!(
                (o.velocity() - 3.0 * t).abs() < 1e-6,
                "dt {dt}: {}",
                o.velocity()
            );
            assert!((o.disturbance() + 2.0).abs() < 1e-5, "dt {dt}");
            // Half a second ahead at the same acceleration.
            let (zp, vp) = o.predict(0.5, 5.0).unwrap();
            let ahead = t + 0.5;
            assert!((vp - 3.0 * ahead).abs() < 1e-5, "{vp}");
            assert!((zp - 1.5 * ahead * ahead).abs() < 1e-5, "{zp}");
        }
        assert_eq!(VerticalObserver::new(10.0).predict(0.5, 1.0), None);
    }

    #[test]
    fn the_sampled_error_dynamics_have_their_poles_at_the_image_of_the_bandwidth() {
        // With a wrong initial state and no further disturbance the estimation error decays
        // by exactly p^k times a polynomial in k of degree 2: over 20 steps at p = e^(-w h),
        // the error shrinks by about p^20 (within the polynomial's factor).
        let (w, dt) = (8.0, 0.05);
        let mut o = VerticalObserver::new(w);
        o.update(0.0, 0.0, dt);
        o.update(1.0, 0.0, dt); // a jump the model did not predict
        let first = o.velocity().abs();
        for _ in 0..40 {
            o.update(1.0, 0.0, dt);
        }
        let p = (-w * dt).exp();
        assert!(
            o.velocity().abs() < first * p.powi(40) * 40.0 * 40.0,
            "{}",
            o.velocity()
        );
        assert!(o.velocity().is_finite());
    }
}
