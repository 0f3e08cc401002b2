//! 6-DOF rigid-body equations in body axes, and the RK4 state layout.
//!
//! m (v' + w x v) = F_aero + m R^T g - C_v (v - wind_b)
//! J w' + w x J w = M_aero - C_w w
//!
//! with diagonal J, C_v, C_w (the vehicle is left/right and nearly fore/aft symmetric).

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::aero::Wrench;
use crate::params::PlantParams;
use crate::pose::{quaternion_rate, Pose};

/// Length of the flat state vector: position 3, quaternion 4 (w, i, j, k), body velocity 3,
/// body rates 3, amplitude states 4.
pub(crate) const N_STATE: usize = 17;
pub(crate) type StateVec = [f64; N_STATE];

/// Continuous state of the plant.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BodyState {
    pub pose: Pose,
    /// m/s, body frame (FRD), relative to the ground.
    pub v_b: Vector3<f64>,
    /// rad/s, body frame.
    pub w_b: Vector3<f64>,
    /// rad, lagged (actual) signed peak-to-peak amplitude of each wing.
    pub amp: [f64; 4],
}

impl BodyState {
    pub(crate) fn to_vec(self) -> StateVec {
        let p = &self.pose.position;
        let q = self.pose.attitude.quaternion();
        let (v, w, a) = (&self.v_b, &self.w_b, &self.amp);
        [
            p.x, p.y, p.z, q.w, q.i, q.j, q.k, v.x, v.y, v.z, w.x, w.y, w.z, a[0], a[1], a[2], a[3],
        ]
    }

    pub(crate) fn from_vec(x: &StateVec) -> Self {
        Self {
            pose: Pose {
                position: Vector3::new(x[0], x[1], x[2]),
                attitude: UnitQuaternion::new_normalize(Quaternion::new(x[3], x[4], x[5], x[6])),
            },
            v_b: Vector3::new(x[7], x[8], x[9]),
            w_b: Vector3::new(x[10], x[11], x[12]),
            amp: [x[13], x[14], x[15], x[16]],
        }
    }
}

pub(crate) fn quaternion_of(x: &StateVec) -> Quaternion<f64> {
    Quaternion::new(x[3], x[4], x[5], x[6])
}

pub(crate) fn velocity_of(x: &StateVec) -> Vector3<f64> {
    Vector3::new(x[7], x[8], x[9])
}

pub(crate) fn rates_of(x: &StateVec) -> Vector3<f64> {
    Vector3::new(x[10], x[11], x[12])
}

/// Mass properties and body drag.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidBody {
    /// kg, including payload.
    pub mass: f64,
    /// kg.m2, principal moments (x, y, z).
    pub inertia: Vector3<f64>,
    /// N.s/m per body axis.
    pub body_drag: Vector3<f64>,
    /// N.m.s/rad per body axis.
    pub rot_drag: Vector3<f64>,
    /// m/s2, along world +z (down).
    pub gravity: f64,
}

impl RigidBody {
    /// Payload is a point mass at the CG: it adds mass but no inertia about the CG.
    pub fn new(p: &PlantParams, payload: f64) -> Self {
        Self {
            mass: p.mass + payload,
            inertia: Vector3::new(p.inertia_xx, p.inertia_yy, p.inertia_zz),
            body_drag: Vector3::new(p.body_drag_x, p.body_drag_y, p.body_drag_z),
            rot_drag: Vector3::new(p.rot_drag_x, p.rot_drag_y, p.rot_drag_z),
            gravity: p.gravity,
        }
    }

    /// Writes the pose, velocity and rate derivatives (indices 0..13) into `dx`.
    /// `q` must be the unit attitude built from `x`; `wind_b` is the wind in body axes.
    pub(crate) fn derivative(
        &self,
        x: &StateVec,
        q: &UnitQuaternion<f64>,
        wind_b: &Vector3<f64>,
        aero: &Wrench,
        dx: &mut StateVec,
    ) {
        let v = velocity_of(x);
        let w = rates_of(x);
        let p_dot = q.transform_vector(&v);
        let q_dot = quaternion_rate(&quaternion_of(x), &w);
        let g_b = q.inverse_transform_vector(&Vector3::new(0.0, 0.0, self.gravity));
        let drag = self.body_drag.component_mul(&(v - wind_b));
        let v_dot = (aero.force - drag) / self.mass + g_b - w.cross(&v);
        let jw = self.inertia.component_mul(&w);
        let m = aero.moment - self.rot_drag.component_mul(&w) - w.cross(&jw);
        let w_dot = m.component_div(&self.inertia);
        dx[0..3].copy_from_slice(p_dot.as_slice());
        dx[3] = q_dot.w;
        dx[4] = q_dot.i;
        dx[5] = q_dot.j;
        dx[6] = q_dot.k;
        dx[7..10].copy_from_slice(v_dot.as_slice());
        dx[10..13].copy_from_slice(w_dot.as_slice());
    }
}

/// One classical RK4 step of x' = f(t, x).
pub(crate) fn rk4_step(
    f: &mut impl FnMut(f64, &StateVec, &mut StateVec),
    t: f64,
    x: &StateVec,
    h: f64,
) -> StateVec {
    let mut k1 = [0.0; N_STATE];
    let mut k2 = [0.0; N_STATE];
    let mut k3 = [0.0; N_STATE];
    let mut k4 = [0.0; N_STATE];
    let mut tmp = [0.0; N_STATE];
    f(t, x, &mut k1);
    for i in 0..N_STATE {
        tmp[i] = x[i] + 0.5 * h * k1[i];
    }
    f(t + 0.5 * h, &tmp, &mut k2);
    for i in 0..N_STATE {
        tmp[i] = x[i] + 0.5 * h * k2[i];
    }
    f(t + 0.5 * h, &tmp, &mut k3);
    for i in 0..N_STATE {
        tmp[i] = x[i] + h * k3[i];
    }
    f(t + h, &tmp, &mut k4);
    let mut out = [0.0; N_STATE];
    for i in 0..N_STATE {
        out[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    }
    out
}
