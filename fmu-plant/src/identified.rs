//! The identified plant (`model = 1`): one Takagi-Sugeno NARX model per body velocity and
//! rate, stepped at the identification sample time, with the same pose kinematics as the
//! physics plant turning v_b and w_b into altitude, position and attitude.
//!
//! File format (JSON): `{"format": "fwmav-identified-plant", "version": 1, "sample_time": h,
//! "inputs": ["amp_1", ..], "outputs": ["v_bx", .., "w_bz"], "models": [<fuzzy model>, ..]}`,
//! each model in the `fuzzy` crate's versioned format with the four amplitudes as inputs and
//! its output alone. A model may also take the attitude, roll and pitch (rad, read off the
//! pose the plant integrates), after the amplitudes: the lateral velocities integrate the
//! tilt, which no output carries. A model may take the amplitudes lift-shaped, `lift_1`..
//! `lift_4` = a |a| / 90 deg, in their place: the lift goes as a |a|, so on these inputs it is
//! linear and a local linear consequent can match it over the whole range up to the full climb.
//! A model may take its own output times the mean |amplitude| last (`damping`). The file may
//! give `actuator_time_constant` (s, absent = 0): every model then sees the amplitudes through
//! that first-order lag ([`Actuator`]), the wing actuators' state rather than the commands.
//! After all of these a model may take products of two signals at k ([`Product`], named
//! `"a*b"`, e.g. `"w_by*v_bz"`), evaluated from the plant's own state; a name outside their
//! vocabulary is refused when the file is read.

use fuzzy::{NarxModel, NarxSimulator};
use mav_physics::Pose;
use serde::{Deserialize, Serialize};

pub const FORMAT: &str = "fwmav-identified-plant";
pub const VERSION: u64 = 1;
pub const INPUTS: [&str; 4] = ["amp_1", "amp_2", "amp_3", "amp_4"];
pub const OUTPUTS: [&str; 6] = ["v_bx", "v_by", "v_bz", "w_bx", "w_by", "w_bz"];
/// The attitude a model may take as inputs besides the amplitudes, rad.
pub const ATTITUDE: [&str; 2] = ["roll", "pitch"];

/// The amplitudes lift-shaped ([`lift_shaped`]), which a model may take in their place.
pub const LIFT: [&str; 4] = ["lift_1", "lift_2", "lift_3", "lift_4"];

/// An amplitude (deg) in the form a model with [`LIFT`] inputs takes it: a |a| / 90, still in
/// deg and equal to a at the full amplitude, proportional to the lift it makes.
pub fn lift_shaped(amp_deg: f64) -> f64 {
    amp_deg * amp_deg.abs() / mav_physics::AMPLITUDE_LIMIT_DEG
}

/// Whether a model with these inputs takes the amplitudes lift-shaped.
fn takes_lift(names: &[String]) -> bool {
    names.first().is_some_and(|n| n == LIFT[0])
}

/// The damping input a model may take last: its own output at k times the mean |amplitude|
/// over 90 deg ([`damping_gain`]).
pub const DAMPING: &str = "damping";

/// The damping input of a model is its output at k times this gain of the amplitudes, the
/// mean |amplitude| / 90 deg: the flapping wings' counter-force (and torque) goes as |a| times
/// the velocity (rate), so the vehicle's time constants shrink as the amplitudes grow; as an
/// input this product lets a local linear consequent follow it.
pub fn damping_gain(amp_deg: [f64; 4]) -> f64 {
    let mean_abs = amp_deg.iter().map(|a| a.abs()).sum::<f64>() / amp_deg.len() as f64;
    mean_abs / mav_physics::AMPLITUDE_LIMIT_DEG
}

/// The signals a product input multiplies, besides the six outputs: the attitude raw and
/// through the sines and cosines of the gravity projection, rad.
pub const ANGLES: [&str; 6] = [
    "roll",
    "pitch",
    "sin_roll",
    "cos_roll",
    "sin_pitch",
    "cos_pitch",
];

/// |a_i| / 90 deg of each amplitude as the models see it: the flapping wing's damping force
/// goes as |a| times the air's velocity at the wing.
pub const ABS: [&str; 4] = ["abs_1", "abs_2", "abs_3", "abs_4"];

/// What a model's inputs are evaluated from at sample k: the outputs at k (the recorded ones
/// in training, the model's own in the plant), the attitude at k, rad, and the amplitudes the
/// models see over the sample (through the actuator lag where the file declares one), deg.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub outputs: [f64; 6],
    pub roll: f64,
    pub pitch: f64,
    pub amplitudes: [f64; 4],
}

