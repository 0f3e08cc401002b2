//! Quasi-steady blade-element wing forces, instantaneous and cycle-averaged.
//!
//! Each wing section at span r moves with the stroke velocity r dphi/dt along the stroke
//! direction plus the body-induced velocity u (body velocity + omega x r_cop - wind, taken
//! at the centre of pressure and uniform along the span). Translational lift (normal to the
//! section velocity) and drag (opposite it) follow the selected coefficient set, with the
//! effective angle of attack changed by u. The force is kept to first order in u:
//!
//! * order 0: the hovering force, `(1/2) rho S R^2 r2^2 dphi^2 (C_L n - sgn(dphi) C_D t)`;
//! * order 1: the flapping counter-force and counter-torque (Cheng & Deng 2011), i.e. the
//!   damping that a flapping wing adds to body motion, proportional to |dphi| |u| and
//!   weighted by `(1/2) rho S R r1`.
//!
//! Dropping the u^2 terms (a still wing's parachute drag) makes the wings exert no force at
//! zero amplitude and makes the cycle average exact and closed-form; that u^2 drag is what
//! the linear body drag stands for. Spanwise flow is ignored, as in every quasi-steady
//! model. Span integrals are closed form (r1, r2), so a force evaluation is O(1).
//!
//! Both modes evaluate the same per-wing formula through [`PhaseFactors`]: pointwise in the
//! stroke phase for the instantaneous mode, averaged over the phase for the cycle-averaged
//! mode. The cycle-averaged wrench is therefore exactly the wingbeat mean of the
//! instantaneous one at frozen body motion.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

use crate::coefficients::{Aerofoil, Coefficients};
use crate::kinematics::{Schedule, WingGeometry};
use crate::params::PlantParams;

/// Aerodynamic force and moment about the CG, body frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wrench {
    /// N.
    pub force: Vector3<f64>,
    /// N.m.
    pub moment: Vector3<f64>,
}

/// The phase-dependent part of the per-wing force, with the amplitude factored out.
/// theta is the stroke phase; the positive-amplitude flap rate is -(A) sin(theta), so its
/// direction is s = -sgn(sin theta).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PhaseFactors {
    /// C_L sin^2 theta: lift.
    pub lift: f64,
    /// s C_D sin^2 theta: stroke-direction drag.
    pub drag: f64,
    /// (C_D' - C_L)(-sin theta): stroke-direction force per normal velocity.
    pub tn: f64,
    /// C_D |sin theta|: stroke-direction damping.
    pub tt: f64,
    /// C_L (-sin theta): lift change per stroke-direction velocity.
    pub nt: f64,
    /// (C_L' + C_D) |sin theta|: normal damping.
    pub nn: f64,
}

impl PhaseFactors {
    fn from_sin(c: &Coefficients, s: f64) -> Self {
        let a = s.abs();
        Self {
            lift: c.lift * s * s,
            drag: -s.signum() * c.drag * s * s,
            tn: -(c.drag_slope - c.lift) * s,
            tt: c.drag * a,
            nt: -c.lift * s,
            nn: (c.lift_slope + c.drag) * a,
        }
    }

    pub fn at_phase(coeffs: Aerofoil, schedule: &Schedule, theta: f64) -> Self {
        let c = coeffs.eval(schedule.angle_of_attack_at_phase(theta));
        Self::from_sin(&c, theta.sin())
    }

