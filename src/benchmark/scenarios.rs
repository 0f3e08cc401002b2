//! The benchmark's seeded Monte-Carlo scenarios: a perturbed vehicle, disturbances, sensor
//! noise and a reference it can follow, and the sweep spec that flies every law and plumbing
//! on each of them.

use anyhow::anyhow;
use std::fmt::Write as _;

use fuzzy::SplitMix64;
use mav_control::{Law, Plumbing};
use mav_physics::{hover_amplitude_cycle_averaged, AeroMode, Plant, PlantInputs, PlantParams};

/// Ranges the scenarios are drawn from, uniformly.
pub const MASS_FACTOR: (f64, f64) = (0.75, 1.25);
pub const LIFT_SCALE: (f64, f64) = (0.8, 1.2);
pub const ACTUATOR_LAG: (f64, f64) = (0.02, 0.10);
pub const FLAP_FACTOR: (f64, f64) = (0.9, 1.1);
/// m/s, peak of the 1-cos gust; s, its start and length.
pub const GUST_PEAK: (f64, f64) = (0.5, 3.0);
pub const GUST_TIME: (f64, f64) = (5.0, 25.0);
pub const GUST_LENGTH: (f64, f64) = (0.5, 2.0);
/// m, standard deviation of the altitude noise.
pub const NOISE: (f64, f64) = (0.0, 0.02);
/// Fraction of the nominal mass; s, when it is picked up.
pub const PAYLOAD_FRACTION: (f64, f64) = (0.0, 0.15);
pub const PAYLOAD_TIME: (f64, f64) = (5.0, 25.0);
/// The share of the vehicle's climb rate and upward acceleration (with its payload) a
/// reference may ask for.
pub const FEASIBLE_FRACTION: f64 = 0.5;
/// s, every scenario's length.
pub const DURATION: f64 = 30.0;

/// What a vehicle can do upward: the binding direction, since lift ~ a |a| has far more
/// authority downward (reversed strokes) than upward.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// m/s^2, net upward acceleration at full amplitude from hover.
    pub acceleration: f64,
    /// m/s, the climb rate reached after 4 s at full amplitude.
    pub climb_rate: f64,
}

/// The limits of a vehicle (with its payload in `mass`), on the cycle-averaged physics.
pub fn limits(params: &PlantParams) -> anyhow::Result<Limits> {
    let hover = hover_amplitude_cycle_averaged(params);
    let full = mav_physics::AMPLITUDE_LIMIT_DEG;
    if !(hover.is_finite() && hover < full) {
        return Err(anyhow!(
            "a scenario vehicle cannot hover within {full} deg (needs {hover:.1} deg)"
        ));
    }
    let q = full / hover;
    let mut plant = Plant::new(
        PlantParams {
            amplitude_0: hover,
            ..params.clone()
        },
        AeroMode::CycleAveraged,
    )?;
    let inputs = PlantInputs {
        amp_deg: [full; 4],
        wind: [0.0; 3],
        payload: 0.0,
    };
    for _ in 0..400 {
        plant.step(&inputs, 0.01)?;
    }
    Ok(Limits {
        acceleration: params.gravity * (q * q - 1.0),
        climb_rate: -plant.outputs().v_b[2],
    })
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    Step,
    Ramp,
    Sine,
    Square,
}

impl Shape {
    pub fn name(self) -> &'static str {
        match self {
            Shape::Step => "step",
            Shape::Ramp => "ramp",
            Shape::Sine => "sine",
            Shape::Square => "square",
        }
    }
}

/// A reference in the sweep's `reference.*` terms (unused fields 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapedReference {
    pub shape: Shape,
    pub start: f64,
    pub end: f64,
    pub time: f64,
    pub duration: f64,
    pub amplitude: f64,
    pub frequency: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    pub index: usize,
    pub mass: f64,
    pub lift_scale: f64,
    pub actuator_time_constant: f64,
    pub flap_frequency: f64,
    pub gust_peak: f64,
    pub gust_axis: &'static str,
    pub gust_time: f64,
    pub gust_duration: f64,
    pub noise: f64,
    pub noise_seed: u64,
    pub payload: f64,
    pub payload_time: f64,
    pub reference: ShapedReference,
    /// The vehicle's limits with the payload on board, which the reference respects.
    pub limits: Limits,
}

fn draw(rng: &mut SplitMix64, (lo, hi): (f64, f64)) -> f64 {
    lo + (hi - lo) * rng.uniform()
}

