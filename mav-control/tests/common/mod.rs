//! The physics plant behind the controller crate's plant interface (shared by the tests,
//! the tuning example and the benchmark).

#![allow(dead_code)]

use mav_control::{ControlledPlant, Measurement};
use mav_physics::{AeroMode, Plant, PlantInputs, PlantParams};

/// Extra mass of the training set's "with payload" case, kg (15 % of the 40 g vehicle).
pub const TRAINING_PAYLOAD: f64 = 0.006;

#[derive(Clone, Debug)]
pub struct PhysicsPlant {
    pub plant: Plant,
    pub wind: [f64; 3],
    pub payload: f64,
}

impl PhysicsPlant {
    pub fn new(params: PlantParams, mode: AeroMode) -> Self {
        Self {
            plant: Plant::new(params, mode).expect("valid plant parameters"),
            wind: [0.0; 3],
            payload: 0.0,
        }
    }

    pub fn cycle_averaged() -> Self {
        Self::new(PlantParams::default(), AeroMode::CycleAveraged)
    }

    pub fn with_payload(mut self, payload: f64) -> Self {
        self.payload = payload;
        self
    }

    pub fn with_wind(mut self, wind: [f64; 3]) -> Self {
        self.wind = wind;
        self
    }
}

impl ControlledPlant for PhysicsPlant {
    fn measure(&self) -> Measurement {
        let o = self.plant.outputs();
        Measurement {
            altitude: o.altitude,
            roll: o.roll,
            pitch: o.pitch,
            w_b: o.w_b,
        }
    }

    fn actuate(&mut self, amp_deg: [f64; 4], dt: f64) {
        let inputs = PlantInputs {
            amp_deg,
            wind: self.wind,
            payload: self.payload,
        };
        self.plant.step(&inputs, dt).expect("finite plant inputs");
    }
}
