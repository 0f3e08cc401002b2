//! Physical and numerical parameters of the plant, and their metadata table [`PARAMS`].

use serde::{Deserialize, Serialize};

use crate::coefficients::{Aerofoil, CoefficientSet};
use crate::error::PhysicsError;

/// Every parameter of the plant. Angles are in degrees here (they face people and the FMU);
/// the model converts to rad internally. Switches are f64 so that one table ([`PARAMS`])
/// can expose every field uniformly as an FMU real parameter.
///
/// `Default` is a 40 g four-wing vehicle (the size of the Kok & Chahl 2015 simulator the
/// paper used) that hovers at about 60 deg peak-to-peak amplitude, leaving room to climb
/// within the 90 deg actuator limit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantParams {
    /// kg. Vehicle mass without payload. Source: Kok & Chahl (2015) 40 g aircraft.
    pub mass: f64,
    /// kg.m2. Roll inertia about body x. Derivation: body = 36 g slender cylinder
    /// (length 0.12 m, radius 0.01 m) plus four 1 g wings as uniform rods from 0.01 m to
    /// 0.16 m off the centreline at x = +-0.04 m: 1.8e-6 + 4 * 9.1e-6 = 3.82e-5.
    pub inertia_xx: f64,
    /// kg.m2. Pitch inertia about body y, same mass model: 4.41e-5 + 4 * 1.6e-6 = 5.05e-5.
    pub inertia_yy: f64,
    /// kg.m2. Yaw inertia about body z, same mass model: 4.41e-5 + 4 * 1.07e-5 = 8.69e-5.
    pub inertia_zz: f64,
    /// m/s2. Gravitational acceleration (standard gravity).
    pub gravity: f64,
    /// kg/m3. Air density (ISA sea level).
    pub air_density: f64,
    /// m. Wing length R, root to tip. Source: DOMAIN.md consistent 40 g set.
    pub wing_length: f64,
    /// m. Mean chord c; wing area S = R c. Source: DOMAIN.md consistent 40 g set.
    pub wing_chord: f64,
    /// Dimensionless. First moment of area r1 = (1/(S R)) int c r dr; weights the
    /// stroke-times-body-velocity cross terms. 0.49 from Ellington's (1984) fit
    /// r2 = 0.929 r1^0.732 at r2 = 0.55.
    pub r1_hat: f64,
    /// Dimensionless. Second moment radius of area r2 = sqrt((1/(S R^2)) int c r^2 dr);
    /// sets the translational lift. 0.55 (insect wings 0.5-0.6, DOMAIN.md).
    pub r2_hat: f64,
    /// Hz. Wingbeat frequency f; 22 Hz puts hover near 60 deg (DOMAIN.md).
    pub flap_frequency: f64,
    /// Dimensionless. k in phi(t) = (Phi/2) cos(k pi f t): 2 gives omega = 2 pi f (every
    /// public simulator), 1 is the paper's literal eq. 1 (period 2/f).
    pub flap_omega_factor: f64,
    /// deg. Mean geometric angle of attack alpha_ma (eq. 2); 45 deg maximises Wang's C_L.
    pub alpha_mean: f64,
    /// deg. Pitching oscillation amplitude alpha_0 (eq. 2); 0 keeps alpha constant.
    pub alpha_amplitude: f64,
    /// deg. Phase psi between pitching and flapping (eq. 2).
    pub alpha_phase: f64,
    /// deg. Stroke-plane inclination beta, rotating the stroke plane nose-down about body y
    /// so that the forward stroke also goes down. 0 = horizontal stroke plane: lift is purely
    /// vertical and mean drag cancels. Non-zero tilts the lift forward and lets asymmetric
    /// pitching (alpha_amplitude, alpha_phase) turn drag into thrust and weight support.
    pub stroke_plane_inclination: f64,
    /// Switch (dimensionless). Coefficient set: 0 = Wang 2004, 1 = Dickinson 1999,
    /// 2 = RoboBee.
    pub aero_coefficients: f64,
    /// m. Body-x position of the front wings' centre of pressure (wings 1, 3): hinge
    /// position, the CoP lies at the hinge x at mid-stroke.
    pub cop_x_front: f64,
    /// m. Body-x position of the rear wings' centre of pressure (wings 2, 4); negative = aft.
    pub cop_x_rear: f64,
    /// m. Lateral distance of every wing's centre of pressure from the centreline (left
    /// wings at -cop_y). 0.11 m = 0.01 m hinge offset + the lift-weighted CoP radius
    /// (about 0.7 R for r2 = 0.55) times the mean cos(phi) of a 60 deg stroke (0.93).
    pub cop_y: f64,
    /// m. Body-z position of every wing's centre of pressure (negative = above the CG).
    /// 0 keeps surge and pitch uncoupled so symmetric inputs stay level; a non-zero value
    /// adds the flapping counter-force pitch coupling of real flappers.
    pub cop_z: f64,
    /// N.s/m. Linear body drag along body x: rho C_D A v_ref for the 0.02 m diameter body,
    /// A = 3.1e-4 m2, C_D = 0.8, linearised at v_ref = 2 m/s. Wing damping comes from the
    /// aerodynamic model itself (flapping counter-force), not from this term.
    pub body_drag_x: f64,
    /// N.s/m. Linear body drag along body y: A = 0.12 m x 0.02 m, C_D = 1.2, v_ref = 2 m/s.
    pub body_drag_y: f64,
    /// N.s/m. Linear body drag along body z: same projected area as y.
    pub body_drag_z: f64,
    /// N.m.s/rad. Linear rotational body drag about x (slender body: nearly zero; keeps rates
    /// bounded when the wings are still).
    pub rot_drag_x: f64,
    /// N.m.s/rad. Rotational body drag about y: cross-flow drag of the 0.12 m body,
    /// rho C_D d int |x|^3 dx, linearised at 10 rad/s.
    pub rot_drag_y: f64,
    /// N.m.s/rad. Rotational body drag about z, as about y.
    pub rot_drag_z: f64,
    /// s. First-order lag of each wing's amplitude behind its command (actuator bandwidth
    /// about 3 Hz); 0 = no lag.
    pub actuator_time_constant: f64,
    /// m. Initial altitude (positive up, altitude = -z_NED).
    pub altitude_0: f64,
    /// m. Initial north position.
    pub x_0: f64,
    /// m. Initial east position.
    pub y_0: f64,
    /// deg. Initial heading.
    pub yaw_0: f64,
    /// deg. Initial amplitude state of all four actuators (e.g. the hover amplitude to start
    /// in trim).
    pub amplitude_0: f64,
    /// Switch (dimensionless). Ground contact: 0 = off (free flight below 0 m, as the
    /// paper's -5 m references need), 1 = inelastic ground at `ground_altitude`.
    pub ground_contact: f64,
    /// m. Ground altitude used when `ground_contact` = 1.
    pub ground_altitude: f64,
    /// s. Largest internal RK4 step in instantaneous mode; 0.5 ms resolves a 22 Hz wingbeat
    /// with about 90 steps per cycle.
    pub h_max_instantaneous: f64,
    /// s. Largest internal RK4 step in cycle-averaged mode (fastest dynamics: the roll
    /// damping, about 35 ms).
    pub h_max_cycle_averaged: f64,
    /// Dimensionless. Multiplier on the lift coefficient (and its slope) of the fit
    /// `aero_coefficients` selects: a wing that lifts more or less than the fit, for
    /// robustness studies. 1 = the fit.
    pub lift_scale: f64,
}

