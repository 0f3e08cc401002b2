//! Maps (collective, roll, pitch, yaw) to the four flapping amplitudes, as the paper's
//! Table 1 pairs them: left-right difference rolls, front-rear pitches, the diagonals yaw.
//!
//! amp_1 (front-left)  = c + r + p + y
//! amp_2 (rear-left)   = c + r - p - y
//! amp_3 (front-right) = c - r + p - y
//! amp_4 (rear-right)  = c - r - p + y

use serde::{Deserialize, Serialize};

use crate::attitude::AttitudeCommand;

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mixer {
    /// Actuator range is [-limit, limit], deg.
    pub limit_deg: f64,
}

impl Default for Mixer {
    fn default() -> Self {
        Self { limit_deg: 90.0 }
    }
}

impl Mixer {
    /// Attitude has priority over altitude: when a wing would leave the range, the whole
    /// set is shifted back (giving up some collective) before the per-wing clamp, so a
    /// climb at full amplitude still keeps the differential that holds the vehicle level.
    pub fn mix(&self, collective: f64, att: &AttitudeCommand) -> [f64; 4] {
        let (r, p, y) = (att.roll, att.pitch, att.yaw);
        let mut amps = [
            collective + r + p + y,
            collective + r - p - y,
            collective - r + p - y,
            collective - r - p + y,
        ];
        let l = self.limit_deg;
        let hi = amps.iter().copied().fold(f64::MIN, f64::max);
        let lo = amps.iter().copied().fold(f64::MAX, f64::min);
        let shift = if hi > l {
            l - hi
        } else if lo < -l {
            -l - lo
        } else {
            0.0
        };
        for a in &mut amps {
            *a = (*a + shift).clamp(-l, l);
        }
        amps
    }
}