impl Sample {
    /// At rest, level, with every amplitude at `amp_deg`.
    pub fn at_rest(amp_deg: f64) -> Sample {
        Sample {
            outputs: [0.0; 6],
            roll: 0.0,
            pitch: 0.0,
            amplitudes: [amp_deg; 4],
        }
    }
}

/// One signal of a product input ([`Product`]).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Factor {
    Output(usize),
    Angle(usize),
    Abs(usize),
    Lift(usize),
}

impl Factor {
    fn parse(name: &str) -> Option<Factor> {
        let at = |list: &[&str]| list.iter().position(|n| *n == name);
        at(&OUTPUTS)
            .map(Factor::Output)
            .or_else(|| at(&ANGLES).map(Factor::Angle))
            .or_else(|| at(&ABS).map(Factor::Abs))
            .or_else(|| at(&LIFT).map(Factor::Lift))
    }

    fn value(self, s: &Sample) -> f64 {
        match self {
            Factor::Output(o) => s.outputs[o],
            Factor::Angle(i) => [
                s.roll,
                s.pitch,
                s.roll.sin(),
                s.roll.cos(),
                s.pitch.sin(),
                s.pitch.cos(),
            ][i],
            Factor::Abs(i) => s.amplitudes[i].abs() / mav_physics::AMPLITUDE_LIMIT_DEG,
            Factor::Lift(i) => lift_shaped(s.amplitudes[i]),
        }
    }
}

/// A product input, `"a*b"`: two signals at sample k multiplied, each an output
/// ([`OUTPUTS`]), an angle ([`ANGLES`]), an |amplitude| ([`ABS`]) or a lift-shaped amplitude
/// ([`LIFT`]). The physics' regressors are such products: the Coriolis terms of the velocities
/// (w_by*v_bz in v_bx's), the gravity projection (cos_pitch*sin_roll in v_by's), each wing's
/// damping force, |a_i| times the air's velocity at it (abs_1*v_by), and the gyroscopic terms
/// of the rates (w_bx*w_bz).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Product([Factor; 2]);

impl Product {
    /// The product named `name`, or why it is not one.
    pub fn parse(name: &str) -> Result<Product, String> {
        let (a, b) = name
            .split_once('*')
            .ok_or_else(|| format!("{name:?} is not a product of two signals \"a*b\""))?;
        let factor = |f: &str| {
            Factor::parse(f).ok_or_else(|| {
                format!(
                    "{name:?}: {f:?} is not a signal a product may take ({})",
                    vocabulary().join(", ")
                )
            })
        };
        Ok(Product([factor(a)?, factor(b)?]))
    }

    pub fn value(&self, s: &Sample) -> f64 {
        self.0[0].value(s) * self.0[1].value(s)
    }

    /// Whether it takes output `o`: in a free run of that output's model, the simulated one.
    pub fn takes_output(&self, o: usize) -> bool {
        self.0.contains(&Factor::Output(o))
    }
}

/// Every signal a product may take.
fn vocabulary() -> Vec<&'static str> {
    OUTPUTS
        .iter()
        .chain(&ANGLES)
        .chain(&ABS)
        .chain(&LIFT)
        .copied()
        .collect()
}

/// The inputs a model may have, in order: the amplitudes (raw or lift-shaped), maybe the
/// attitude, maybe the damping (the products follow them, [`Layout::of`]).
fn allowed_inputs(names: &[String]) -> bool {
    let amplitudes = if takes_lift(names) { &LIFT } else { &INPUTS };
    let damped = names.last().is_some_and(|n| n == DAMPING);
    let rest = &names[..names.len() - usize::from(damped)];
    let all = amplitudes.iter().chain(&ATTITUDE);
    (rest.len() == INPUTS.len() || rest.len() == INPUTS.len() + ATTITUDE.len())
        && rest.iter().zip(all).all(|(n, w)| n == w)
}

/// A model's inputs as its input names lay them out, read once: what [`Layout::evaluate`]
/// computes at every sample. Training (`fwmav identify`) and the plant both evaluate them
/// through it, so that the plant flies the model that was scored.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    lift: bool,
    attitude: bool,
    damping: bool,
    products: Vec<Product>,
}