impl Default for PlantParams {
    fn default() -> Self {
        Self {
            mass: 0.04,
            inertia_xx: 3.82e-5,
            inertia_yy: 5.05e-5,
            inertia_zz: 8.69e-5,
            gravity: 9.80665,
            air_density: 1.225,
            wing_length: 0.15,
            wing_chord: 0.05,
            r1_hat: 0.49,
            r2_hat: 0.55,
            flap_frequency: 22.0,
            flap_omega_factor: 2.0,
            alpha_mean: 45.0,
            alpha_amplitude: 0.0,
            alpha_phase: 0.0,
            stroke_plane_inclination: 0.0,
            aero_coefficients: 0.0,
            cop_x_front: 0.04,
            cop_x_rear: -0.04,
            cop_y: 0.11,
            cop_z: 0.0,
            body_drag_x: 6.0e-4,
            body_drag_y: 7.0e-3,
            body_drag_z: 7.0e-3,
            rot_drag_x: 2.0e-7,
            rot_drag_y: 2.0e-6,
            rot_drag_z: 2.0e-6,
            actuator_time_constant: 0.05,
            altitude_0: 0.0,
            x_0: 0.0,
            y_0: 0.0,
            yaw_0: 0.0,
            amplitude_0: 0.0,
            ground_contact: 0.0,
            ground_altitude: 0.0,
            h_max_instantaneous: 5.0e-4,
            h_max_cycle_averaged: 2.5e-3,
            lift_scale: 1.0,
        }
    }
}