    /// Wingbeat mean. Closed form for constant pitch (alpha_0 = 0): <sin^2> = 1/2,
    /// <|sin|> = 2/pi, odd terms vanish. Otherwise composite Simpson on each half-stroke,
    /// where the integrand is smooth (the kinks sit at the reversals, the interval ends).
    pub fn cycle_mean(coeffs: Aerofoil, schedule: &Schedule) -> Self {
        if schedule.alpha_amplitude == 0.0 {
            let c = coeffs.eval(schedule.alpha_mean);
            return Self {
                lift: 0.5 * c.lift,
                drag: 0.0,
                tn: 0.0,
                tt: 2.0 / PI * c.drag,
                nt: 0.0,
                nn: 2.0 / PI * (c.lift_slope + c.drag),
            };
        }
        const N: usize = 512;
        let mut acc = [0.0; 6];
        for half in 0..2 {
            let t0 = half as f64 * PI;
            let h = PI / N as f64;
            for i in 0..=N {
                let w = if i == 0 || i == N {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                let theta = t0 + i as f64 * h;
                let c = coeffs.eval(schedule.angle_of_attack_at_phase(theta));
                // The end points have sin = 0 except for rounding; pin the sign to the
                // half-stroke so the drag factor does not pick up the wrong one.
                let s = if i == 0 || i == N { 0.0 } else { theta.sin() };
                let f = Self::from_sin(&c, s);
                let scale = w * h / 3.0;
                for (a, v) in acc.iter_mut().zip(f.as_array()) {
                    *a += scale * v;
                }
            }
        }
        let k = 1.0 / (2.0 * PI);
        Self {
            lift: acc[0] * k,
            drag: acc[1] * k,
            tn: acc[2] * k,
            tt: acc[3] * k,
            nt: acc[4] * k,
            nn: acc[5] * k,
        }
    }

    fn as_array(&self) -> [f64; 6] {
        [self.lift, self.drag, self.tn, self.tt, self.nt, self.nn]
    }
}

/// Everything the force evaluation needs, derived once from the parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AeroModel {
    /// (1/2) rho S R^2 r2^2, N per (rad/s)^2: the stroke-squared span integral.
    pub k2: f64,
    /// (1/2) rho S R r1, N per (rad/s * m/s): the stroke-times-body-velocity span integral.
    pub k1: f64,
    pub schedule: Schedule,
    pub geometry: WingGeometry,
    pub coeffs: Aerofoil,
    /// Cached [`PhaseFactors::cycle_mean`] (a quadrature when alpha_0 != 0).
    pub mean: PhaseFactors,
}

impl AeroModel {
    pub fn new(p: &PlantParams) -> Self {
        let schedule = Schedule::new(p);
        Self::with_mean(p, PhaseFactors::cycle_mean(p.aerofoil(), &schedule))
    }

    /// Rebuilds the model with a previously computed mean, avoiding the quadrature.
    pub fn with_mean(p: &PlantParams, mean: PhaseFactors) -> Self {
        let half_rho_s = 0.5 * p.air_density * p.wing_area();
        let r = p.wing_length;
        Self {
            k2: half_rho_s * (r * p.r2_hat).powi(2),
            k1: half_rho_s * r * p.r1_hat,
            schedule: Schedule::new(p),
            geometry: WingGeometry::new(p),
            coeffs: p.aerofoil(),
            mean,
        }
    }

    pub fn factors_at(&self, t: f64) -> PhaseFactors {
        PhaseFactors::at_phase(self.coeffs, &self.schedule, self.schedule.phase(t))
    }

    /// Wrench of the four wings for given phase factors.
    /// `amp`: signed peak-to-peak amplitudes, rad. A negative amplitude is the same stroke
    /// shifted half a wingbeat against the pitching, which mirrors the order-0 force about
    /// the stroke plane; the damping terms do not change sign (a mirrored wing still damps).
    /// `v_rel`: body velocity minus wind, body frame, m/s; `w`: body rates, rad/s.
    pub fn wrench(
        &self,
        f: &PhaseFactors,
        amp: &[f64; 4],
        v_rel: &Vector3<f64>,
        w: &Vector3<f64>,
    ) -> Wrench {
        let g = &self.geometry;
        let mut force = Vector3::zeros();
        let mut moment = Vector3::zeros();
        for (a, r) in amp.iter().zip(g.cop.iter()) {
            if *a == 0.0 {
                continue;
            }
            let big_a = 0.5 * a.abs() * self.schedule.omega;
            let sigma = a.signum();
            let u = v_rel + w.cross(r);
            let (ut, un) = (u.dot(&g.e_stroke), u.dot(&g.e_normal));
            let q0 = self.k2 * big_a * big_a;
            let q1 = self.k1 * big_a;
            let ft = -sigma * q0 * f.drag + q1 * (f.tn * un - 2.0 * f.tt * ut);
            let fn_ = sigma * q0 * f.lift + q1 * (2.0 * f.nt * ut - f.nn * un);
            let fw = g.e_stroke * ft + g.e_normal * fn_;
            force += fw;
            moment += r.cross(&fw);
        }
        Wrench { force, moment }
    }

