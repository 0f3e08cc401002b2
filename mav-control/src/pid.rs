//! PID altitude law (algorithm 1): u = kp e + ki int(e) + kd de/dt on the filtered error
//! rate, with conditional-integration anti-windup.

use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PidConfig {
    /// deg per m.
    pub kp: f64,
    /// deg per (m s).
    pub ki: f64,
    /// deg per (m/s).
    pub kd: f64,
    /// Bound on |ki * integral|, deg: the integrator only has to cover trim errors, so it
    /// never needs the whole actuator range.
    pub integral_limit_deg: f64,
    /// s, time constant of the error-rate filter.
    pub derivative_time_constant: f64,
}

impl Default for PidConfig {
    /// Tuned by `cargo run --release -p mav-control --example tune -- 3000 1,2,3,2024` (see
    /// `tuning`: per seed 3000 closed-loop evaluations of the training set on the
    /// cycle-averaged physics plant and the identified model, coupled as the FMUs are, never
    /// the paper's references); seed 2024 kept, training cost 0.5402 m (the refinement finds
    /// no better point).
    fn default() -> Self {
        Self {
            kp: 42.68788104514949,
            ki: 170.7223378632324,
            kd: 14.478508945728725,
            integral_limit_deg: 3.3634225953131516,
            derivative_time_constant: 0.229964710181117,
        }
    }
}

impl PidConfig {
    pub fn validate(&self) -> Result<(), String> {
        for (name, v) in [
            ("pid.kp", self.kp),
            ("pid.ki", self.ki),
            ("pid.kd", self.kd),
            ("pid.integral_limit_deg", self.integral_limit_deg),
            (
                "pid.derivative_time_constant",
                self.derivative_time_constant,
            ),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{name} must be finite and >= 0, got {v}"));
            }
        }
        Ok(())
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pid {
    pub config: PidConfig,
    integral: f64,
}

impl Pid {
    pub fn new(config: PidConfig) -> Self {
        Self {
            config,
            integral: 0.0,
        }
    }

    /// Output increment over trim (deg, unclamped) for error `e`, filtered rate `de`.
    /// `lo..hi` is the increment range the actuator can realise; while the output is pinned
    /// at a limit the integrator only moves in the direction that leaves it, so a long
    /// saturation leaves no wound-up state behind.
    pub fn update(&mut self, e: f64, de: f64, dt: f64, lo: f64, hi: f64) -> f64 {
        let c = &self.config;
        let pd = c.kp * e + c.kd * de;
        let trial = self.integral + e * dt;
        let u_trial = pd + c.ki * trial;
        let pushes_out = (u_trial > hi && e > 0.0) || (u_trial < lo && e < 0.0);
        if !pushes_out {
            self.integral = trial;
        }
        if c.ki > 0.0 {
            let imax = c.integral_limit_deg / c.ki;
            self.integral = self.integral.clamp(-imax, imax);
        } else {
            self.integral = 0.0;
        }
        pd + c.ki * self.integral
    }

    /// Integral of the error, m s.
    pub fn integral(&self) -> f64 {
        self.integral
    }

    pub fn reset(&mut self) {
        self.integral = 0.0;
    }
}
