//! The variable table of FWMAVController, declared once. The gains are derived from the
//! controller crate's knob tables: one parameter `<law>.<plumbing>.<knob>` per tuned knob of
//! every law on every plumbing, starting at its shipped value.

use fmi2_export::{group, Enumeration, Group, ModelInfo, Real, Variable};
use mav_control::controller::GENERAL_KNOBS;
use mav_control::{ControllerConfig, Knob, Law, Plumbing, ReferenceChoice};

/// The handle of `GENERAL_KNOBS[i]`.
pub fn general(i: usize) -> Real {
    const BASE: u32 = 400;
    Real::new(BASE + i as u32)
}

/// Value references per law and plumbing.
const GAINS_STRIDE: u32 = 100;

/// The handle of the `i`-th tuned knob of the combination `combination`
/// ([`combination_index`]).
pub fn gain(combination: usize, i: usize) -> Real {
    const BASE: u32 = 1000;
    Real::new(BASE + GAINS_STRIDE * combination as u32 + i as u32)
}

/// A measured Real input.
fn input(name: &str, h: Real, unit: &str, description: &str) -> Variable {
    Variable::input(name, h, 0.0)
        .unit(unit)
        .describe(description)
}

group! {
    /// The inputs, read at every step.
    pub struct Inputs {
        pub altitude_ref: f64 = 1 => |name, h| {
            input(name, h, "m", "Altitude reference, used when reference = 0")
        },
        pub altitude: f64 = 2 => |name, h| {
            input(name, h, "m", "Measured altitude, positive up (connect the plant's altitude)")
        },
        pub roll: f64 = 3 => |name, h| {
            input(name, h, "rad", "Measured roll, positive = right wing down")
        },
        pub pitch: f64 = 4 => |name, h| {
            input(name, h, "rad", "Measured pitch, positive = nose up")
        },
        pub w_b: [f64; 3] = [5, 6, 7] => |name, h| {
            h.into_iter().zip(["x (roll)", "y (pitch)", "z (yaw)"]).map(move |(h, axis)| {
                input(
                    &format!("{name}{}", &axis[..1]),
                    h,
                    "rad/s",
                    &format!("Measured body rate about {axis}, FRD body frame"),
                )
            })
        },
    }
}

group! {
    /// The outputs, written after initialization and every step.
    pub struct Outputs {
        pub amp: [f64; 4] = [100, 101, 102, 103] => |name, h| {
            let wings = ["front-left", "rear-left", "front-right", "rear-right"];
            h.into_iter().zip(wings).enumerate().map(move |(i, (h, wing))| {
                Variable::output(&format!("{name}_{}", i + 1), h)
                    .unit("deg")
                    .describe(&format!("Flapping amplitude command of wing {} ({wing})", i + 1))
            })
        },
        pub error: f64 = 104 => |name, h| {
            Variable::output(name, h)
                .unit("m")
                .describe("e = z_ref - z at the start of the step, what the law acted on")
        },
        pub error_rate: f64 = 105 => |name, h| {
            Variable::output(name, h)
                .unit("m/s")
                .describe("de/dt from the plumbing's measurement stage: a filtered derivative of the error (plain), the reference rate minus the observer's climb rate (shared)")
        },
        pub reference_value: f64 = 106 => |name, h| {
            Variable::output(name, h)
                .unit("m")
                .describe("The altitude reference at the end of the step (r(t + h)), the time the plant's altitude after the same step refers to; after initialization r(t_start), at fmi2SetupExperiment's startTime. With reference = input: the altitude_ref input the step held")
        },
    }
}

/// A parameter of the reference shapes.
fn shape(name: &str, h: Real, start: f64, unit: &str, description: &str) -> Variable {
    Variable::parameter(name, h, start)
        .unit(unit)
        .describe(description)
}

/// A frequency is above 0 and at most the 50 Hz Nyquist frequency of the tuned 0.01 s step.
fn frequency(v: Variable) -> Variable {
    let nyquist = 0.5 / mav_control::tuned::tuned_step();
    v.range(0.0, nyquist).min_exclusive()
}

group! {
    /// The law, its plumbing and the reference, read at initialization.
    pub struct Settings {
        pub law: i32 = 200 => |name, h| {
            Variable::parameter(name, h, Law::default().code())
                .enumeration(laws())
                .describe("The altitude law; its gains are the parameters <law>.<plumbing>.*")
        },
        pub plumbing: i32 = 202 => |name, h| {
            Variable::parameter(name, h, Plumbing::default().code())
                .enumeration(plumbings())
                .describe("The stages around the law (plain: e and a filtered de/dt in, a collective linear in degrees out; shared: climb-rate observer, braking-curve demand, lift-law inversion, learned offset)")
        },
        pub coupling_delay: bool = 203 => |name, h| {
            Variable::parameter(name, h, true)
                .describe("The master applies a command one communication step after the step that computed it (Jacobi coupling, as FMPy's SSP simulation, libcosim and fwmav do); the observers model that delay")
        },
        pub reference: i32 = 201 => |name, h| {
            Variable::parameter(name, h, ReferenceChoice::Input.code())
                .enumeration(references())
                .describe("The altitude reference the controller follows")
        },
        pub ref_level: f64 = 300 => |name, h| {
            shape(name, h, 10.0, "m", "Level of the constant reference")
        },
        pub ref_amplitude: f64 = 301 => |name, h| {
            shape(name, h, 1.0, "m", "Amplitude of the sine and square references")
        },
        pub ref_sine_frequency: f64 = 302 => |name, h| {
            frequency(shape(name, h, 1.0, "Hz", "Frequency of the sine reference"))
        },
        pub ref_square_frequency: f64 = 303 => |name, h| {
            frequency(shape(name, h, 0.1, "Hz", "Frequency of the square reference"))
        },
        pub ref_offset: f64 = 304 => |name, h| {
            shape(name, h, 0.0, "m", "Offset of the sine and square references")
        },
        // The step time is when the reference steps, within a run.
        pub ref_step_time: f64 = 305 => |name, h| {
            shape(name, h, 20.0, "s", "Step time T of the step, staircase and crossing references")
                .min(0.0)
        },
    }
}

