//! The identification data: the physics plant flown with a designed excitation.
//!
//! The paper sweeps all four amplitudes over [-90, 90] deg. Open loop the vehicle has no
//! restoring attitude moment and tumbles, so, as a real flight test would, a safety pilot keeps
//! it level and inside the test volume: the attitude-hold PD of `mav-control` plus a weak
//! altitude loop are added to the excitation, and the amplitudes actually commanded are what
//! is recorded as the inputs (closed-loop identification: the model learns the plant, not the
//! pilot). The same pilot flies an identified model on the same excitation for the
//! closed-loop validation. Training excitation: a collective sum of sines around hover, clipped to [-90, 90],
//! plus roll, pitch and yaw sines at other frequencies. Validation: seeded random steps.

use super::config::Excitation;
use fmu_plant::identified::{IdentifiedPlant, PlantModel};
use fuzzy::SplitMix64;
use mav_control::{AttitudeCommand, AttitudeConfig, AttitudeHold, Measurement, Mixer};
use mav_physics::{
    hover_amplitude_cycle_averaged, AeroMode, Plant, PlantInputs, PlantParams, Pose,
    AMPLITUDE_LIMIT_DEG,
};
use nalgebra::DMatrix;

use fmu_plant::identified::{evaluate_inputs, Actuator, Layout, Product, Sample, DAMPING, LIFT};
pub use fmu_plant::identified::{ATTITUDE, INPUTS, OUTPUTS};

/// What a model takes besides its own past (`model.lift_inputs`, `attitude_inputs`,
/// `damping_inputs` and `product_inputs`), in the plant file's order.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelInputs {
    /// The amplitudes lift-shaped, in their place.
    pub lift: bool,
    /// Roll and pitch after the amplitudes.
    pub attitude: bool,
    /// Then the model's own output times the mean |amplitude| / 90 deg.
    pub damping: bool,
    /// Last, the product inputs, by name ([`Product`]).
    pub products: Vec<String>,
    /// s, the actuator lag every model sees the amplitudes through (0 = the commands), and
    /// the sample time it is sampled at.
    pub actuator_time_constant: f64,
    pub sample_time: f64,
}

impl ModelInputs {
    pub fn names(&self) -> Vec<String> {
        let amplitudes = if self.lift { &LIFT } else { &INPUTS };
        let mut names: Vec<String> = amplitudes.iter().map(|n| n.to_string()).collect();
        if self.attitude {
            names.extend(ATTITUDE.map(String::from));
        }
        if self.damping {
            names.push(DAMPING.into());
        }
        names.extend(self.products.iter().cloned());
        names
    }

    /// The inputs at rest with every amplitude at `trim`: level, every output 0.
    pub fn at_rest(&self, trim: f64) -> anyhow::Result<Vec<f64>> {
        let mut u = Vec::new();
        evaluate_inputs(&self.names(), 0, &Sample::at_rest(trim), &mut u)
            .map_err(anyhow::Error::msg)?;
        Ok(u)
    }

    /// Whether the model of output `o` takes its own output at k among its inputs (the
    /// damping, or a product of it), which a free run must then feed back.
    pub fn feeds_back(&self, o: usize) -> anyhow::Result<bool> {
        let mut products = self.products.iter().map(|n| Product::parse(n));
        let takes = products.try_fold(false, |any, p| p.map(|p| any || p.takes_output(o)));
        Ok(self.damping || takes.map_err(anyhow::Error::msg)?)
    }
}

impl Flight {
    /// What the models' inputs are evaluated from at each sample: the recorded outputs and
    /// attitude, and the commands through the actuator lag.
    pub fn samples(&self, m: &ModelInputs) -> Vec<Sample> {
        // The physics plant's actuators start at the trim, as the flight does.
        let mut actuator = Actuator::new(m.actuator_time_constant, m.sample_time, self.hover);
        (0..self.u.nrows())
            .map(|k| Sample {
                outputs: [0, 1, 2, 3, 4, 5].map(|j| self.y[(k, j)]),
                roll: self.attitude[(k, 0)],
                pitch: self.attitude[(k, 1)],
                amplitudes: actuator.step([0, 1, 2, 3].map(|j| self.u[(k, j)])),
            })
            .collect()
    }