impl Layout {
    /// The layout of `names`: the amplitudes, maybe the attitude and the damping, then any
    /// number of products; or which name is not.
    pub fn of(names: &[String]) -> Result<Layout, String> {
        let start = names
            .iter()
            .position(|n| n.contains('*'))
            .unwrap_or(names.len());
        let (plain, products) = names.split_at(start);
        if !allowed_inputs(plain) {
            return Err(format!(
                "inputs {names:?} are not a layout a model may take"
            ));
        }
        let products = products
            .iter()
            .map(|n| Product::parse(n).map_err(|e| format!("input {e}")))
            .collect::<Result<_, _>>()?;
        Ok(Layout {
            lift: takes_lift(plain),
            attitude: plain.get(INPUTS.len()).is_some_and(|a| a == ATTITUDE[0]),
            damping: plain.last().is_some_and(|d| d == DAMPING),
            products,
        })
    }

    /// The inputs at sample `s` of the model whose output is `OUTPUTS[own]`, into `u`.
    pub fn evaluate(&self, own: usize, s: &Sample, u: &mut Vec<f64>) {
        u.clear();
        if self.lift {
            u.extend(s.amplitudes.map(lift_shaped));
        } else {
            u.extend(s.amplitudes);
        }
        if self.attitude {
            u.extend([s.roll, s.pitch]);
        }
        if self.damping {
            u.push(s.outputs[own] * damping_gain(s.amplitudes));
        }
        u.extend(self.products.iter().map(|p| p.value(s)));
    }
}

/// [`Layout::evaluate`] once, for a model with input names `names`.
pub fn evaluate_inputs(
    names: &[String],
    own: usize,
    s: &Sample,
    u: &mut Vec<f64>,
) -> Result<(), String> {
    Layout::of(names)?.evaluate(own, s, u);
    Ok(())
}

/// The six models of a plant file, checked.
#[derive(Clone, Debug)]
pub struct PlantModel {
    pub sample_time: f64,
    pub models: Vec<NarxModel>,
    /// s, the lag of the actuators the models see the amplitudes through; 0 = the commands.
    pub actuator_time_constant: f64,
}

/// The wing actuators as the models see them: a first-order lag of the commanded amplitudes,
/// sampled at the model's sample time. What a model takes over sample k is the mean of the
/// actuator state over it (the lift over the sample acts through that mean, not through the
/// state at either end).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Actuator {
    /// e^(-h / tau): how much of the state is left after one sample.
    decay: f64,
    /// (tau / h) (1 - decay): how much of the starting state the sample's mean keeps.
    mean_keeps: f64,
    state: [f64; 4],
}

impl Actuator {
    /// At rest at `amp0` on every wing; `tau` = 0 passes the commands through.
    pub fn new(tau: f64, h: f64, amp0: f64) -> Self {
        let (decay, mean_keeps) = if tau > 0.0 {
            let decay = (-h / tau).exp();
            (decay, tau / h * (1.0 - decay))
        } else {
            (0.0, 0.0)
        };
        Actuator {
            decay,
            mean_keeps,
            state: [amp0; 4],
        }
    }

    /// The mean amplitudes over one sample with `cmd` held, and the state moved to its end.
    pub fn step(&mut self, cmd: [f64; 4]) -> [f64; 4] {
        let mut mean = [0.0; 4];
        for ((m, x), c) in mean.iter_mut().zip(&mut self.state).zip(cmd) {
            *m = c + self.mean_keeps * (*x - c);
            *x = c + self.decay * (*x - c);
        }
        mean
    }
}

/// Write the file of a plant model.
pub fn bundle(plant: &PlantModel) -> Result<String, String> {
    let mut parsed = Vec::new();
    for m in &plant.models {
        let text = m.to_json().map_err(|e| e.to_string())?;
        parsed.push(serde_json::from_str::<serde_json::Value>(&text).map_err(|e| e.to_string())?);
    }
    let mut doc = serde_json::json!({
        "format": FORMAT,
        "version": VERSION,
        "description": "Identified model of the four-wing MAV: one TS (or ARX) NARX model per output, inputs are the four flapping amplitudes in deg",
        "sample_time": plant.sample_time,
        "inputs": INPUTS,
        "outputs": OUTPUTS,
        "models": parsed,
    });
    // Written only where there is a lag, so that a file without one reads as before.
    if plant.actuator_time_constant > 0.0 {
        doc["actuator_time_constant"] = plant.actuator_time_constant.into();
    }
    serde_json::to_string_pretty(&doc).map_err(|e| e.to_string())
}