/// The position of a law on a plumbing in the gain parameters (plumbing-major).
pub fn combination_index(law: Law, plumbing: Plumbing) -> usize {
    plumbing.code() as usize * Law::ALL.len() + law.code() as usize
}

/// The parameters of a law on a plumbing: the tuned knobs, in their table order.
pub fn gain_knobs(law: Law, plumbing: Plumbing) -> Vec<&'static Knob> {
    ControllerConfig::knobs(law, plumbing)
        .into_iter()
        .filter(|k| k.is_tuned())
        .collect()
}

/// `pid.plain.kp`.
pub fn gain_name(law: Law, plumbing: Plumbing, knob: &Knob) -> String {
    format!("{law}.{plumbing}.{}", knob.name)
}

/// The gain parameters (name, value) that give the FMU `config`'s law, plumbing and gains:
/// what a master sets to fly another tune (a seed's result, a hand-edited gain).
pub fn gain_starts(config: &ControllerConfig) -> Vec<(String, f64)> {
    let (law, plumbing) = (config.law, config.plumbing);
    gain_knobs(law, plumbing)
        .into_iter()
        .map(|k| (gain_name(law, plumbing, k), (k.get)(config)))
        .collect()
}

fn knob_parameter(name: &str, h: Real, knob: &Knob, start: f64, description: &str) -> Variable {
    let v = Variable::parameter(name, h, start)
        .unit(knob.unit)
        .range(knob.min, knob.max)
        .describe(description);
    if knob.min_open {
        v.min_exclusive()
    } else {
        v
    }
}

fn laws() -> Enumeration {
    Enumeration::new("mav_control.Law", "The altitude laws", Law::ALL, |l| {
        (l.code(), l.slug(), l.label())
    })
}

fn plumbings() -> Enumeration {
    Enumeration::new(
        "mav_control.Plumbing",
        "The stages around a law",
        Plumbing::ALL,
        |p| (p.code(), p.slug(), p.label()),
    )
}

fn references() -> Enumeration {
    Enumeration::new(
        "mav_control.ReferenceChoice",
        "The altitude reference: the input or a shape of the paper's six",
        ReferenceChoice::ALL,
        |r| (r.code(), r.slug(), r.label()),
    )
}

pub fn info() -> ModelInfo {
    let mut v = Inputs::variables();
    v.extend(Outputs::variables());
    v.extend(Settings::variables());
    let defaults = ControllerConfig::default();
    for (i, k) in GENERAL_KNOBS.iter().enumerate() {
        v.push(knob_parameter(
            k.name,
            general(i),
            k,
            (k.get)(&defaults),
            k.description,
        ));
    }
    for &plumbing in Plumbing::ALL {
        for &law in Law::ALL {
            let tuned = ControllerConfig::tuned(law, plumbing);
            let c = combination_index(law, plumbing);
            for (i, k) in gain_knobs(law, plumbing).into_iter().enumerate() {
                v.push(knob_parameter(
                    &gain_name(law, plumbing, k),
                    gain(c, i),
                    k,
                    (k.get)(&tuned),
                    &format!(
                        "{} ({} on the {} plumbing)",
                        k.description,
                        law.label(),
                        plumbing
                    ),
                ));
            }
        }
    }
    ModelInfo {
        model_identifier: crate::MODEL_IDENTIFIER,
        model_name: "FWMAVController".into(),
        description: "Altitude controller of the four-wing flapping MAV: FCM-based adaptive fuzzy, PID, fixed fuzzy, ADRC or the paper's fuzzy law, on plain or shared plumbing, with attitude hold and mixer".into(),
        author: "fwmav".into(),
        version: env!("CARGO_PKG_VERSION").into(),
        variables: v,
        needs_resources: false,
        default_stop_time: 40.0,
        // The step the shipped gains were tuned at (do_step warns once at another).
        default_step_size: mav_control::tuned::tuned_step(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_gain_has_a_value_reference_in_its_block_and_a_unit_the_layer_knows() {
        for &plumbing in Plumbing::ALL {
            for &law in Law::ALL {
                let knobs = gain_knobs(law, plumbing);
                assert!(knobs.len() < GAINS_STRIDE as usize, "{law}/{plumbing}");
                for k in knobs {
                    assert!(
                        k.unit.is_empty() || fmi2_export::unit(k.unit).is_some(),
                        "{}: unit {:?}",
                        k.path,
                        k.unit
                    );
                }
            }
        }
        // Description::new checks that value references and names are unique.
        fmi2_export::Description::new(info()).expect("a valid variable table");
    }
}