    /// The recorded inputs of the model of output `o` (its own output among them recorded).
    pub fn inputs(&self, o: usize, m: &ModelInputs) -> anyhow::Result<DMatrix<f64>> {
        let names = m.names();
        let layout = Layout::of(&names).map_err(anyhow::Error::msg)?;
        let mut u = DMatrix::zeros(self.u.nrows(), names.len());
        let mut row = Vec::new();
        for (k, sample) in self.samples(m).iter().enumerate() {
            layout.evaluate(o, sample, &mut row);
            for (j, x) in row.iter().enumerate() {
                u[(k, j)] = *x;
            }
        }
        Ok(u)
    }
}

/// A recorded run: row k of `u` is applied over [k h, (k+1) h]; row k of `y` is measured at k h.
pub struct Flight {
    pub u: DMatrix<f64>,
    pub y: DMatrix<f64>,
    pub altitude: Vec<f64>,
    /// Roll and pitch, rad, measured at k h (inputs of the models that take the attitude).
    pub attitude: DMatrix<f64>,
    /// The hover trim the safety pilot flies around, deg (every amplitude).
    pub hover: f64,
}

pub enum Signal<'a> {
    Sweep(&'a Excitation),
    RandomSteps(&'a Excitation, u64),
}

/// (collective increment, roll, pitch, yaw) of the excitation over time, and when the pilot
/// commands full collective instead (a full climb).
struct Schedule {
    rows: Vec<[f64; 4]>,
    full: Vec<bool>,
}

fn sweep(e: &Excitation, n: usize, h: f64) -> Schedule {
    let tau = std::f64::consts::TAU;
    let per = e.collective_amplitude / e.collective_frequencies.len() as f64;
    let mut rows: Vec<[f64; 4]> = (0..n)
        .map(|k| {
            let t = k as f64 * h;
            let c: f64 = e
                .collective_frequencies
                .iter()
                .enumerate()
                .map(|(i, f)| per * (tau * f * t + i as f64).sin())
                .sum();
            let d = |j: usize| {
                e.differential_amplitude[j]
                    * (tau * e.differential_frequencies[j] * t + j as f64).sin()
            };
            [c, d(0), d(1), d(2)]
        })
        .collect();
    add_binary(&mut rows, e, h);
    let (hold, period) = (e.full_climb_hold, e.full_climb_period);
    let full = (0..n)
        .map(|k| hold > 0.0 && (k as f64 * h) % period >= period - hold)
        .collect();
    Schedule { rows, full }
}

/// Seed of the training's random binary signal: fixed, as the sweep is deterministic, and not
/// the validation's seed, so that the two flights differ.
const BINARY_SEED: u64 = 0x5eed_b1a7;

/// Add the random binary signal of `excitation.differential_binary` to roll and pitch.
fn add_binary(rows: &mut [[f64; 4]], e: &Excitation, h: f64) {
    if e.differential_binary == [0.0, 0.0] {
        return;
    }
    let clock = (e.differential_binary_clock / h).round().max(1.0) as usize;
    let mut rng = SplitMix64::new(BINARY_SEED);
    let mut signs = [0.0; 2];
    for (k, row) in rows.iter_mut().enumerate() {
        if k % clock == 0 {
            signs = [(); 2].map(|_| if rng.uniform() < 0.5 { -1.0 } else { 1.0 });
        }
        row[1] += e.differential_binary[0] * signs[0];
        row[2] += e.differential_binary[1] * signs[1];
    }
}

fn random_steps(e: &Excitation, seed: u64, n: usize, h: f64) -> Schedule {
    let mut rng = SplitMix64::new(seed);
    let mut rows = Vec::with_capacity(n);
    let mut level = [0.0; 4];
    let mut next_change = 0.0;
    for k in 0..n {
        let t = k as f64 * h;
        if t >= next_change {
            let u = |rng: &mut SplitMix64| 2.0 * rng.uniform() - 1.0;
            level = [
                e.collective_amplitude * u(&mut rng),
                e.differential_amplitude[0] * u(&mut rng),
                e.differential_amplitude[1] * u(&mut rng),
                e.differential_amplitude[2] * u(&mut rng),
            ];
            next_change = t + e.step_hold[0] + (e.step_hold[1] - e.step_hold[0]) * rng.uniform();
        }
        rows.push(level);
    }
    Schedule {
        rows,
        full: vec![false; n],
    }
}

/// What the safety pilot reads off a vehicle, and what a flight records of it.
pub struct Sensed {
    pub v_b: [f64; 3],
    pub w_b: [f64; 3],
    pub altitude: f64,
    pub roll: f64,
    pub pitch: f64,
}

/// A vehicle the safety pilot can fly: the physics plant, or an identified model of it.
pub trait Vehicle {
    fn sensed(&self) -> Sensed;
    fn step(&mut self, amp_deg: [f64; 4], h: f64) -> anyhow::Result<()>;
}

impl Vehicle for Plant {
    fn sensed(&self) -> Sensed {
        let o = self.outputs();
        Sensed {
            v_b: o.v_b,
            w_b: o.w_b,
            altitude: o.altitude,
            roll: o.roll,
            pitch: o.pitch,
        }
    }

    fn step(&mut self, amp_deg: [f64; 4], h: f64) -> anyhow::Result<()> {
        let inputs = PlantInputs {
            amp_deg,
            wind: [0.0; 3],
            payload: 0.0,
        };
        Plant::step(self, &inputs, h)?;
        Ok(())
    }
}

impl Vehicle for IdentifiedPlant {
    fn sensed(&self) -> Sensed {
        let (roll, pitch, _) = self.pose().euler();
        Sensed {
            v_b: self.v_b(),
            w_b: self.w_b(),
            altitude: self.pose().altitude(),
            roll,
            pitch,
        }
    }

    fn step(&mut self, amp_deg: [f64; 4], h: f64) -> anyhow::Result<()> {
        IdentifiedPlant::step(self, amp_deg, h).map_err(anyhow::Error::msg)
    }
}

fn schedule(signal: &Signal, n: usize, h: f64) -> Schedule {
    match *signal {
        Signal::Sweep(e) => sweep(e, n, h),
        Signal::RandomSteps(e, seed) => random_steps(e, seed, n, h),
    }
}

fn excitation<'a>(signal: &Signal<'a>) -> &'a Excitation {
    match *signal {
        Signal::Sweep(e) | Signal::RandomSteps(e, _) => e,
    }
}

