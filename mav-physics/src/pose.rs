//! Position and attitude of a body (NED world, FRD body), and their kinematics.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// Pose of the body: NED position and the body-to-world rotation.
/// Euler angles are aerospace ZYX (yaw, then pitch, then roll): roll positive = right wing
/// down, pitch positive = nose up, yaw positive = nose right (clockwise seen from above).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// m, NED world frame (x north, y east, z down).
    pub position: Vector3<f64>,
    /// Rotation taking body-frame vectors to the world frame.
    pub attitude: UnitQuaternion<f64>,
}

impl Default for Pose {
    fn default() -> Self {
        Self {
            position: Vector3::zeros(),
            attitude: UnitQuaternion::identity(),
        }
    }
}

impl Pose {
    /// `altitude` positive up; angles in rad.
    pub fn new(x: f64, y: f64, altitude: f64, roll: f64, pitch: f64, yaw: f64) -> Self {
        Self {
            position: Vector3::new(x, y, -altitude),
            attitude: UnitQuaternion::from_euler_angles(roll, pitch, yaw),
        }
    }

    pub fn x(&self) -> f64 {
        self.position.x
    }

    pub fn y(&self) -> f64 {
        self.position.y
    }

    /// m, positive up (= -z_NED).
    pub fn altitude(&self) -> f64 {
        -self.position.z
    }

    /// (roll, pitch, yaw), rad; pitch in [-pi/2, pi/2].
    pub fn euler(&self) -> (f64, f64, f64) {
        self.attitude.euler_angles()
    }

    pub fn body_to_world(&self, v_b: &Vector3<f64>) -> Vector3<f64> {
        self.attitude.transform_vector(v_b)
    }

    pub fn world_to_body(&self, v_w: &Vector3<f64>) -> Vector3<f64> {
        self.attitude.inverse_transform_vector(v_w)
    }

    /// Advances the pose by `h` seconds with body velocity `v_b` (m/s) and body rates `w_b`
    /// (rad/s) held constant: p' = R v_b, q' = q (0, w_b) / 2.
    ///
    /// With constant body rates the attitude ODE has the exact solution
    /// q(h) = q0 exp(w_b h / 2), and the position integral is Simpson's rule over the
    /// rotating velocity, which is what RK4 reduces to for this system. This is the same
    /// kinematics the plant integrates inside its RK4, so a model that predicts v_b and w_b
    /// per step reproduces the plant's pose bookkeeping.
    pub fn integrate(&mut self, v_b: [f64; 3], w_b: [f64; 3], h: f64) {
        let v = Vector3::from(v_b);
        let w = Vector3::from(w_b);
        let q0 = self.attitude;
        let q_mid = q0 * UnitQuaternion::from_scaled_axis(w * (0.5 * h));
        let q1 = q0 * UnitQuaternion::from_scaled_axis(w * h);
        let v_w =
            (q0.transform_vector(&v) + q_mid.transform_vector(&v) * 4.0 + q1.transform_vector(&v))
                / 6.0;
        self.position += v_w * h;
        self.attitude = q1;
    }
}

/// q' = q (0, w) / 2 on the raw quaternion, for integrators that renormalise afterwards.
pub(crate) fn quaternion_rate(q: &Quaternion<f64>, w: &Vector3<f64>) -> Quaternion<f64> {
    q * Quaternion::from_imag(*w) * 0.5
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euler_conventions() {
        // A right-wing-down roll must move the body y axis (right wing) towards +z (down).
        let p = Pose::new(0.0, 0.0, 0.0, 0.3, 0.0, 0.0);
        assert!(p.body_to_world(&Vector3::y()).z > 0.0);
        // Nose up: body x points towards -z (up).
        let p = Pose::new(0.0, 0.0, 0.0, 0.0, 0.3, 0.0);
        assert!(p.body_to_world(&Vector3::x()).z < 0.0);
        let (r, pi, y) = Pose::new(0.0, 0.0, 0.0, 0.1, -0.2, 0.3).euler();
        assert!((r - 0.1).abs() < 1e-12 && (pi + 0.2).abs() < 1e-12 && (y - 0.3).abs() < 1e-12);
    }

    #[test]
    fn integrate_constant_rate_circle() {
        // Forward at 1 m/s while yawing at 1 rad/s: a circle of radius 1 m.
        let mut p = Pose::default();
        let n = 1000;
        let h = std::f64::consts::PI / n as f64;
        for _ in 0..n {
            p.integrate([1.0, 0.0, 0.0], [0.0, 0.0, 1.0], h);
        }
        // measured 5.6e-14 (x), 4.6e-14 (y) and 2.2e-15 (yaw) at 640f6fa
        assert!(
            p.x().abs() < 1.7e-13 && (p.y() - 2.0).abs() < 1.4e-13,
            "{p:?}"
        );
        assert!((p.euler().2.abs() - std::f64::consts::PI).abs() < 7e-15);
        // Climb: body -z velocity with level attitude raises the altitude.
        let mut p = Pose::default();
        p.integrate([0.0, 0.0, -2.0], [0.0, 0.0, 0.0], 0.5);
        assert!((p.altitude() - 1.0).abs() < 1e-15);
    }
}
