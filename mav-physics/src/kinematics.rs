//! Wing kinematics (paper eqs. 1-2) and wing placement on the body.

use nalgebra::Vector3;

use crate::params::PlantParams;

/// Index of each wing in the `[f64; 4]` arrays: the paper's actuators 1-4 in order.
pub const FRONT_LEFT: usize = 0;
pub const REAR_LEFT: usize = 1;
pub const FRONT_RIGHT: usize = 2;
pub const REAR_RIGHT: usize = 3;

/// Flapping and pitching schedule shared by all four wings (the paper: "all the four wings
/// follow the same flapping profile"); only the amplitude differs per wing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Schedule {
    /// rad/s, omega = k pi f.
    pub omega: f64,
    pub alpha_mean: f64,
    pub alpha_amplitude: f64,
    pub alpha_phase: f64,
}

impl Schedule {
    pub fn new(p: &PlantParams) -> Self {
        Self {
            omega: p.flap_omega_factor * std::f64::consts::PI * p.flap_frequency,
            alpha_mean: p.alpha_mean.to_radians(),
            alpha_amplitude: p.alpha_amplitude.to_radians(),
            alpha_phase: p.alpha_phase.to_radians(),
        }
    }

    /// Stroke phase theta = omega t, rad.
    pub fn phase(&self, t: f64) -> f64 {
        self.omega * t
    }

    /// Flapping angle phi = (Phi/2) cos(theta), rad; positive = wing swept forward.
    /// `amp` is the signed peak-to-peak amplitude in rad.
    pub fn flap_angle(&self, amp: f64, t: f64) -> f64 {
        0.5 * amp * self.phase(t).cos()
    }

    /// d phi/dt at constant amplitude, rad/s. The actuator lag changes the amplitude slowly
    /// against the wingbeat, so its own rate is left out.
    pub fn flap_rate(&self, amp: f64, t: f64) -> f64 {
        -0.5 * amp * self.omega * self.phase(t).sin()
    }

    /// Geometric angle of attack alpha = alpha_ma - alpha_0 sin(theta + psi), rad, measured
    /// from the direction of stroke: the wing flips at each stroke reversal so that its
    /// leading edge leads and the lift points away from the stroke plane's lower side.
    pub fn angle_of_attack_at_phase(&self, theta: f64) -> f64 {
        if self.alpha_amplitude == 0.0 {
            self.alpha_mean
        } else {
            self.alpha_mean - self.alpha_amplitude * (theta + self.alpha_phase).sin()
        }
    }
}

/// Where the wings act and along which axes they stroke, in body FRD.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WingGeometry {
    /// Centre of pressure of each wing relative to the CG, m.
    pub cop: [Vector3<f64>; 4],
    /// Unit stroke direction (positive flap rate moves the wing this way): body x tilted
    /// down by the stroke-plane inclination.
    pub e_stroke: Vector3<f64>,
    /// Unit stroke-plane normal on the lift side: body -z (up) tilted forward.
    pub e_normal: Vector3<f64>,
}

impl WingGeometry {
    pub fn new(p: &PlantParams) -> Self {
        let (sb, cb) = p.stroke_plane_inclination.to_radians().sin_cos();
        let (xf, xr, y, z) = (p.cop_x_front, p.cop_x_rear, p.cop_y, p.cop_z);
        let mut cop = [Vector3::zeros(); 4];
        cop[FRONT_LEFT] = Vector3::new(xf, -y, z);
        cop[REAR_LEFT] = Vector3::new(xr, -y, z);
        cop[FRONT_RIGHT] = Vector3::new(xf, y, z);
        cop[REAR_RIGHT] = Vector3::new(xr, y, z);
        Self {
            cop,
            e_stroke: Vector3::new(cb, 0.0, sb),
            e_normal: Vector3::new(sb, 0.0, -cb),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flap_rate_is_derivative_of_flap_angle() {
        let s = Schedule::new(&PlantParams::default());
        let (amp, t, d) = (1.0, 0.0123, 1e-7);
        let fd = (s.flap_angle(amp, t + d) - s.flap_angle(amp, t - d)) / (2.0 * d);
        // measured 1.9e-11 omega at 640f6fa
        assert!((fd - s.flap_rate(amp, t)).abs() < 6e-11 * s.omega);
    }

    #[test]
    fn stroke_axes_are_orthonormal() {
        let p = PlantParams {
            stroke_plane_inclination: 30.0,
            ..PlantParams::default()
        };
        let g = WingGeometry::new(&p);
        assert!((g.e_stroke.norm() - 1.0).abs() < 1e-15);
        assert!((g.e_normal.norm() - 1.0).abs() < 1e-15);
        assert!(g.e_stroke.dot(&g.e_normal).abs() < 1e-15);
    }
}
