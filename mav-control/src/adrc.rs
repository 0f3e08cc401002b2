//! Linear active disturbance rejection control (Gao 2003): an extended state observer of the
//! altitude, z'' = b0 v + d with the lumped disturbance d as a third state, and a PD law on
//! its estimates that cancels d:
//!   v = (w_c^2 e_s + 2 w_c (r' - z2_hat) - d_hat) / b0,
//! the bandwidth parameterisation: controller gains kp = w_c^2, kd = 2 w_c (closed-loop poles
//! both at -w_c on the double integrator), observer gains (3 w_o, 3 w_o^2, w_o^3) (all three
//! observer poles at -w_o). b0 is the assumed gain from the command to the acceleration; the
//! plumbing's output stage makes the true gain about 1, so b0 = 1 is nominal and the tuner
//! searches around it.
//!
//! The observer is part of the law. On a plumbing whose measurement stage is an extended
//! state observer (the shared one) ADRC uses that stage's estimates, with b0 = 1 (the
//! lift-law inversion makes the gain about 1) and the stage's prediction over the
//! coupling delay; on the plain plumbing it runs its own, of bandwidth `observer_bandwidth`
//! and gain `b0` (see [`crate::stages::Stages::reads_measurement`]). e_s is the plumbing's
//! demand-shaped error either way. The observer is told the command through the actuator
//! lag, as the stage's is.

use serde::{Deserialize, Serialize};

use crate::knob::{knob, Knob};
use crate::laws::LawInput;
use crate::observer::VerticalObserver;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct AdrcConfig {
    /// rad/s, controller bandwidth w_c.
    pub controller_bandwidth: f64,
    /// rad/s, observer bandwidth w_o.
    pub observer_bandwidth: f64,
    /// Assumed command-to-acceleration gain.
    pub b0: f64,
}

impl Default for AdrcConfig {
    /// The tuner's starting point (the usual w_o = 3-5 w_c); the shipped values come from
    /// [`crate::tuned`].
    fn default() -> Self {
        Self {
            controller_bandwidth: 3.0,
            observer_bandwidth: 12.0,
            b0: 1.0,
        }
    }
}

pub const ADRC_KNOBS: &[Knob] = &[
    knob!("controller_bandwidth", adrc.controller_bandwidth, "rad/s", (> 0.0, 1e3), Log(0.5, 30.0),
        "ADRC controller bandwidth w_c: both closed-loop poles at -w_c"),
];

/// ADRC's own observer, where the plumbing has none.
pub const ADRC_OBSERVER_KNOBS: &[Knob] = &[
    knob!("observer_bandwidth", adrc.observer_bandwidth, "rad/s", (> 0.0, 1e3), Log(2.0, 100.0),
        "ADRC extended state observer bandwidth w_o: all three observer poles at -w_o"),
    knob!("b0", adrc.b0, "", (> 0.0, 100.0), Log(0.3, 3.0),
        "ADRC assumed gain from the command to the vertical acceleration"),
];

impl AdrcConfig {
    /// kp / kd = w_c / 2, 1/s.
    pub fn closing_gain(&self) -> f64 {
        0.5 * self.controller_bandwidth
    }

    /// dv / d(de/dt) = 2 w_c (divided by b0 with its own observer), 1/s.
    pub fn loop_gain(&self) -> f64 {
        2.0 * self.controller_bandwidth / self.b0
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Adrc {
    pub config: AdrcConfig,
    eso: VerticalObserver,
}

impl Adrc {
    pub fn new(config: AdrcConfig) -> Self {
        Self {
            eso: VerticalObserver::new(config.observer_bandwidth),
            config,
        }
    }

    /// The command, m/s^2 (unclamped).
    pub fn update(&mut self, x: &LawInput) -> f64 {
        let c = &self.config;
        let wc = c.controller_bandwidth;
        if let Some(d) = x.disturbance {
            return wc * wc * x.e_shaped + 2.0 * wc * x.de - d;
        }
        let v_hat = self.eso.update(x.altitude, c.b0 * x.applied, x.dt);
        let u0 = wc * wc * x.e_shaped + 2.0 * wc * (x.reference_rate - v_hat);
        (u0 - self.eso.disturbance()) / c.b0
    }

    /// The observer's estimates (altitude rate, disturbance).
    pub fn estimates(&self) -> (f64, f64) {
        (self.eso.velocity(), self.eso.disturbance())
    }

    pub fn reset(&mut self) {
        self.eso.reset();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The largest deviation of a unit-step response on z'' = u + d (d constant, unknown)
    /// from the designed closed loop (s + w_c)^2, 1 - (1 + w_c t) e^(-w_c t), once the
    /// observer of bandwidth `wo` has found d; and its final disturbance estimate.
    fn step_deviation(wc: f64, wo: f64, d: f64) -> (f64, f64) {
        let mut adrc = Adrc::new(AdrcConfig {
            controller_bandwidth: wc,
            observer_bandwidth: wo,
            b0: 1.0,
        });
        let (dt, step_at) = (0.0005, 1.0);
        let (mut z, mut v, mut applied) = (0.0, 0.0, 0.0);
        let mut worst: f64 = 0.0;
        for k in 0..10_000 {
            let t = k as f64 * dt;
            let r = if t >= step_at { 1.0 } else { 0.0 };
            let x = LawInput {
                e: r - z,
                e_shaped: r - z,
                altitude: z,
                applied,
                dt,
                lo: f64::NEG_INFINITY,
                hi: f64::INFINITY,
                ..LawInput::default()
            };
            let u = adrc.update(&x);
            applied = u;
            if t >= step_at {
                let s = t - step_at;
                let ideal = 1.0 - (1.0 + wc * s) * (-wc * s).exp();
                worst = worst.max((z - ideal).abs());
            }
            v += dt * (u + d);
            z += dt * v;
        }
        (worst, adrc.estimates().1)
    }

    #[test]
    fn on_a_double_integrator_the_response_tends_to_the_designed_poles_as_the_observer_speeds_up() {
        // Measured: 0.049, 0.022, 0.0107 at w_o = 15, 30, 60 w_c: the observer's lag is the
        // only departure from the design, and it shrinks about as w_c / w_o.
        let (d, wc) = (-3.0, 2.0);
        let deviations: Vec<f64> = [30.0, 60.0, 120.0]
            .iter()
            .map(|&wo| {
                let (worst, d_hat) = step_deviation(wc, wo, d);
                assert!(
                    (d_hat - d).abs() < 1e-3,
                    "w_o {wo}: disturbance estimate {d_hat}"
                );
                worst
            })
            .collect();
        assert!(deviations[2] < 0.015, "{deviations:?}");
        for w in deviations.windows(2) {
            assert!(w[1] < 0.6 * w[0], "{deviations:?}");
        }
    }
}