    pub fn instantaneous_wrench(
        &self,
        t: f64,
        amp: &[f64; 4],
        v_rel: &Vector3<f64>,
        w: &Vector3<f64>,
    ) -> Wrench {
        self.wrench(&self.factors_at(t), amp, v_rel, w)
    }

    pub fn cycle_averaged_wrench(
        &self,
        amp: &[f64; 4],
        v_rel: &Vector3<f64>,
        w: &Vector3<f64>,
    ) -> Wrench {
        self.wrench(&self.mean, amp, v_rel, w)
    }

    /// Mean force of one wing along the stroke-plane normal at rest, N, for amplitude
    /// `amp` (rad): sigma k2 (|amp| omega / 2)^2 <C_L sin^2>. For omega = 2 pi f and constant
    /// pitch this is (pi^2/4) rho C_L S R^2 r2^2 f^2 Phi |Phi|.
    pub fn mean_normal_force_per_wing(&self, amp: f64) -> f64 {
        let big_a = 0.5 * amp.abs() * self.schedule.omega;
        amp.signum() * self.k2 * big_a * big_a * self.mean.lift
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::coefficients::CoefficientSet;

    #[test]
    fn quadrature_mean_matches_closed_form() {
        let p = PlantParams::default();
        let mut s = Schedule::new(&p);
        let wang = Aerofoil::from(CoefficientSet::Wang2004);
        let closed = PhaseFactors::cycle_mean(wang, &s);
        // A vanishing pitch amplitude takes the quadrature path with the same integrand.
        s.alpha_amplitude = 1e-300;
        let quad = PhaseFactors::cycle_mean(wang, &s);
        for (a, b) in closed.as_array().iter().zip(quad.as_array()) {
            // measured at most 7.0e-12 at 640f6fa
            assert!((a - b).abs() < 2.1e-11, "{closed:?} vs {quad:?}");
        }
    }

    #[test]
    fn first_order_terms_match_the_nonlinear_section_force() {
        // Full nonlinear quasi-steady force of one section at radius r, constant alpha,
        // positive amplitude; its derivative in u must equal the model's order-1 terms.
        let c = CoefficientSet::Wang2004;
        let alpha = 0.6;
        let section = |q: f64, ut: f64, un: f64| -> (f64, f64) {
            let s = q.signum();
            let (vt, vn) = (q + ut, un);
            let speed = vt.hypot(vn);
            let alpha_e = alpha - vn.atan2(s * vt);
            let k = c.eval(alpha_e);
            // Lift: s * rot90(U) |U|; drag: -U |U|.
            let lt = -vn * s * speed * k.lift - k.drag * speed * vt;
            let ln = vt * s * speed * k.lift - k.drag * speed * vn;
            (lt, ln)
        };
        let k = c.eval(alpha);
        for q in [2.0, -3.0] {
            let d = 1e-6;
            let (tp, np) = section(q, d, 0.0);
            let (tm, nm) = section(q, -d, 0.0);
            let (dt_dut, dn_dut) = ((tp - tm) / (2.0 * d), (np - nm) / (2.0 * d));
            let (tp, np) = section(q, 0.0, d);
            let (tm, nm) = section(q, 0.0, -d);
            let (dt_dun, dn_dun) = ((tp - tm) / (2.0 * d), (np - nm) / (2.0 * d));
            // measured at most 1.6e-9 at 640f6fa
            let tol = 5e-9;
            assert!((dt_dut - (-2.0 * k.drag * q.abs())).abs() < tol);
            assert!((dt_dun - (k.drag_slope - k.lift) * q).abs() < tol);
            assert!((dn_dut - 2.0 * k.lift * q).abs() < tol);
            assert!((dn_dun - (-(k.lift_slope + k.drag) * q.abs())).abs() < tol);
            let (t0, n0) = section(q, 0.0, 0.0);
            // measured exactly equal at 640f6fa
            assert_eq!(t0, -q.signum() * k.drag * q * q);
            assert_eq!(n0, k.lift * q * q);
        }
    }
}
