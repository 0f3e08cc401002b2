//! The identified plant (`model = 1`): one Takagi-Sugeno NARX model per body velocity and
//! rate, stepped at the identification sample time, with the same pose kinematics as the
//! physics plant turning v_b and w_b into altitude, position and attitude.
//!
//! File format (JSON): `{"format": "fwmav-identified-plant", "version": 1, "sample_time": h,
//! "inputs": ["amp_1", ..], "outputs": ["v_bx", .., "w_bz"], "models": [<fuzzy model>, ..]}`,
//! each model in the `fuzzy` crate's versioned format with the four amplitudes as inputs and
//! its output alone.

use fuzzy::{NarxModel, NarxSimulator};
use mav_physics::Pose;
use serde::{Deserialize, Serialize};

pub const FORMAT: &str = "fwmav-identified-plant";
pub const VERSION: u64 = 1;
pub const INPUTS: [&str; 4] = ["amp_1", "amp_2", "amp_3", "amp_4"];
pub const OUTPUTS: [&str; 6] = ["v_bx", "v_by", "v_bz", "w_bx", "w_by", "w_bz"];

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
            if m.input_names != INPUTS || m.output_names != [name] {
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
        let sims = model
            .models
            .into_iter()
            .map(|m| NarxSimulator::new(m, &[0.0], &[amp0; 4]).map_err(|e| e.to_string()))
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
        let n = (h / self.sample_time).round();
        if n < 1.0 || (n * self.sample_time - h).abs() > 1e-9 * h.max(1.0) {
            return Err(format!(
                "the identified model runs at its sample time {} s: use a communication step that is a whole multiple of it (got {h})",
                self.sample_time
            ));
        }
        for _ in 0..n as usize {
            let mut y = [0.0; 6];
            for (o, sim) in self.sims.iter_mut().enumerate() {
                y[o] = sim.step(&amp_deg)[0];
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
}