/// How a front end presents a parameter. Every field is an f64, so that one table covers them
/// all; a switch holds 0 or 1 and a choice the code of one of its values, which the FMU shows
/// as a Boolean and an Enumeration instead of a number.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParamKind {
    Number,
    /// Off (0) or on (1).
    Switch,
    /// A [`CoefficientSet`], by its code.
    CoefficientSet,
}

/// Metadata of one parameter, for building an FMU's parameter list generically.
#[derive(Clone, Copy, Debug)]
pub struct ParamSpec {
    /// snake_case, equal to the `PlantParams` field name.
    pub name: &'static str,
    /// One of m, m/s, m/s2, rad, rad/s, deg, kg, kg.m2, kg/m3, Hz, s, N.s/m, N.m.s/rad, or ""
    /// for dimensionless values and switches.
    pub unit: &'static str,
    pub description: &'static str,
    /// Inclusive validity range, enforced by [`PlantParams::validate`].
    pub min: f64,
    pub max: f64,
    pub kind: ParamKind,
    pub get: fn(&PlantParams) -> f64,
    pub set: fn(&mut PlantParams, f64),
}

macro_rules! spec {
    ($field:ident, $unit:expr, $min:expr, $max:expr, $desc:expr) => {
        spec!($field, $unit, $min, $max, $desc, Number)
    };
    ($field:ident, $unit:expr, $min:expr, $max:expr, $desc:expr, $kind:ident) => {
        ParamSpec {
            name: stringify!($field),
            unit: $unit,
            description: $desc,
            min: $min,
            max: $max,
            kind: ParamKind::$kind,
            get: |p: &PlantParams| p.$field,
            set: |p: &mut PlantParams, v: f64| p.$field = v,
        }
    };
}

