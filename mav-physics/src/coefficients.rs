//! Quasi-steady translational lift and drag coefficients of a flapping wing section.

use serde::{Deserialize, Serialize};

/// Empirical coefficient fits; all take the angle of attack in rad.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum CoefficientSet {
    /// Wang, Birch & Dickinson (2004): C_L = 1.2 sin 2a, C_D = 1.4 - cos 2a.
    Wang2004,
    /// Dickinson, Lehmann & Sane (1999), a in deg:
    /// C_L = 0.225 + 1.58 sin(2.13 a - 7.2), C_D = 1.92 - 1.55 cos(2.04 a - 9.82).
    Dickinson1999,
    /// RoboBee fit (Wood group): C_L = 1.8 sin 2a, C_D = 1.9 - 1.5 cos 2a.
    RoboBee,
}

/// Coefficients and their slopes at one angle of attack; slopes are per rad because the
/// first-order body-motion terms perturb the angle of attack in rad.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coefficients {
    pub lift: f64,
    pub drag: f64,
    pub lift_slope: f64,
    pub drag_slope: f64,
}

impl CoefficientSet {
    /// Every fit, in code order.
    pub const ALL: [CoefficientSet; 3] = [Self::Wang2004, Self::Dickinson1999, Self::RoboBee];

    /// Decodes the f64 switch used in `PlantParams::aero_coefficients` (0, 1, 2).
    pub fn from_code(code: f64) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.code() == code)
    }

    /// snake_case, for files and the FMU's Enumeration items.
    pub fn name(self) -> &'static str {
        match self {
            Self::Wang2004 => "wang_2004",
            Self::Dickinson1999 => "dickinson_1999",
            Self::RoboBee => "robobee",
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            Self::Wang2004 => "Wang, Birch & Dickinson (2004): C_L = 1.2 sin 2a",
            Self::Dickinson1999 => "Dickinson, Lehmann & Sane (1999)",
            Self::RoboBee => "RoboBee fit (Wood group): C_L = 1.8 sin 2a",
        }
    }

    pub fn code(self) -> f64 {
        match self {
            Self::Wang2004 => 0.0,
            Self::Dickinson1999 => 1.0,
            Self::RoboBee => 2.0,
        }
    }

    pub fn eval(self, alpha: f64) -> Coefficients {
        match self {
            Self::Wang2004 => sinusoidal(alpha, 1.2, 1.4, 1.0),
            Self::RoboBee => sinusoidal(alpha, 1.8, 1.9, 1.5),
            Self::Dickinson1999 => {
                let a_deg = alpha.to_degrees();
                let (sl, cl) = (2.13 * a_deg - 7.2).to_radians().sin_cos();
                let (sd, cd) = (2.04 * a_deg - 9.82).to_radians().sin_cos();
                // d/d(alpha_rad) of f(k * alpha_deg - c) with f taking degrees is k f'(.)
                // once the deg/rad factors of argument and variable cancel.
                Coefficients {
                    lift: 0.225 + 1.58 * sl,
                    drag: 1.92 - 1.55 * cd,
                    lift_slope: 1.58 * 2.13 * cl,
                    drag_slope: 1.55 * 2.04 * sd,
                }
            }
        }
    }
}

/// A coefficient fit with its lift scaled: a wing that makes `lift_scale` times the fit's
/// lift (and lift slope) at every angle, the drag unchanged.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Aerofoil {
    pub set: CoefficientSet,
    pub lift_scale: f64,
}

impl Aerofoil {
    pub fn eval(&self, alpha: f64) -> Coefficients {
        let c = self.set.eval(alpha);
        Coefficients {
            lift: self.lift_scale * c.lift,
            lift_slope: self.lift_scale * c.lift_slope,
            ..c
        }
    }
}

impl From<CoefficientSet> for Aerofoil {
    fn from(set: CoefficientSet) -> Self {
        Aerofoil {
            set,
            lift_scale: 1.0,
        }
    }
}

fn sinusoidal(alpha: f64, cl_max: f64, cd_mean: f64, cd_amp: f64) -> Coefficients {
    let (s2, c2) = (2.0 * alpha).sin_cos();
    Coefficients {
        lift: cl_max * s2,
        drag: cd_mean - cd_amp * c2,
        lift_slope: 2.0 * cl_max * c2,
        drag_slope: 2.0 * cd_amp * s2,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slopes_match_finite_differences() {
        for set in CoefficientSet::ALL {
            for a_deg in [10.0, 30.0, 45.0, 60.0] {
                let a = f64::to_radians(a_deg);
                let d = 1e-6;
                let c = set.eval(a);
                let (p, m) = (set.eval(a + d), set.eval(a - d));
                // measured at most 1.7e-10 (lift) and 4.9e-10 (drag) at 640f6fa
                assert!((c.lift_slope - (p.lift - m.lift) / (2.0 * d)).abs() < 5e-10);
                assert!((c.drag_slope - (p.drag - m.drag) / (2.0 * d)).abs() < 1.5e-9);
            }
            assert_eq!(CoefficientSet::from_code(set.code()), Some(set));
        }
        assert_eq!(CoefficientSet::from_code(0.5), None);
    }
}
