//! The identified plant (`model = 1`): one Takagi-Sugeno NARX model per body velocity and
//! rate, stepped at the identification sample time, with the same pose kinematics as the
//! physics plant turning v_b and w_b into altitude, position and attitude.
//!
//! File format (JSON): `{"format": "fwmav-identified-plant", "version": 1, "sample_time": h,
//! "inputs": ["amp_1", ..], "outputs": ["v_bx", .., "w_bz"], "models": [<fuzzy model>, ..]}`,
//! each model in the `fuzzy` crate's versioned format with the four amplitudes as inputs and
//! its output alone. A model may also take the attitude, roll and pitch (rad, read off the
//! pose the plant integrates), after the amplitudes: the lateral velocities integrate the
//! tilt, which no output carries.

use fuzzy::{NarxModel, NarxSimulator};
use mav_physics::Pose;
use serde::{Deserialize, Serialize};

pub const FORMAT: &str = "fwmav-identified-plant";
pub const VERSION: u64 = 1;
pub const INPUTS: [&str; 4] = ["amp_1", "amp_2", "amp_3", "amp_4"];
pub const OUTPUTS: [&str; 6] = ["v_bx", "v_by", "v_bz", "w_bx", "w_by", "w_bz"];
/// The attitude a model may take as inputs besides the amplitudes, rad.
pub const ATTITUDE: [&str; 2] = ["roll", "pitch"];

/// The inputs a model may have: the amplitudes, or the amplitudes and the attitude.
fn allowed_inputs(names: &[String]) -> bool {
    let all = INPUTS.iter().chain(&ATTITUDE);
    (names.len() == INPUTS.len() || names.len() == INPUTS.len() + ATTITUDE.len())
        && names.iter().zip(all).all(|(n, w)| n == w)
}

/// The six models of a plant file, checked.
#[derive(Clone, Debug)]
pub struct PlantModel {
    pub sample_time: f64,
    pub models: Vec<NarxModel>,
}

/// Write the file for six models fitted at `sample_time`.
pub fn bundle(models: &[NarxModel], sample_time: f64) -> Result<String, String> {
    let mut parsed = Vec::new();
    for m in models {
        let text = m.to_json().map_err(|e| e.to_string())?;
        parsed.push(serde_json::from_str::<serde_json::Value>(&text).map_err(|e| e.to_string())?);
    }
    let doc = serde_json::json!({
        "format": FORMAT,
        "version": VERSION,
        "description": "Identified model of the four-wing MAV: one TS (or ARX) NARX model per output, inputs are the four flapping amplitudes in deg",
        "sample_time": sample_time,
        "inputs": INPUTS,
        "outputs": OUTPUTS,
        "models": parsed,
    });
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
            if !allowed_inputs(&m.input_names) || m.output_names != [name] {
                return Err(format!(
                    "model of {name} has inputs {:?} and outputs {:?}",
                    m.input_names, m.output_names
                ));
            }
            models.push(m);
        }
        Ok(PlantModel {
            sample_time,
            models,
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
    pose: Pose,
    v_b: [f64; 3],
    w_b: [f64; 3],
}

impl IdentifiedPlant {
    /// At rest at the given pose, with the input history at `amp0` on all wings.
    pub fn new(model: PlantModel, pose: Pose, amp0: f64) -> Result<Self, String> {
        let u0 = inputs([amp0; 4], &pose);
        let sims = model
            .models
            .into_iter()
            .map(|m| {
                let n = m.structure.n_inputs();
                NarxSimulator::new(m, &[0.0], &u0[..n]).map_err(|e| e.to_string())
            })
            .collect::<Result<_, _>>()?;
        Ok(IdentifiedPlant {
            sample_time: model.sample_time,
            sims,
            pose,
            v_b: [0.0; 3],
            w_b: [0.0; 3],
        })
    }

    pub fn sample_time(&self) -> f64 {
        self.sample_time
    }

    /// Advance by `h`, a whole number of sample times, with the amplitudes held.
    pub fn step(&mut self, amp_deg: [f64; 4], h: f64) -> Result<(), String> {
        for _ in 0..samples(h, self.sample_time)? {
            let u = inputs(amp_deg, &self.pose);
            let mut y = [0.0; 6];
            for (o, sim) in self.sims.iter_mut().enumerate() {
                let n = sim.model().structure.n_inputs();
                y[o] = sim.step(&u[..n])[0];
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

/// Every input a model may take, in order: the amplitudes, then the attitude of `pose`.
fn inputs(amp_deg: [f64; 4], pose: &Pose) -> [f64; 6] {
    let (roll, pitch, _) = pose.euler();
    [amp_deg[0], amp_deg[1], amp_deg[2], amp_deg[3], roll, pitch]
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
    /// `amp0` is where the actuators start (the input history of the model).
    pub fn new(plant: IdentifiedPlant, change: VehicleChange, amp0: f64) -> Self {
        IdentifiedVehicle {
            plant,
            change,
            lagged: [amp0 * change.amplitude_factor(0.0); 4],
        }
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
        let plant = IdentifiedPlant::new(shipped(), pose, amp).expect("a valid start");
        let mut v = IdentifiedVehicle::new(plant, change, amp);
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
        let start = |c| {
            IdentifiedVehicle::new(
                IdentifiedPlant::new(shipped(), pose, hover).unwrap(),
                c,
                hover,
            )
        };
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
