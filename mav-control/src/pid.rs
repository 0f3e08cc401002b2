//! PID law: v = kp e_s + ki int(e_s) + kd de/dt, a net vertical acceleration (m/s^2; the
//! plumbing's output stage turns it into a collective), with conditional-integration
//! anti-windup and a bound on the integral term.

use serde::{Deserialize, Serialize};

use crate::knob::{knob, Knob};
use crate::laws::LawInput;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PidConfig {
    /// 1/s^2: (m/s^2) per m of (shaped) error.
    pub kp: f64,
    /// 1/s^3: (m/s^2) per m.s.
    pub ki: f64,
    /// 1/s: (m/s^2) per m/s of error rate.
    pub kd: f64,
    /// m/s^2, bound on |ki * integral|.
    pub integral_limit: f64,
}

impl Default for PidConfig {
    /// The tuner's starting point (placed by hand: about 4 rad/s closed-loop bandwidth on
    /// the double integrator); the shipped gains come from [`crate::tuned`].
    fn default() -> Self {
        Self {
            kp: 8.0,
            ki: 2.0,
            kd: 5.0,
            integral_limit: 5.0,
        }
    }
}

pub const PID_KNOBS: &[Knob] = &[
    knob!("kp", pid.kp, "1/s2", (> 0.0, 1e4), Log(0.5, 500.0),
        "PID proportional gain, (m/s2) of command per m of error"),
    knob!(
        "ki",
        pid.ki,
        "1/s3",
        (0.0, 1e5),
        Log(0.05, 500.0),
        "PID integral gain, (m/s2) per m.s of error"
    ),
    knob!("kd", pid.kd, "1/s", (> 0.0, 1e3), Log(0.3, 50.0),
        "PID derivative gain, (m/s2) per m/s of error rate"),
    knob!(
        "integral_limit",
        pid.integral_limit,
        "m/s2",
        (0.0, 100.0),
        Log(0.3, 20.0),
        "PID anti-windup: bound on the integral term"
    ),
];

impl PidConfig {
    /// kp / kd, 1/s: the decay rate of e on the surface kp e + kd de/dt = 0.
    pub fn closing_gain(&self) -> f64 {
        self.kp / self.kd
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

    /// The command (m/s^2, unclamped). While it is beyond `lo..hi` the integrator only moves
    /// in the direction that leaves the limit, so a long saturation leaves no wound-up state.
    pub fn update(&mut self, x: &LawInput) -> f64 {
        let c = &self.config;
        let e = x.e_shaped;
        let pd = c.kp * e + c.kd * x.de;
        let trial = self.integral + e * x.dt;
        let u_trial = pd + c.ki * trial;
        let pushes_out = (u_trial > x.hi && e > 0.0) || (u_trial < x.lo && e < 0.0);
        if !pushes_out {
            self.integral = trial;
        }
        if c.ki > 0.0 {
            let imax = c.integral_limit / c.ki;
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