/// Every field of [`PlantParams`], in declaration order.
pub const PARAMS: &[ParamSpec] = &[
    spec!(mass, "kg", 1e-4, 10.0, "Vehicle mass without payload"),
    spec!(
        inertia_xx,
        "kg.m2",
        1e-9,
        1.0,
        "Roll moment of inertia (body x)"
    ),
    spec!(
        inertia_yy,
        "kg.m2",
        1e-9,
        1.0,
        "Pitch moment of inertia (body y)"
    ),
    spec!(
        inertia_zz,
        "kg.m2",
        1e-9,
        1.0,
        "Yaw moment of inertia (body z)"
    ),
    spec!(gravity, "m/s2", 0.0, 30.0, "Gravitational acceleration"),
    spec!(air_density, "kg/m3", 0.0, 5.0, "Air density"),
    spec!(wing_length, "m", 1e-3, 2.0, "Wing length R (root to tip)"),
    spec!(wing_chord, "m", 1e-4, 1.0, "Mean wing chord (area S = R c)"),
    spec!(
        r1_hat,
        "",
        0.05,
        1.0,
        "Non-dimensional first moment of wing area r1"
    ),
    spec!(
        r2_hat,
        "",
        0.05,
        1.0,
        "Non-dimensional second moment radius of wing area r2"
    ),
    spec!(flap_frequency, "Hz", 0.1, 500.0, "Wingbeat frequency f"),
    spec!(
        flap_omega_factor,
        "",
        0.1,
        10.0,
        "k in phi = (Phi/2) cos(k pi f t); 2 gives omega = 2 pi f"
    ),
    spec!(
        alpha_mean,
        "deg",
        0.0,
        90.0,
        "Mean angle of attack alpha_ma"
    ),
    spec!(
        alpha_amplitude,
        "deg",
        0.0,
        90.0,
        "Pitching oscillation amplitude alpha_0"
    ),
    spec!(
        alpha_phase,
        "deg",
        -360.0,
        360.0,
        "Pitching phase psi relative to flapping"
    ),
    spec!(
        stroke_plane_inclination,
        "deg",
        -90.0,
        90.0,
        "Stroke-plane inclination (nose-down tilt), 0 = horizontal"
    ),
    spec!(
        aero_coefficients,
        "",
        0.0,
        2.0,
        "Lift and drag coefficient fit",
        CoefficientSet
    ),
    spec!(
        cop_x_front,
        "m",
        -1.0,
        1.0,
        "Body-x position of front wings' centre of pressure"
    ),
    spec!(
        cop_x_rear,
        "m",
        -1.0,
        1.0,
        "Body-x position of rear wings' centre of pressure"
    ),
    spec!(
        cop_y,
        "m",
        0.0,
        2.0,
        "Lateral distance of each wing's centre of pressure"
    ),
    spec!(
        cop_z,
        "m",
        -1.0,
        1.0,
        "Body-z position of the wings' centre of pressure (negative = above CG)"
    ),
    spec!(
        body_drag_x,
        "N.s/m",
        0.0,
        10.0,
        "Linear body drag coefficient along body x"
    ),
    spec!(
        body_drag_y,
        "N.s/m",
        0.0,
        10.0,
        "Linear body drag coefficient along body y"
    ),
    spec!(
        body_drag_z,
        "N.s/m",
        0.0,
        10.0,
        "Linear body drag coefficient along body z"
    ),
    spec!(
        rot_drag_x,
        "N.m.s/rad",
        0.0,
        1.0,
        "Linear rotational drag about body x"
    ),
    spec!(
        rot_drag_y,
        "N.m.s/rad",
        0.0,
        1.0,
        "Linear rotational drag about body y"
    ),
    spec!(
        rot_drag_z,
        "N.m.s/rad",
        0.0,
        1.0,
        "Linear rotational drag about body z"
    ),
    spec!(
        actuator_time_constant,
        "s",
        0.0,
        10.0,
        "First-order actuator lag on each amplitude (0 = none)"
    ),
    spec!(altitude_0, "m", -1e4, 1e4, "Initial altitude (positive up)"),
    spec!(x_0, "m", -1e6, 1e6, "Initial north position"),
    spec!(y_0, "m", -1e6, 1e6, "Initial east position"),
    spec!(yaw_0, "deg", -360.0, 360.0, "Initial heading"),
    spec!(
        amplitude_0,
        "deg",
        -90.0,
        90.0,
        "Initial amplitude state of all four actuators"
    ),
    spec!(
        ground_contact,
        "",
        0.0,
        1.0,
        "Ground contact: an inelastic ground at ground_altitude (off: free flight below it)",
        Switch
    ),
    spec!(
        ground_altitude,
        "m",
        -1e4,
        1e4,
        "Ground altitude when ground contact is on"
    ),
    spec!(
        h_max_instantaneous,
        "s",
        1e-6,
        0.01,
        "Largest internal step, instantaneous mode"
    ),
    spec!(
        h_max_cycle_averaged,
        "s",
        1e-6,
        0.1,
        "Largest internal step, cycle-averaged mode"
    ),
    spec!(
        lift_scale,
        "",
        0.01,
        10.0,
        "Multiplier on the lift coefficient of the selected fit (1 = the fit)"
    ),
];