/// The hover trim the flight test is flown around: the physics plant's, deg.
pub fn hover() -> f64 {
    hover_amplitude_cycle_averaged(&PlantParams::default())
}

/// Fly the physics plant `duration` s at sample time `h` (cycle-averaged aerodynamics: the
/// wingbeat is not resolved by a 0.01 s sample and would only alias into the data).
pub fn fly(signal: Signal, duration: f64, h: f64) -> anyhow::Result<Flight> {
    let hover = hover();
    let mut plant = Plant::new(
        PlantParams {
            amplitude_0: hover,
            ..PlantParams::default()
        },
        AeroMode::CycleAveraged,
    )?;
    fly_vehicle(&mut plant, &signal, duration, h, hover)
}

/// Fly an identified model from rest, at the trim, with the same pilot and excitation as
/// [`fly`] flies the physics plant: the closed-loop validation.
pub fn fly_model(
    model: &PlantModel,
    signal: Signal,
    duration: f64,
    h: f64,
) -> anyhow::Result<Flight> {
    let hover = hover();
    let pose = Pose::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let mut plant = IdentifiedPlant::new(model.clone(), pose, hover).map_err(anyhow::Error::msg)?;
    fly_vehicle(&mut plant, &signal, duration, h, hover)
}

/// The safety pilot (attitude hold and a weak altitude loop) flies `vehicle` with the
/// excitation added; the amplitudes it commands are recorded as the inputs.
fn fly_vehicle(
    vehicle: &mut dyn Vehicle,
    signal: &Signal,
    duration: f64,
    h: f64,
    hover: f64,
) -> anyhow::Result<Flight> {
    let n = (duration / h).round() as usize;
    let schedule = schedule(signal, n, h);
    let e = excitation(signal);
    let pilot = AttitudeHold::new(AttitudeConfig::default());
    let mixer = Mixer::default();
    let mut u = DMatrix::zeros(n, 4);
    let mut y = DMatrix::zeros(n, 6);
    let mut altitude = Vec::with_capacity(n);
    let mut attitude = DMatrix::zeros(n, 2);
    let mut last_altitude = 0.0;
    for (k, ex) in schedule.rows.iter().enumerate() {
        let o = vehicle.sensed();
        let meas = Measurement {
            altitude: o.altitude,
            roll: o.roll,
            pitch: o.pitch,
            w_b: o.w_b,
        };
        let climb = if k == 0 {
            0.0
        } else {
            (o.altitude - last_altitude) / h
        };
        last_altitude = o.altitude;
        let hold = pilot.step(&meas);
        let att = AttitudeCommand {
            roll: hold.roll + ex[1],
            pitch: hold.pitch + ex[2],
            yaw: hold.yaw + ex[3],
        };
        let collective = if schedule.full[k] {
            AMPLITUDE_LIMIT_DEG
        } else {
            hover + ex[0] - e.altitude_hold[0] * o.altitude - e.altitude_hold[1] * climb
        };
        let amps = mixer.mix(collective, &att);
        for j in 0..4 {
            u[(k, j)] = amps[j];
        }
        for j in 0..3 {
            y[(k, j)] = o.v_b[j];
            y[(k, 3 + j)] = o.w_b[j];
        }
        altitude.push(o.altitude);
        attitude[(k, 0)] = o.roll;
        attitude[(k, 1)] = o.pitch;
        vehicle.step(amps, h)?;
    }
    Ok(Flight {
        u,
        y,
        altitude,
        attitude,
        hover,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_binary_signal_is_at_full_amplitude_and_switches_on_its_clock() {
        let plain = Excitation {
            differential_amplitude: [0.0; 3],
            ..Excitation::default()
        };
        let binary = Excitation {
            differential_binary: [2.0, 1.0],
            differential_binary_clock: 0.1,
            ..plain.clone()
        };
        let (n, h) = (1000, 0.01);
        let (a, b) = (sweep(&plain, n, h), sweep(&binary, n, h));
        let mut switches = [0; 2];
        for k in 0..n {
            // Collective and yaw untouched; roll and pitch at their full amplitude always
            // (crest factor 1).
            assert_eq!([a.rows[k][0], a.rows[k][3]], [b.rows[k][0], b.rows[k][3]]);
            assert_eq!([a.rows[k][1], a.rows[k][2]], [0.0, 0.0]);
            assert_eq!(b.rows[k][1].abs(), 2.0);
            assert_eq!(b.rows[k][2].abs(), 1.0);
            for (j, count) in switches.iter_mut().enumerate() {
                if k > 0 && b.rows[k][1 + j] != b.rows[k - 1][1 + j] {
                    assert_eq!(k % 10, 0, "switches only on the 0.1 s clock");
                    *count += 1;
                }
            }
        }
        // 99 clock ticks after the first, about half of them switch.
        assert!(
            switches.iter().all(|s| (30..70).contains(s)),
            "{switches:?}"
        );
    }
}