/// A reference from a family the vehicle can follow: climb rates and accelerations within
/// [`FEASIBLE_FRACTION`] of its limits (a step or a square wave's edges ask for the limits,
/// but the square's half period leaves four times the transfer time to settle).
fn reference(rng: &mut SplitMix64, lim: &Limits) -> ShapedReference {
    let (v, a) = (
        FEASIBLE_FRACTION * lim.climb_rate,
        FEASIBLE_FRACTION * lim.acceleration,
    );
    let sign = if rng.uniform() < 0.5 { -1.0 } else { 1.0 };
    let none = ShapedReference {
        shape: Shape::Step,
        start: 0.0,
        end: 0.0,
        time: 0.0,
        duration: 0.0,
        amplitude: 0.0,
        frequency: 0.0,
    };
    let tau = std::f64::consts::TAU;
    match rng.below(4) {
        0 => ShapedReference {
            end: sign * draw(rng, (0.5, 3.0)),
            time: draw(rng, (1.0, 10.0)),
            ..none
        },
        1 => {
            let rise = sign * draw(rng, (1.0, 4.0));
            let rate = draw(rng, (0.2, 1.0)) * v;
            ShapedReference {
                shape: Shape::Ramp,
                end: rise,
                time: draw(rng, (1.0, 5.0)),
                duration: rise.abs() / rate,
                ..none
            }
        }
        2 => {
            let amplitude = draw(rng, (0.2, 1.0));
            let top = (v / (tau * amplitude))
                .min((a / amplitude).sqrt() / tau)
                .min(0.5);
            ShapedReference {
                shape: Shape::Sine,
                amplitude,
                frequency: draw(rng, (0.05f64.min(top), top)),
                ..none
            }
        }
        _ => {
            let amplitude = draw(rng, (0.2, 1.0));
            let transfer = (2.0 * (2.0 * amplitude / a).sqrt()).max(2.0 * amplitude / v);
            let top = (1.0 / (8.0 * transfer)).min(0.2);
            ShapedReference {
                shape: Shape::Square,
                amplitude,
                frequency: draw(rng, (0.05f64.min(top), top)),
                ..none
            }
        }
    }
}

/// `n` scenarios from `seed`, the same whatever else changes.
pub fn generate(n: usize, seed: u64) -> anyhow::Result<Vec<Scenario>> {
    let nominal = PlantParams::default();
    (0..n)
        .map(|index| {
            let mut rng = SplitMix64::new(fuzzy::rng::restart_seed(seed, index));
            let mass = nominal.mass * draw(&mut rng, MASS_FACTOR);
            let lift_scale = draw(&mut rng, LIFT_SCALE);
            let actuator_time_constant = draw(&mut rng, ACTUATOR_LAG);
            let flap_frequency = nominal.flap_frequency * draw(&mut rng, FLAP_FACTOR);
            let gust_peak = draw(&mut rng, GUST_PEAK);
            let gust_axis = ["x", "y", "z"][rng.below(3)];
            let gust_time = draw(&mut rng, GUST_TIME);
            let gust_duration = draw(&mut rng, GUST_LENGTH);
            let noise = draw(&mut rng, NOISE);
            let payload = nominal.mass * draw(&mut rng, PAYLOAD_FRACTION);
            let payload_time = draw(&mut rng, PAYLOAD_TIME);
            let loaded = PlantParams {
                mass: mass + payload,
                lift_scale,
                actuator_time_constant,
                flap_frequency,
                ..nominal.clone()
            };
            let limits = limits(&loaded)?;
            let reference = reference(&mut rng, &limits);
            Ok(Scenario {
                index,
                mass,
                lift_scale,
                actuator_time_constant,
                flap_frequency,
                gust_peak,
                gust_axis,
                gust_time,
                gust_duration,
                noise,
                noise_seed: rng.next_u64() >> 11,
                payload,
                payload_time,
                reference,
                limits,
            })
        })
        .collect()
}

/// The zip keys of the spec and each scenario's value (numbers as TOML writes them).
fn columns(scenarios: &[Scenario]) -> Vec<(&'static str, Vec<String>)> {
    let num = |f: &dyn Fn(&Scenario) -> f64| -> Vec<String> {
        scenarios.iter().map(|s| format!("{:?}", f(s))).collect()
    };
    vec![
        (
            "scenario",
            scenarios.iter().map(|s| s.index.to_string()).collect(),
        ),
        ("plant.mass", num(&|s| s.mass)),
        ("plant.lift_scale", num(&|s| s.lift_scale)),
        (
            "plant.actuator_time_constant",
            num(&|s| s.actuator_time_constant),
        ),
        ("plant.flap_frequency", num(&|s| s.flap_frequency)),
        ("disturbance.gust", num(&|s| s.gust_peak)),
        (
            "disturbance.gust_axis",
            scenarios
                .iter()
                .map(|s| format!("{:?}", s.gust_axis))
                .collect(),
        ),
        ("disturbance.gust_time", num(&|s| s.gust_time)),
        ("disturbance.gust_duration", num(&|s| s.gust_duration)),
        ("disturbance.payload", num(&|s| s.payload)),
        ("disturbance.payload_time", num(&|s| s.payload_time)),
        ("noise.altitude", num(&|s| s.noise)),
        (
            "noise.seed",
            scenarios.iter().map(|s| s.noise_seed.to_string()).collect(),
        ),
        (
            "reference.shape",
            scenarios
                .iter()
                .map(|s| format!("{:?}", s.reference.shape.name()))
                .collect(),
        ),
        ("reference.start", num(&|s| s.reference.start)),
        ("reference.end", num(&|s| s.reference.end)),
        ("reference.time", num(&|s| s.reference.time)),
        ("reference.duration", num(&|s| s.reference.duration)),
        ("reference.amplitude", num(&|s| s.reference.amplitude)),
        ("reference.frequency", num(&|s| s.reference.frequency)),
    ]
}

