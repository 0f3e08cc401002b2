//! Four-wing flapping-wing MAV physics: quasi-steady blade-element aerodynamics on a 6-DOF
//! rigid body, in plain Rust, stepped at a fixed communication step (e.g. 0.01 s for an FMI
//! 2.0 co-simulation FMU).
//!
//! # Frames and conventions
//! * World: NED (x north, y east, z down); altitude = -z (positive up).
//! * Body: FRD (x forward, y right, z down), origin at the CG.
//! * Attitude: unit quaternion body-to-world; Euler angles aerospace ZYX. Roll positive =
//!   right wing down, pitch positive = nose up, yaw positive = nose right.
//! * Wings (array index = actuator number - 1): 0 front-left, 1 rear-left, 2 front-right,
//!   3 rear-right. More lift on the left pair rolls right; on the front pair pitches up.
//!
//! # Wing kinematics (paper eqs. 1-2)
//! phi(t) = (Phi/2) cos(k pi f t), with Phi the peak-to-peak amplitude and
//! k = `flap_omega_factor` (default 2: omega = 2 pi f like every public simulator; k = 1 is
//! the paper's literal cos(pi f t)). alpha = alpha_ma - alpha_0 sin(omega t + psi), the wing
//! flipping at each stroke reversal so lift points up in both half-strokes.
//!
//! # Signed amplitude
//! The amplitude input ranges over [-90, 90] deg. A negative amplitude is read as the same
//! stroke shifted half a wingbeat against the pitching (reversed stroke phase), so the wing
//! meets the air with its lower surface first and the lift reverses: the mean lift of a
//! wing is proportional to Phi |Phi|, and the gain from amplitude to vertical force is
//! positive and monotone over the whole range. The damping of body motion by the flapping
//! wing (flapping counter-force) depends on |Phi| only. Commands outside the range are
//! clamped and reported in [`StepReport`].
//!
//! # Aerodynamics
//! See [`aero`]: translational lift and drag with closed-form span integrals (r1, r2), body
//! motion to first order (flapping counter-force and torque), forces at each wing's centre
//! of pressure. [`AeroMode::Instantaneous`] resolves the wingbeat with internal RK4
//! sub-steps; [`AeroMode::CycleAveraged`] uses the exact wingbeat mean of the same force,
//! mean lift per wing (pi^2/4) rho C_L S R^2 r2^2 f^2 Phi^2 for k = 2 (generally
//! (k^2 pi^2 / 16) rho C_L S R^2 r2^2 f^2 Phi^2).
//!
//! # Rigid body
//! m (v' + w x v) = F + m R^T g - C_v (v - wind_b), J w' + w x J w = M - C_w w, first-order
//! actuator lag on each amplitude, optional inelastic ground. Payload adds mass at the CG and
//! leaves the inertia unchanged. Fixed-step RK4 with h_int = h / ceil(h / h_max).

pub mod aero;
pub mod coefficients;
pub mod error;
pub mod kinematics;
pub mod params;
pub mod plant;
pub mod pose;
pub mod rigid_body;

pub use aero::{AeroModel, PhaseFactors, Wrench};
pub use coefficients::{Aerofoil, CoefficientSet};
pub use error::PhysicsError;
pub use params::{ParamKind, ParamSpec, PlantParams, PARAMS};
pub use plant::{
    hover_amplitude_cycle_averaged, AeroMode, Plant, PlantInputs, PlantOutputs, StepReport,
    AMPLITUDE_LIMIT_DEG, MAX_SUBSTEPS,
};
pub use pose::Pose;
pub use rigid_body::BodyState;

/// The examples of README.md, run as doctests so that they stay true.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
