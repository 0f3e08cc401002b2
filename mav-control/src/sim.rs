//! Closed-loop simulation: the plant interface the tuner and the tests drive, a vertical
//! surrogate plant, and the run loop with optional sensor noise.

use serde::{Deserialize, Serialize};

use crate::controller::AltitudeController;
use crate::reference::Reference;
use crate::signals::{Command, Measurement};
use fuzzy::SplitMix64;

/// A plant the controller can fly: read the sensors, apply four amplitudes for dt.
pub trait ControlledPlant {
    fn measure(&self) -> Measurement;
    fn actuate(&mut self, amp_deg: [f64; 4], dt: f64);
}

/// Vertical-only stand-in for the MAV: z'' = g (gain <a|a|> / a_hover^2 - 1) - drag z', the
/// amplitudes lagging the commands by a first-order actuator, attitude always level. Same
/// lift law (~ a |a|, sign known) as the physics plant's cycle-averaged mode.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VerticalSurrogate {
    pub hover_amplitude_deg: f64,
    /// Lift multiplier: 1 nominal, < 1 a heavier vehicle or weaker wings.
    pub gain: f64,
    pub gravity: f64,
    /// 1/s, linear vertical damping. The default 2.5 is what the physics plant shows near
    /// hover (terminal climb rate after a +5 deg step: 0.67 m/s for 1.70 m/s^2), almost
    /// all of it the flapping counter-force rather than body drag.
    pub drag: f64,
    /// s, actuator lag.
    pub actuator_tau: f64,
    /// Altitude of an inelastic floor, if any.
    pub ground: Option<f64>,
    pub altitude: f64,
    pub velocity: f64,
    pub amp_deg: [f64; 4],
}

impl Default for VerticalSurrogate {
    fn default() -> Self {
        Self {
            hover_amplitude_deg: crate::controller::DEFAULT_HOVER_AMPLITUDE_DEG,
            gain: 1.0,
            gravity: 9.80665,
            drag: 2.5,
            actuator_tau: 0.05,
            ground: None,
            altitude: 0.0,
            velocity: 0.0,
            amp_deg: [0.0; 4],
        }
    }
}

impl VerticalSurrogate {
    pub fn acceleration(&self) -> f64 {
        let h2 = self.hover_amplitude_deg * self.hover_amplitude_deg;
        let lift: f64 = self.amp_deg.iter().map(|a| a * a.abs()).sum::<f64>() / (4.0 * h2);
        self.gravity * (self.gain * lift - 1.0) - self.drag * self.velocity
    }
}

impl ControlledPlant for VerticalSurrogate {
    fn measure(&self) -> Measurement {
        Measurement {
            altitude: self.altitude,
            ..Measurement::default()
        }
    }

    fn actuate(&mut self, amp_deg: [f64; 4], dt: f64) {
        const SUB: usize = 4;
        let h = dt / SUB as f64;
        for _ in 0..SUB {
            let k = h / (self.actuator_tau + h);
            for (a, c) in self.amp_deg.iter_mut().zip(amp_deg) {
                *a += k * (c.clamp(-90.0, 90.0) - *a);
            }
            self.velocity += h * self.acceleration();
            self.altitude += h * self.velocity;
            if let Some(g) = self.ground {
                if self.altitude < g {
                    self.altitude = g;
                    self.velocity = self.velocity.max(0.0);
                }
            }
        }
    }
}

/// White Gaussian noise added to what the controller sees.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensorNoise {
    pub seed: u64,
    /// m.
    pub altitude: f64,
    /// rad.
    pub angle: f64,
    /// rad/s.
    pub rate: f64,
}

/// Summary of one closed-loop run. Errors are the true (noise-free) z_ref - z.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunStats {
    pub rmse: f64,
    pub max_abs_error: f64,
    /// RMSE over the last quarter of the run (after settling).
    pub rmse_last_quarter: f64,
    pub final_error: f64,
    pub max_abs_roll: f64,
    pub max_abs_pitch: f64,
    pub saturated_steps: usize,
    /// Mean |d collective / dt|, deg/s: actuator activity, mostly noise passed through.
    pub mean_abs_slew: f64,
    pub steps: usize,
    /// False if the run produced a non-finite state.
    pub finite: bool,
}

/// Flies `controller` on `plant` along `reference` for `duration` s at step `dt`. At each
/// sample t_k the error is recorded, then the command computed from (noisy) sensors is
/// held over [t_k, t_k + dt). `observe` sees every (t, measurement, reference, command).
pub fn run<P, F>(
    controller: &mut AltitudeController,
    plant: &mut P,
    reference: &Reference,
    duration: f64,
    dt: f64,
    noise: Option<SensorNoise>,
    mut observe: F,
) -> RunStats
where
    P: ControlledPlant,
    F: FnMut(f64, &Measurement, f64, &Command),
{
    let steps = (duration / dt).round() as usize;
    let mut rng = noise.map(|n| SplitMix64::new(n.seed));
    let mut stats = RunStats {
        steps,
        finite: true,
        ..RunStats::default()
    };
    let (mut sum2, mut sum2_tail, mut n_tail) = (0.0, 0.0, 0usize);
    let tail_start = steps - steps / 4;
    let mut last_collective: Option<f64> = None;
    let mut slew_sum = 0.0;
    for k in 0..steps {
        let t = k as f64 * dt;
        let truth = plant.measure();
        let r = reference.value(t);
        let e = r - truth.altitude;
        if !e.is_finite() {
            stats.finite = false;
            break;
        }
        sum2 += e * e;
        if k >= tail_start {
            sum2_tail += e * e;
            n_tail += 1;
        }
        stats.max_abs_error = stats.max_abs_error.max(e.abs());
        stats.max_abs_roll = stats.max_abs_roll.max(truth.roll.abs());
        stats.max_abs_pitch = stats.max_abs_pitch.max(truth.pitch.abs());
        stats.final_error = e;
        let mut meas = truth;
        if let (Some(rng), Some(n)) = (rng.as_mut(), noise) {
            meas.altitude += n.altitude * rng.normal();
            meas.roll += n.angle * rng.normal();
            meas.pitch += n.angle * rng.normal();
            for w in &mut meas.w_b {
                *w += n.rate * rng.normal();
            }
        }
        let cmd = controller.step(&meas, r, dt);
        if cmd.saturated {
            stats.saturated_steps += 1;
        }
        if let Some(prev) = last_collective {
            slew_sum += (cmd.collective_deg - prev).abs() / dt;
        }
        last_collective = Some(cmd.collective_deg);
        observe(t, &truth, r, &cmd);
        plant.actuate(cmd.amp_deg, dt);
    }
    let n = steps.max(1) as f64;
    stats.mean_abs_slew = slew_sum / (steps.max(2) - 1) as f64;
    stats.rmse = if stats.finite {
        (sum2 / n).sqrt()
    } else {
        f64::INFINITY
    };
    stats.rmse_last_quarter = if stats.finite {
        (sum2_tail / n_tail.max(1) as f64).sqrt()
    } else {
        f64::INFINITY
    };
    stats
}
