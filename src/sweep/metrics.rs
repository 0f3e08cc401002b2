//! Tracking measures of one run, from its rows.

use crate::closed_loop::Row;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measures {
    pub rmse: f64,
    /// Integral of |e| dt, m.s.
    pub iae: f64,
    pub max_error: f64,
    /// Past the final reference, in the direction of the last change, m (0 when none).
    pub overshoot: f64,
    /// From the last reference change until |e| stays within 2 % of that change (at least
    /// 0.05 m), s; None when the run ends before it settles, or the reference never stops moving.
    pub settling_time: Option<f64>,
    /// Share of steps with a wing at the actuator limit.
    pub saturation_fraction: f64,
    /// Total variation of the wing commands per second of flight, deg/s: the mean over the
    /// four wings of sum |amp(k+1) - amp(k)| / T. A law that rings or passes noise to the
    /// wings shows here, where RMSE can reward it.
    pub command_tv: f64,
}

pub const AMPLITUDE_LIMIT: f64 = 90.0;

pub fn measure(rows: &[Row], h: f64) -> Measures {
    let n = rows.len().max(1) as f64;
    let rmse = crate::closed_loop::rmse(rows);
    let iae = rows.iter().map(|r| r.error().abs()).sum::<f64>() * h;
    let max_error = rows.iter().map(|r| r.error().abs()).fold(0.0, f64::max);
    let saturated = rows
        .iter()
        .filter(|r| r.amp.iter().any(|a| a.abs() >= AMPLITUDE_LIMIT - 1e-9))
        .count();
    // The last sample where the reference moved, and the size of that move (from the
    // vehicle's initial altitude when the reference never moves).
    let last_change = (1..rows.len())
        .rev()
        .find(|&k| (rows[k].reference - rows[k - 1].reference).abs() > 1e-9);
    let (start, before) = match last_change {
        Some(k) => (k, rows[k - 1].reference),
        None => (0, rows.first().map_or(0.0, |r| r.altitude)),
    };
    let (overshoot, settling_time) = match rows.last() {
        Some(last) if start + 1 < rows.len() => {
            let target = last.reference;
            let step = target - before;
            let sign = if step >= 0.0 { 1.0 } else { -1.0 };
            let overshoot = rows[start..]
                .iter()
                .map(|r| sign * (r.altitude - target))
                .fold(0.0, f64::max);
            let band = (0.02 * step.abs()).max(0.05);
            let settled_from = (start..rows.len())
                .rev()
                .find(|&k| rows[k].error().abs() > band)
                .map_or(start, |k| k + 1);
            let settling = (settled_from < rows.len()).then(|| (settled_from - start) as f64 * h);
            (overshoot, settling)
        }
        _ => (0.0, None),
    };
    let variation: f64 = rows
        .windows(2)
        .map(|w| {
            (0..4)
                .map(|i| (w[1].amp[i] - w[0].amp[i]).abs())
                .sum::<f64>()
                / 4.0
        })
        .sum();
    Measures {
        rmse,
        iae,
        max_error,
        overshoot,
        settling_time,
        saturation_fraction: saturated as f64 / n,
        command_tv: variation / (n * h),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows(reference: impl Fn(f64) -> f64, altitude: impl Fn(f64) -> f64) -> Vec<Row> {
        (0..1000)
            .map(|k| {
                let t = k as f64 * 0.01;
                Row {
                    t,
                    reference: reference(t),
                    altitude: altitude(t),
                    amp: [60.0; 4],
                    roll: 0.0,
                    pitch: 0.0,
                }
            })
            .collect()
    }

    #[test]
    fn a_step_response_is_measured() {
        // A first-order response to a 1 m step at 2 s, overshoot-free, time constant 0.5 s.
        let r = rows(
            |t| if t >= 2.0 { 1.0 } else { 0.0 },
            |t| {
                if t >= 2.0 {
                    1.0 - (-(t - 2.0) / 0.5).exp()
                } else {
                    0.0
                }
            },
        );
        let m = measure(&r, 0.01);
        assert!(m.overshoot.abs() < 1e-12);
        // Within 0.05 m after ln(20) * 0.5 = 1.50 s.
        assert!((m.settling_time.unwrap() - 1.5).abs() < 0.02, "{m:?}");
        assert!((m.iae - 0.5).abs() < 0.01, "{m:?}");
        assert!((m.max_error - 1.0).abs() < 0.03);
        assert_eq!(m.saturation_fraction, 0.0);
    }

    #[test]
    fn overshoot_and_saturation() {
        // A climb from 0 to a constant 2 m that overshoots by 0.3 m around t = 3 s.
        let climb =
            |t: f64| 2.0 * (1.0 - (-5.0 * t).exp()) + 0.3 * (-4.0 * (t - 3.0).powi(2)).exp();
        let r: Vec<Row> = rows(|_| 2.0, climb)
            .into_iter()
            .enumerate()
            .map(|(k, mut row)| {
                if k % 4 == 0 {
                    row.amp[1] = 90.0;
                }
                row
            })
            .collect();
        let m = measure(&r, 0.01);
        assert!((m.overshoot - 0.3).abs() < 1e-3, "{m:?}");
        assert!((m.saturation_fraction - 0.25).abs() < 1e-12);
    }

    #[test]
    fn command_total_variation_is_per_second_of_flight() {
        // Wing 1 alternates between 60 and 62 deg every step (0.01 s): 2 deg per step on one
        // wing of four is 0.5 deg per step, 50 deg/s (the first step has no predecessor).
        let r: Vec<Row> = rows(|_| 0.0, |_| 0.0)
            .into_iter()
            .enumerate()
            .map(|(k, mut row)| {
                row.amp[0] = if k % 2 == 0 { 60.0 } else { 62.0 };
                row
            })
            .collect();
        let m = measure(&r, 0.01);
        assert!((m.command_tv - 50.0 * 999.0 / 1000.0).abs() < 1e-9, "{m:?}");
        assert_eq!(measure(&rows(|_| 0.0, |_| 0.0), 0.01).command_tv, 0.0);
    }

    #[test]
    fn a_moving_reference_has_no_settling_time() {
        let m = measure(&rows(|t| t.sin(), |_| 0.0), 0.01);
        assert_eq!(m.settling_time, None);
    }
}