impl PlantModel {
    pub fn from_json(text: &str) -> Result<PlantModel, String> {
        let doc: serde_json::Value =
            serde_json::from_str(text).map_err(|e| format!("not JSON: {e}"))?;
        let field = |k: &str| doc.get(k).ok_or_else(|| format!("missing field {k:?}"));
        if field("format")?.as_str() != Some(FORMAT) {
            return Err(format!(
                "format is {}, expected \"{FORMAT}\"",
                field("format")?
            ));
        }
        if field("version")?.as_u64() != Some(VERSION) {
            return Err(format!(
                "version {} is not supported (this FMU reads {VERSION})",
                field("version")?
            ));
        }
        let names = |k: &str| -> Result<Vec<String>, String> {
            serde_json::from_value(field(k)?.clone()).map_err(|e| format!("{k}: {e}"))
        };
        if names("inputs")? != INPUTS || names("outputs")? != OUTPUTS {
            return Err(format!("inputs must be {INPUTS:?} and outputs {OUTPUTS:?}"));
        }
        let sample_time = field("sample_time")?
            .as_f64()
            .filter(|h| h.is_finite() && *h > 0.0)
            .ok_or("sample_time must be a positive number")?;
        let actuator_time_constant = match doc.get("actuator_time_constant") {
            None => 0.0,
            Some(v) => v
                .as_f64()
                .filter(|t| t.is_finite() && *t >= 0.0)
                .ok_or("actuator_time_constant must be a number >= 0 (s)")?,
        };
        let list = field("models")?.as_array().ok_or("models must be a list")?;
        if list.len() != OUTPUTS.len() {
            return Err(format!(
                "models holds {} models, expected one per output ({})",
                list.len(),
                OUTPUTS.len()
            ));
        }
        let mut models = Vec::new();
        for (value, name) in list.iter().zip(OUTPUTS) {
            let m = NarxModel::from_json(&value.to_string())
                .map_err(|e| format!("model of {name}: {e}"))?;
            if m.output_names != [name] {
                return Err(format!("model of {name} has outputs {:?}", m.output_names));
            }
            Layout::of(&m.input_names).map_err(|e| format!("model of {name}: {e}"))?;
            models.push(m);
        }
        Ok(PlantModel {
            sample_time,
            models,
            actuator_time_constant,
        })
    }

    /// The model's hover trim, deg: the amplitude, equal on all four wings, at which it holds
    /// altitude from rest, found by bisection in `lo..hi` on the altitude gained over one
    /// second. None when that does not change sign over the interval. A model whose trim is
    /// off from the vehicle's makes every controller trimmed for the vehicle fly it with a
    /// steady offset to learn or integrate away.
    pub fn hover_amplitude(&self, lo: f64, hi: f64) -> Result<Option<f64>, String> {
        let steps = (1.0 / self.sample_time).round().max(1.0) as usize;
        let climb = |a: f64| -> Result<f64, String> {
            let pose = Pose::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
            let mut p = IdentifiedPlant::new(self.clone(), pose, a)?;
            for _ in 0..steps {
                p.step([a; 4], self.sample_time)?;
            }
            Ok(p.pose().altitude())
        };
        let (mut lo, mut hi) = (lo, hi);
        let (c_lo, c_hi) = (climb(lo)?, climb(hi)?);
        if !(c_lo.is_finite() && c_hi.is_finite()) || c_lo.signum() == c_hi.signum() {
            return Ok(None);
        }
        let rising = c_hi > c_lo;
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if (climb(mid)? > 0.0) == rising {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Ok(Some(0.5 * (lo + hi)))
    }
}

/// A running identified plant.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct IdentifiedPlant {
    sample_time: f64,
    sims: Vec<NarxSimulator>,
    actuator: Actuator,
    pose: Pose,
    v_b: [f64; 3],
    w_b: [f64; 3],
    /// Scratch for one model's inputs, so that a step does not allocate.
    #[serde(skip)]
    inputs: Vec<f64>,
    /// Each model's input layout, read from its names at the first step after the plant was
    /// made or deserialized, not at every sample.
    #[serde(skip)]
    layouts: Vec<Layout>,
}

