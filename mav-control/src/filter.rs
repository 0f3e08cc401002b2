//! Filtered differentiation of the altitude error.

use serde::{Deserialize, Serialize};

/// de/dt by a backward difference through a first-order low-pass (time constant `tau`),
/// discretised by backward Euler so it is stable for every dt. The first sample after a
/// reset only primes the filter (rate 0) instead of differentiating against a stale value.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DerivativeFilter {
    pub tau: f64,
    last_input: Option<f64>,
    rate: f64,
}

impl DerivativeFilter {
    pub fn new(tau: f64) -> Self {
        Self {
            tau,
            last_input: None,
            rate: 0.0,
        }
    }

    pub fn update(&mut self, x: f64, dt: f64) -> f64 {
        if let Some(prev) = self.last_input {
            if dt > 0.0 {
                let raw = (x - prev) / dt;
                self.rate += dt / (self.tau + dt) * (raw - self.rate);
            }
        }
        self.last_input = Some(x);
        self.rate
    }

    pub fn rate(&self) -> f64 {
        self.rate
    }

    pub fn reset(&mut self) {
        self.last_input = None;
        self.rate = 0.0;
    }
}