/// The plants of the benchmark, as the plant FMU's `model` codes.
pub const PLANTS: [(&str, i32); 2] = [("identified", 1), ("physics", 0)];

/// Seeded tunes per law the benchmark flies (rank 0 = shipped; the others give the spread).
pub fn ranks() -> usize {
    mav_control::tuned::shipped()
        .ok()
        .and_then(|t| t.combinations.iter().map(|c| c.runs.len()).min())
        .unwrap_or(1)
        .max(1)
}

/// The sweep spec (TOML) of the benchmark: every scenario (zipped) on every plant, law,
/// plumbing and seeded tune (a grid).
pub fn spec(scenarios: &[Scenario], ranks: usize) -> String {
    let quoted = |v: &[&str]| {
        v.iter()
            .map(|s| format!("{s:?}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut t = String::new();
    let _ = writeln!(
        t,
        "# Written by `fwmav benchmark`: {} scenarios, every law and plumbing on both plants.\n\
         # `scripts/sweep.py` runs it on a Dask cluster; `fwmav sweep` locally.\n\
         duration = {DURATION:?}\nstep = 0.01\n\n[grid]",
        scenarios.len()
    );
    let _ = writeln!(
        t,
        "\"plant.model\" = [{}]",
        PLANTS.map(|p| p.1.to_string()).join(", ")
    );
    let _ = writeln!(
        t,
        "plumbing = [{}]",
        quoted(&Plumbing::ALL.iter().map(|p| p.slug()).collect::<Vec<_>>())
    );
    let _ = writeln!(
        t,
        "law = [{}]",
        quoted(&Law::ALL.iter().map(|l| l.slug()).collect::<Vec<_>>())
    );
    let _ = writeln!(
        t,
        "gains_rank = [{}]\n\n[zip]",
        (0..ranks)
            .map(|r| r.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    for (key, values) in columns(scenarios) {
        let _ = writeln!(t, "{key:?} = [{}]", values.join(", "));
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scenarios_are_reproducible_within_their_ranges_and_feasible() {
        let a = generate(40, 7).unwrap();
        assert_eq!(a, generate(40, 7).unwrap());
        assert_ne!(a, generate(40, 8).unwrap());
        let m0 = PlantParams::default().mass;
        let mut shapes = std::collections::HashSet::new();
        for s in &a {
            assert!((MASS_FACTOR.0 * m0..=MASS_FACTOR.1 * m0).contains(&s.mass));
            assert!((LIFT_SCALE.0..=LIFT_SCALE.1).contains(&s.lift_scale));
            assert!((ACTUATOR_LAG.0..=ACTUATOR_LAG.1).contains(&s.actuator_time_constant));
            let r = &s.reference;
            let (v, acc) = (
                FEASIBLE_FRACTION * s.limits.climb_rate,
                FEASIBLE_FRACTION * s.limits.acceleration,
            );
            assert!(
                s.limits.climb_rate > 0.5 && s.limits.acceleration > 0.5,
                "{s:?}"
            );
            match r.shape {
                Shape::Sine => {
                    let w = std::f64::consts::TAU * r.frequency;
                    assert!(w * r.amplitude <= v + 1e-12, "{s:?}");
                    assert!(w * w * r.amplitude <= acc + 1e-12, "{s:?}");
                }
                Shape::Ramp => assert!((r.end - r.start).abs() / r.duration <= v + 1e-12),
                Shape::Square | Shape::Step => {}
            }
            shapes.insert(r.shape.name());
        }
        assert_eq!(shapes.len(), 4, "every family is drawn");
    }

    #[test]
    fn the_spec_is_one_the_sweep_accepts() {
        let scenarios = generate(3, 1).unwrap();
        let text = spec(&scenarios, 2);
        let shipped = crate::fmus::plant_and_controller();
        let s = crate::sweep::spec::Spec::parse(
            &text,
            std::path::PathBuf::new(),
            &shipped.plant.description,
            &shipped.controller.description,
        )
        .unwrap();
        assert_eq!(s.runs.len(), 3 * 2 * 2 * 5 * 2);
        assert_eq!(s.duration, DURATION);
    }
}