impl IdentifiedPlant {
    /// At rest at the given pose, with the input history at `amp0` on all wings.
    pub fn new(model: PlantModel, pose: Pose, amp0: f64) -> Result<Self, String> {
        let (roll, pitch, _) = pose.euler();
        let at_rest = Sample {
            roll,
            pitch,
            ..Sample::at_rest(amp0)
        };
        let mut inputs = Vec::new();
        let sims = model
            .models
            .into_iter()
            .enumerate()
            .map(|(o, m)| {
                evaluate_inputs(&m.input_names, o, &at_rest, &mut inputs)?;
                NarxSimulator::new(m, &[0.0], &inputs).map_err(|e| e.to_string())
            })
            .collect::<Result<_, String>>()?;
        Ok(IdentifiedPlant {
            sample_time: model.sample_time,
            sims,
            actuator: Actuator::new(model.actuator_time_constant, model.sample_time, amp0),
            pose,
            v_b: [0.0; 3],
            w_b: [0.0; 3],
            inputs,
            layouts: Vec::new(),
        })
    }

    pub fn sample_time(&self) -> f64 {
        self.sample_time
    }

    /// Advance by `h`, a whole number of sample times, with the amplitudes held.
    pub fn step(&mut self, amp_deg: [f64; 4], h: f64) -> Result<(), String> {
        if self.layouts.len() != self.sims.len() {
            self.layouts = self
                .sims
                .iter()
                .map(|sim| Layout::of(&sim.model().input_names))
                .collect::<Result<_, _>>()?;
        }
        for _ in 0..samples(h, self.sample_time)? {
            let (roll, pitch, _) = self.pose.euler();
            let [v_bx, v_by, v_bz] = self.v_b;
            let [w_bx, w_by, w_bz] = self.w_b;
            let sample = Sample {
                outputs: [v_bx, v_by, v_bz, w_bx, w_by, w_bz],
                roll,
                pitch,
                amplitudes: self.actuator.step(amp_deg),
            };
            let mut y = [0.0; 6];
            for (o, (sim, layout)) in self.sims.iter_mut().zip(&self.layouts).enumerate() {
                layout.evaluate(o, &sample, &mut self.inputs);
                y[o] = sim.step(&self.inputs)[0];
            }
            self.v_b = [y[0], y[1], y[2]];
            self.w_b = [y[3], y[4], y[5]];
            self.pose.integrate(self.v_b, self.w_b, self.sample_time);
        }
        Ok(())
    }

    pub fn v_b(&self) -> [f64; 3] {
        self.v_b
    }

    pub fn w_b(&self) -> [f64; 3] {
        self.w_b
    }

    pub fn pose(&self) -> &Pose {
        &self.pose
    }
}

/// The number of samples of `ts` in a step of `h`: a whole number, at least one and no more
/// than the physics plant's sub-steps in one step.
fn samples(h: f64, ts: f64) -> Result<usize, String> {
    let n = (h / ts).round();
    if n.is_nan() || n < 1.0 || (n * ts - h).abs() > 1e-9 * h.max(1.0) {
        return Err(format!(
            "the identified model runs at its sample time {ts} s: use a communication step that is a whole multiple of it (got {h})"
        ));
    }
    if n > mav_physics::MAX_SUBSTEPS {
        return Err(format!(
            "a step of {h} s is {n} samples of {ts} s, more than the {} one step may take; use smaller steps",
            mav_physics::MAX_SUBSTEPS
        ));
    }
    Ok(n as usize)
}

/// How the flown vehicle differs from the one the model was identified on (the default
/// `PlantParams`), applied where the model can feel it, at its inputs. Lift goes as
/// C_L f^2 a |a| against the weight (m + payload) g, so a vehicle with `lift_scale` k, flap
/// frequency f and mass m behaves, to the model, like the identified one at amplitudes
/// a sqrt(k (f / f0)^2 m0 / (m + payload)); an actuator slower than the identified one's adds
/// a first-order lag of the difference (a faster one cannot be undone: the model's own lag
/// stays). Wind has no such equivalent and does not act.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct VehicleChange {
    /// k (f / f0)^2.
    pub lift_ratio: f64,
    /// m0, kg.
    pub identified_mass: f64,
    /// m, kg.
    pub mass: f64,
    /// s, the lag beyond the identified vehicle's.
    pub extra_lag: f64,
}

impl VehicleChange {
    /// The change from the identified vehicle to one with parameters `p`.
    pub fn from_params(p: &mav_physics::PlantParams) -> Self {
        let nominal = mav_physics::PlantParams::default();
        let f = p.flap_frequency / nominal.flap_frequency;
        VehicleChange {
            lift_ratio: p.lift_scale * f * f,
            identified_mass: nominal.mass,
            mass: p.mass,
            extra_lag: (p.actuator_time_constant - nominal.actuator_time_constant).max(0.0),
        }
    }

