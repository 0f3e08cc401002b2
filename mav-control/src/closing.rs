//! The closing-speed demand of the fuzzy law's first input.
//!
//! Altitude responds to thrust through a double integrator whose acceleration is bounded
//! (see [`crate::lift`]), so the fastest approach to a target that still stops on it flies
//! at the largest speed from which the vehicle can brake in the remaining distance:
//! v = sqrt(2 a |e|). The demand f(e) follows that braking curve far from the target and is
//! linear, k e, near it, where a curve with infinite slope would chatter on sensor noise.
//! The two pieces join with equal value and slope at |e| = a / k^2 (the square-root
//! controller of multirotor autopilots). The braking deceleration a is a fraction of what
//! the actuator has in the braking direction: climbing (e > 0) brakes with the downward
//! authority, descending with the upward one, which is much smaller (lift ~ a |a| cannot
//! exceed about 2.25 g at full amplitude, and gravity always pulls down).
//!
//! The fuzzy law sees x_e = rate_scale f(e) and x_r = rate_scale de/dt, so its PD-like
//! surface commands an acceleration proportional to f(e) + de/dt: the closing speed -de/dt
//! is driven to the demand, and on the sliding surface s = de/dt + f(e) = 0 the error
//! decays as exp(-k t) near the target and follows the braking curve far from it.

use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClosingCurve {
    /// 1/s, slope near the target.
    pub gain: f64,
    /// m/s^2, braking deceleration planned for a climb (e > 0).
    pub brake_climbing: f64,
    /// m/s^2, braking deceleration planned for a descent (e < 0).
    pub brake_descending: f64,
}

impl ClosingCurve {
    /// f(e) = gain e everywhere (no braking limit: the plain plumbing's demand). The largest
    /// finite deceleration stands for none, so the curve serialises (JSON has no infinity).
    pub fn linear(gain: f64) -> ClosingCurve {
        ClosingCurve {
            gain,
            brake_climbing: f64::MAX,
            brake_descending: f64::MAX,
        }
    }

    /// Closing speed demanded at error `e`, m/s, with the sign of e.
    pub fn demand(&self, e: f64) -> f64 {
        let a = if e >= 0.0 {
            self.brake_climbing
        } else {
            self.brake_descending
        };
        let k = self.gain;
        let linear = a / (k * k);
        let d = e.abs();
        let v = if d <= linear {
            k * d
        } else {
            (2.0 * a * (d - 0.5 * linear)).sqrt()
        };
        v.copysign(e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_near_zero_square_root_far_and_continuous_with_slope() {
        let c = ClosingCurve {
            gain: 2.0,
            brake_climbing: 20.0,
            brake_descending: 5.0,
        };
        assert!((c.demand(0.1) - 0.2).abs() < 1e-12);
        assert!((c.demand(-0.1) + 0.2).abs() < 1e-12);
        for (a, sign) in [(20.0, 1.0), (5.0, -1.0)] {
            let knee = a / 4.0 * sign;
            let h = 1e-7 * sign;
            let below = c.demand(knee - h);
            let above = c.demand(knee + h);
            assert!((above - below).abs() < 1e-6);
            let slope = (c.demand(knee + 2.0 * h) - c.demand(knee + h)) / h;
            assert!((slope - 2.0).abs() < 1e-4, "slope {slope}");
        }
        // Far away: v^2 = 2 a (d - a / 2 k^2).
        let v = c.demand(30.0);
        assert!((v * v - 2.0 * 20.0 * (30.0 - 2.5)).abs() < 1e-9);
        assert!(
            c.demand(-30.0) > -c.demand(30.0),
            "descents brake on less authority"
        );
        let l = ClosingCurve::linear(2.0);
        assert_eq!(l.demand(1e6), 2e6);
        assert_eq!(l.demand(-0.25), -0.5);
    }
}