impl PlantParams {
    /// Checks every field against its [`PARAMS`] range, the switches for integer codes,
    /// and cross-field constraints; the message names the offending parameter.
    pub fn validate(&self) -> Result<(), PhysicsError> {
        for s in PARAMS {
            let v = (s.get)(self);
            if !v.is_finite() {
                return Err(PhysicsError::NonFiniteParameter {
                    name: s.name,
                    value: v,
                });
            }
            if v < s.min || v > s.max {
                return Err(PhysicsError::ParameterOutOfRange {
                    name: s.name,
                    value: v,
                    unit: s.unit,
                    min: s.min,
                    max: s.max,
                });
            }
        }
        if CoefficientSet::from_code(self.aero_coefficients).is_none() {
            return Err(PhysicsError::UnknownCode {
                name: "aero_coefficients",
                value: self.aero_coefficients,
                allowed: "0, 1 or 2",
            });
        }
        if self.ground_contact != 0.0 && self.ground_contact != 1.0 {
            return Err(PhysicsError::UnknownCode {
                name: "ground_contact",
                value: self.ground_contact,
                allowed: "0 or 1",
            });
        }
        // Cauchy-Schwarz: (int c r dr)^2 <= S int c r^2 dr for any chord distribution.
        if self.r1_hat > self.r2_hat {
            return Err(PhysicsError::Inconsistent(format!(
                "parameter `r1_hat` = {} exceeds `r2_hat` = {}: no wing shape has r1 > r2",
                self.r1_hat, self.r2_hat
            )));
        }
        if self.ground_contact == 1.0 && self.altitude_0 < self.ground_altitude {
            return Err(PhysicsError::Inconsistent(format!(
                "parameter `altitude_0` = {} is below `ground_altitude` = {} with ground contact on",
                self.altitude_0, self.ground_altitude
            )));
        }
        Ok(())
    }

    pub fn coefficient_set(&self) -> CoefficientSet {
        CoefficientSet::from_code(self.aero_coefficients).unwrap_or(CoefficientSet::Wang2004)
    }

    /// The selected fit with `lift_scale` applied.
    pub fn aerofoil(&self) -> Aerofoil {
        Aerofoil {
            set: self.coefficient_set(),
            lift_scale: self.lift_scale,
        }
    }

    /// Wing area S = R c, m2.
    pub fn wing_area(&self) -> f64 {
        self.wing_length * self.wing_chord
    }

    pub fn ground_contact_enabled(&self) -> bool {
        self.ground_contact == 1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_valid_and_table_covers_every_field() {
        let p = PlantParams::default();
        p.validate().unwrap();
        // Each setter must hit its own field: set a marker through the table, read it back,
        // and check that the serialized struct changed in exactly one place.
        let base = serde_json_like(&p);
        for s in PARAMS {
            let mut q = p.clone();
            let marker = (s.get)(&p) + 0.123;
            (s.set)(&mut q, marker);
            assert_eq!((s.get)(&q), marker, "{}", s.name);
            let changed = serde_json_like(&q)
                .iter()
                .zip(base.iter())
                .filter(|(a, b)| a != b)
                .count();
            assert_eq!(changed, 1, "{}", s.name);
        }
        assert_eq!(PARAMS.len(), base.len(), "PARAMS must list every field");
        let mut names: Vec<_> = PARAMS.iter().map(|s| s.name).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), PARAMS.len());
    }

    /// Field values in declaration order, via the Debug output (no serde_json dependency).
    fn serde_json_like(p: &PlantParams) -> Vec<String> {
        let s = format!("{p:?}");
        s.split(", ").map(|x| x.to_string()).collect()
    }

    #[test]
    fn a_switch_or_a_choice_spans_exactly_its_codes() {
        for s in PARAMS {
            let codes: Vec<f64> = match s.kind {
                ParamKind::Number => continue,
                ParamKind::Switch => vec![0.0, 1.0],
                ParamKind::CoefficientSet => CoefficientSet::ALL.map(|c| c.code()).to_vec(),
            };
            assert_eq!(
                (s.min, s.max),
                (codes[0], codes[codes.len() - 1]),
                "{}",
                s.name
            );
            assert!(codes.windows(2).all(|w| w[1] == w[0] + 1.0), "{}", s.name);
        }
    }

    #[test]
    fn validation_names_the_parameter() {
        let p = PlantParams {
            mass: -1.0,
            ..PlantParams::default()
        };
        assert!(p.validate().unwrap_err().to_string().contains("`mass`"));
        let p = PlantParams {
            flap_frequency: f64::NAN,
            ..PlantParams::default()
        };
        assert!(p
            .validate()
            .unwrap_err()
            .to_string()
            .contains("`flap_frequency`"));
        let p = PlantParams {
            aero_coefficients: 1.5,
            ..PlantParams::default()
        };
        assert!(p
            .validate()
            .unwrap_err()
            .to_string()
            .contains("`aero_coefficients`"));
        let p = PlantParams {
            r1_hat: 0.7,
            ..PlantParams::default()
        };
        assert!(p.validate().unwrap_err().to_string().contains("`r1_hat`"));
    }
}
