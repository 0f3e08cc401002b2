//! The variable table of FWMAVController, declared once. The gains are derived from the
//! controller crate's knob tables: one parameter `<law>.<plumbing>.<knob>` per tuned knob of
//! every law on every plumbing, starting at its shipped value.

use fmi2_export::{Enumeration, ModelInfo, Start, VarType, Variable};
use mav_control::controller::GENERAL_KNOBS;
use mav_control::{ControllerConfig, Knob, Law, Plumbing, ReferenceChoice};

pub mod vr {
    pub const ALTITUDE_REF: u32 = 1;
    pub const ALTITUDE: u32 = 2;
    pub const ROLL: u32 = 3;
    pub const PITCH: u32 = 4;
    pub const RATES: [u32; 3] = [5, 6, 7];
    pub const AMPS: [u32; 4] = [100, 101, 102, 103];
    pub const ERROR: u32 = 104;
    pub const ERROR_RATE: u32 = 105;
    pub const REFERENCE_VALUE: u32 = 106;
    pub const LAW: u32 = 200;
    pub const REFERENCE: u32 = 201;
    pub const PLUMBING: u32 = 202;
    pub const COUPLING_DELAY: u32 = 203;
    pub const REF_LEVEL: u32 = 300;
    pub const REF_AMPLITUDE: u32 = 301;
    pub const REF_SINE_FREQUENCY: u32 = 302;
    pub const REF_SQUARE_FREQUENCY: u32 = 303;
    pub const REF_OFFSET: u32 = 304;
    pub const REF_STEP_TIME: u32 = 305;
    const GENERAL_BASE: u32 = 400;
    const GAINS_BASE: u32 = 1000;
    /// Value references per law and plumbing.
    pub const GAINS_STRIDE: u32 = 100;

    /// The value reference of `GENERAL_KNOBS[i]`.
    pub const fn general(i: usize) -> u32 {
        GENERAL_BASE + i as u32
    }

    /// The value reference of the `i`-th tuned knob of the combination `combination`
    /// ([`super::combination_index`]).
    pub const fn gain(combination: usize, i: usize) -> u32 {
        GAINS_BASE + GAINS_STRIDE * combination as u32 + i as u32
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

fn knob_parameter(name: &str, vr: u32, knob: &Knob, start: f64, description: &str) -> Variable {
    let v = Variable::parameter(name, vr, Start::Real(start))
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
    let mut v = vec![
        Variable::input("altitude_ref", vr::ALTITUDE_REF, Start::Real(0.0))
            .unit("m")
            .describe("Altitude reference, used when reference = 0"),
        Variable::input("altitude", vr::ALTITUDE, Start::Real(0.0))
            .unit("m")
            .describe("Measured altitude, positive up (connect the plant's altitude)"),
        Variable::input("roll", vr::ROLL, Start::Real(0.0))
            .unit("rad")
            .describe("Measured roll, positive = right wing down"),
        Variable::input("pitch", vr::PITCH, Start::Real(0.0))
            .unit("rad")
            .describe("Measured pitch, positive = nose up"),
    ];
    for (&r, axis) in vr::RATES.iter().zip(["x (roll)", "y (pitch)", "z (yaw)"]) {
        let name = format!("w_b{}", &axis[..1]);
        v.push(
            Variable::input(&name, r, Start::Real(0.0))
                .unit("rad/s")
                .describe(&format!("Measured body rate about {axis}, FRD body frame")),
        );
    }
    let wings = ["front-left", "rear-left", "front-right", "rear-right"];
    for (i, (&r, wing)) in vr::AMPS.iter().zip(wings).enumerate() {
        v.push(
            Variable::output(&format!("amp_{}", i + 1), r, VarType::Real)
                .unit("deg")
                .describe(&format!(
                    "Flapping amplitude command of wing {} ({wing})",
                    i + 1
                )),
        );
    }
    v.push(
        Variable::output("error", vr::ERROR, VarType::Real)
            .unit("m")
            .describe("e = z_ref - z at the start of the step, what the law acted on"),
    );
    v.push(
        Variable::output("error_rate", vr::ERROR_RATE, VarType::Real)
            .unit("m/s")
            .describe("de/dt from the plumbing's measurement stage: a filtered derivative of the error (plain), the reference rate minus the observer's climb rate (shared)"),
    );
    v.push(
        Variable::output("reference_value", vr::REFERENCE_VALUE, VarType::Real)
            .unit("m")
            .describe("The altitude reference at the end of the step (r(t + h)), the time the plant's altitude after the same step refers to; after initialization r(0). With reference = input: the altitude_ref input the step held"),
    );
    v.push(
        Variable::parameter("law", vr::LAW, Start::Integer(Law::default().code()))
            .enumeration(laws())
            .describe("The altitude law; its gains are the parameters <law>.<plumbing>.*"),
    );
    v.push(
        Variable::parameter(
            "plumbing",
            vr::PLUMBING,
            Start::Integer(Plumbing::default().code()),
        )
        .enumeration(plumbings())
        .describe("The stages around the law (plain: e and a filtered de/dt in, a collective linear in degrees out; shared: climb-rate observer, braking-curve demand, lift-law inversion, learned offset)"),
    );
    v.push(
        Variable::parameter("coupling_delay", vr::COUPLING_DELAY, Start::Boolean(true))
            .describe("The master applies a command one communication step after the step that computed it (Jacobi coupling, as FMPy's SSP simulation, libcosim and fwmav do); the observers model that delay"),
    );
    v.push(
        Variable::parameter(
            "reference",
            vr::REFERENCE,
            Start::Integer(ReferenceChoice::Input.code()),
        )
        .enumeration(references())
        .describe("The altitude reference the controller follows"),
    );
    // A frequency is above 0 and at most the 50 Hz Nyquist frequency of the tuned 0.01 s step;
    // the step time is when the reference steps, within a run.
    let nyquist = 0.5 / mav_control::tuned::tuned_step();
    let shape = |name: &str, vr: u32, start: f64, unit: &str, description: &str| {
        Variable::parameter(name, vr, Start::Real(start))
            .unit(unit)
            .describe(description)
    };
    v.extend([
        shape(
            "ref_level",
            vr::REF_LEVEL,
            10.0,
            "m",
            "Level of the constant reference",
        ),
        shape(
            "ref_amplitude",
            vr::REF_AMPLITUDE,
            1.0,
            "m",
            "Amplitude of the sine and square references",
        ),
        shape(
            "ref_sine_frequency",
            vr::REF_SINE_FREQUENCY,
            1.0,
            "Hz",
            "Frequency of the sine reference",
        )
        .range(0.0, nyquist)
        .min_exclusive(),
        shape(
            "ref_square_frequency",
            vr::REF_SQUARE_FREQUENCY,
            0.1,
            "Hz",
            "Frequency of the square reference",
        )
        .range(0.0, nyquist)
        .min_exclusive(),
        shape(
            "ref_offset",
            vr::REF_OFFSET,
            0.0,
            "m",
            "Offset of the sine and square references",
        ),
        shape(
            "ref_step_time",
            vr::REF_STEP_TIME,
            20.0,
            "s",
            "Step time T of the step, staircase and crossing references",
        )
        .min(0.0),
    ]);
    let defaults = ControllerConfig::default();
    for (i, k) in GENERAL_KNOBS.iter().enumerate() {
        v.push(knob_parameter(
            k.name,
            vr::general(i),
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
                    vr::gain(c, i),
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
                assert!(knobs.len() < vr::GAINS_STRIDE as usize, "{law}/{plumbing}");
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