    /// The amplitude factor with `payload` kg on board.
    pub fn amplitude_factor(&self, payload: f64) -> f64 {
        (self.lift_ratio * self.identified_mass / (self.mass + payload)).sqrt()
    }
}

/// An identified plant flying a changed vehicle ([`VehicleChange`]).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct IdentifiedVehicle {
    pub plant: IdentifiedPlant,
    pub change: VehicleChange,
    /// The scaled amplitudes through the extra lag, deg.
    lagged: [f64; 4],
}

impl IdentifiedVehicle {
    /// At rest at `pose` with the commands at `amp0` and `payload0` kg on board. The model's
    /// input history and actuator start where the changed vehicle puts them, at the scaled
    /// amplitude, so a vehicle at rest at its own trim starts at the model's.
    pub fn new(
        model: PlantModel,
        pose: Pose,
        change: VehicleChange,
        amp0: f64,
        payload0: f64,
    ) -> Result<Self, String> {
        let scaled = amp0 * change.amplitude_factor(payload0);
        Ok(IdentifiedVehicle {
            plant: IdentifiedPlant::new(model, pose, scaled)?,
            change,
            lagged: [scaled; 4],
        })
    }

    /// Advance by `h` (a whole number of sample times) with the amplitudes and payload held.
    pub fn step(&mut self, amp_deg: [f64; 4], payload: f64, h: f64) -> Result<(), String> {
        let ts = self.plant.sample_time();
        let n = samples(h, ts)?;
        let k = self.change.amplitude_factor(payload);
        let tau = self.change.extra_lag;
        for _ in 0..n {
            for (l, a) in self.lagged.iter_mut().zip(amp_deg) {
                let target = k * a;
                *l = if tau > 0.0 {
                    *l + ts / (tau + ts) * (target - *l)
                } else {
                    target
                };
            }
            self.plant.step(self.lagged, ts)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shipped() -> PlantModel {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/resources/identified_model.json"
        );
        PlantModel::from_json(&std::fs::read_to_string(path).expect("the shipped model"))
            .expect("a valid model")
    }

    fn climb_over_one_second(model: &PlantModel, a: f64) -> f64 {
        let pose = Pose::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let mut p = IdentifiedPlant::new(model.clone(), pose, a).expect("a valid start");
        for _ in 0..100 {
            p.step([a; 4], 0.01).expect("a step");
        }
        p.pose().altitude()
    }

    #[test]
    fn the_actuator_lags_the_commands_by_its_time_constant() {
        // No lag: the commands themselves.
        let mut none = Actuator::new(0.0, 0.01, 60.0);
        assert_eq!(
            none.step([90.0, -90.0, 0.0, 30.0]),
            [90.0, -90.0, 0.0, 30.0]
        );
        // 0.05 s at 0.01 s, a step from 60 to 90 deg: after one time constant (5 samples)
        // the state has come 1 - 1/e of the way; each sample's mean lies between its ends.
        let mut lag = Actuator::new(0.05, 0.01, 60.0);
        let mut before = 60.0;
        for _ in 0..5 {
            let mean = lag.step([90.0; 4])[0];
            assert!(before < mean && mean < lag.state[0], "{before} {mean}");
            before = lag.state[0];
        }
        let want = 90.0 - 30.0 * (-1.0f64).exp();
        assert!((lag.state[0] - want).abs() < 1e-12, "{}", lag.state[0]);
    }

    #[test]
    fn a_model_may_take_the_lift_shaped_amplitudes_and_the_damping() {
        let names = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert!(allowed_inputs(&names(&INPUTS)));
        assert!(allowed_inputs(&names(&LIFT)));
        let mut all = names(&LIFT);
        all.extend(names(&ATTITUDE));
        all.push(DAMPING.into());
        assert!(allowed_inputs(&all));
        // Mixed forms, or the damping anywhere but last, are refused.
        let mut mixed = names(&INPUTS);
        mixed[3] = LIFT[3].into();
        assert!(!allowed_inputs(&mixed));
        let mut early = names(&INPUTS);
        early.push(DAMPING.into());
        early.extend(names(&ATTITUDE));
        assert!(!allowed_inputs(&early));
        assert_eq!(lift_shaped(-90.0), -90.0);
        assert_eq!(lift_shaped(45.0), 22.5);
        assert_eq!(damping_gain([90.0, -90.0, 45.0, 45.0]), 0.75);
    }

    #[test]
    fn a_product_multiplies_its_two_signals_at_the_sample() {
        let s = Sample {
            outputs: [0.5, -1.0, 2.0, 0.25, -0.75, 3.0],
            roll: 0.3,
            pitch: -0.2,
            amplitudes: [90.0, -45.0, 30.0, 60.0],
        };
        let value = |name: &str| Product::parse(name).expect(name).value(&s);
        assert_eq!(value("w_by*v_bz"), -1.5);
        assert_eq!(value("v_bx*v_bx"), 0.25);
        assert_eq!(value("cos_pitch*sin_roll"), 0.2f64.cos() * 0.3f64.sin());
        assert_eq!(value("roll*pitch"), 0.3 * -0.2);
        assert_eq!(value("cos_roll*sin_pitch"), 0.3f64.cos() * -(0.2f64.sin()));
        // |-45| / 90 times v_by.
        assert_eq!(value("abs_2*v_by"), -0.5);
        assert_eq!(value("lift_2*w_bz"), -22.5 * 3.0);
        assert!(Product::parse("w_bz*v_by").unwrap().takes_output(1));
        assert!(!Product::parse("w_bz*v_by").unwrap().takes_output(0));
        // Anything but two signals of the vocabulary is refused, naming the bad one.
        for (bad, named) in [
            ("w_by", "a*b"),
            ("w_by*q", "\"q\""),
            ("w_by*v_bz*v_bx", "\"v_bz*v_bx\""),
            ("amp_1*v_bx", "\"amp_1\""),
            ("w_by *v_bz", "\"w_by \""),
            ("damping*v_bx", "\"damping\""),
        ] {
            let e = Product::parse(bad).unwrap_err();
            assert!(e.contains(named) && e.contains(bad), "{bad}: {e}");
        }
    }

    #[test]
    fn products_come_after_the_other_inputs_and_are_evaluated_there() {
        let names = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let mut good = names(&LIFT);
        good.push(DAMPING.into());
        good.extend(names(&["w_by*v_bz", "abs_1*v_by"]));
        assert_eq!(Layout::of(&good).map(drop), Ok(()));
        let s = Sample {
            outputs: [0.0, 2.0, -1.0, 0.0, 0.5, 0.0],
            roll: 0.0,
            pitch: 0.0,
            amplitudes: [45.0; 4],
        };
        let mut u = Vec::new();
        evaluate_inputs(&good, 2, &s, &mut u).unwrap();
        assert_eq!(u, [22.5, 22.5, 22.5, 22.5, -0.5, -0.5, 1.0]);
        // Before the damping, or in place of the amplitudes, a product is refused.
        let mut early = names(&INPUTS);
        early.push("w_by*v_bz".into());
        early.push(DAMPING.into());
        assert!(Layout::of(&early).is_err());
        assert!(Layout::of(&names(&["w_by*v_bz"])).is_err());
        let mut unknown = names(&INPUTS);
        unknown.push("w_by*v_bq".into());
        let e = Layout::of(&unknown).unwrap_err();
        assert!(e.contains("w_by*v_bq") && e.contains("\"v_bq\""), "{e}");
        assert!(evaluate_inputs(&unknown, 0, &s, &mut u).is_err());
    }

    /// A plant file of zero models (ARX, lag 1) whose v_bx also takes the inputs `extra`.
    fn zero_plant(extra: &[&str]) -> String {
        let model = |output: &str, inputs: Vec<&str>| {
            let mut regressors = vec![format!("{output}(t-1)")];
            regressors.extend(inputs.iter().map(|i| format!("{i}(t-1)")));
            let n = inputs.len();
            serde_json::json!({
                "format": "fwmav-fuzzy-model",
                "version": 1,
                "kind": "arx",
                "input_names": inputs,
                "output_names": [output],
                "structure": {"output_lags": [1], "input_lags": vec![1; n], "input_delay": 1},
                "regressor_names": regressors,
                "normalisation": {
                    "inputs": {"kind": "z_score", "offset": vec![0.0; n], "scale": vec![1.0; n]},
                    "outputs": {"kind": "z_score", "offset": [0.0], "scale": [1.0]}
                },
                "rules": [],
                "consequents": [[vec![0.0; n + 2]]],
                "training": null,
                "metrics": {}
            })
        };
        let models: Vec<_> = OUTPUTS
            .iter()
            .map(|&o| {
                let mut inputs = INPUTS.to_vec();
                if o == OUTPUTS[0] {
                    inputs.extend(extra);
                }
                model(o, inputs)
            })
            .collect();
        serde_json::json!({
            "format": FORMAT,
            "version": VERSION,
            "sample_time": 0.01,
            "inputs": INPUTS,
            "outputs": OUTPUTS,
            "models": models,
        })
        .to_string()
    }

    #[test]
    fn a_file_with_an_unknown_product_is_refused_naming_it() {
        let read = PlantModel::from_json(&zero_plant(&["w_by*v_bz", "abs_4*w_bx"]));
        assert_eq!(read.expect("a valid file").models[0].input_names.len(), 6);
        let e = PlantModel::from_json(&zero_plant(&["w_by*v_bz", "w_by*wind"])).unwrap_err();
        assert!(
            e.contains("model of v_bx") && e.contains("w_by*wind") && e.contains("\"wind\""),
            "{e}"
        );
    }

    #[test]
    fn hover_amplitude_is_where_the_climb_changes_sign() {
        let model = shipped();
        let hover = model
            .hover_amplitude(0.0, 90.0)
            .expect("runs")
            .expect("a trim inside 0..90 deg");
        assert!(climb_over_one_second(&model, hover - 0.5) < 0.0);
        assert!(climb_over_one_second(&model, hover + 0.5) > 0.0);
        assert!(climb_over_one_second(&model, hover).abs() < 1e-6);
        // No sign change inside an interval below the trim.
        assert_eq!(model.hover_amplitude(0.0, hover - 5.0).expect("runs"), None);
    }

    fn flown(change: VehicleChange, amp: f64, payload: f64) -> IdentifiedVehicle {
        let pose = Pose::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let mut v =
            IdentifiedVehicle::new(shipped(), pose, change, amp, payload).expect("a valid start");
        for _ in 0..100 {
            v.step([amp; 4], payload, 0.01).expect("a step");
        }
        v
    }

    #[test]
    fn a_changed_vehicle_is_the_identified_one_at_scaled_amplitudes() {
        let nominal = VehicleChange::from_params(&mav_physics::PlantParams::default());
        assert_eq!(nominal.amplitude_factor(0.0), 1.0);
        assert_eq!(nominal.extra_lag, 0.0);
        let hover = shipped().hover_amplitude(0.0, 90.0).unwrap().unwrap();
        // The nominal vehicle is the model itself, bit for bit.
        let alone = climb_over_one_second(&shipped(), hover + 3.0);
        let same = flown(nominal, hover + 3.0, 0.0);
        assert_eq!(same.plant.pose().altitude().to_bits(), alone.to_bits());
        // 25 % heavier: the same as flying the nominal one at a / sqrt(1.25); a payload of
        // the same mass is the same change.
        let p = mav_physics::PlantParams {
            mass: 0.05,
            ..Default::default()
        };
        let heavy = VehicleChange::from_params(&p);
        let z = flown(heavy, hover, 0.0).plant.pose().altitude();
        let want = climb_over_one_second(&shipped(), hover / 1.25f64.sqrt());
        assert!((z - want).abs() < 1e-12, "{z} vs {want}");
        assert!(z < 0.0, "sinks at the nominal trim");
        let with_payload = flown(nominal, hover, 0.01).plant.pose().altitude();
        assert!((with_payload - z).abs() < 1e-12);
        // 10 % faster flapping is 21 % more lift.
        let fast = VehicleChange::from_params(&mav_physics::PlantParams {
            flap_frequency: 24.2,
            ..Default::default()
        });
        assert!((fast.lift_ratio - 1.21).abs() < 1e-12);
        // A slower actuator delays the response.
        let slow = VehicleChange::from_params(&mav_physics::PlantParams {
            actuator_time_constant: 0.1,
            ..Default::default()
        });
        assert!((slow.extra_lag - 0.05).abs() < 1e-12);
        let pose = Pose::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let start = |c| IdentifiedVehicle::new(shipped(), pose, c, hover, 0.0).unwrap();
        let (mut quick, mut lagged) = (start(nominal), start(slow));
        for _ in 0..20 {
            quick.step([90.0; 4], 0.0, 0.01).unwrap();
            lagged.step([90.0; 4], 0.0, 0.01).unwrap();
        }
        assert!(
            lagged.plant.v_b()[2] > quick.plant.v_b()[2],
            "climbs later (v_bz is down)"
        );
    }
}
