//! The full-amplitude climb: from rest at the trim, all four wings step to full amplitude.
//! Its top climb rate and the altitude it reaches in 2 s are what the paper table's upward
//! steps ask of a plant, so an identified plant must match the physics plant's here.

use super::flight::{self, Vehicle};
use fmu_plant::identified::{IdentifiedPlant, PlantModel};
use mav_physics::{AeroMode, Plant, PlantParams, Pose, AMPLITUDE_LIMIT_DEG};

/// s, how long the step is held: the physics plant is at its top climb rate well before.
const DURATION: f64 = 6.0;
/// s, when the altitude is read.
const AT: f64 = 2.0;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Climb {
    /// m/s, the largest climb rate over the step.
    pub top_rate: f64,
    /// m, the altitude gained 2 s after the step.
    pub altitude_2s: f64,
}

fn full_step(vehicle: &mut dyn Vehicle, h: f64) -> anyhow::Result<Climb> {
    let n = (DURATION / h).round() as usize;
    let at = (AT / h).round() as usize;
    let (mut top_rate, mut altitude_2s) = (f64::NEG_INFINITY, f64::NAN);
    let mut last = vehicle.sensed().altitude;
    for k in 1..=n {
        vehicle.step([AMPLITUDE_LIMIT_DEG; 4], h)?;
        let z = vehicle.sensed().altitude;
        top_rate = top_rate.max((z - last) / h);
        last = z;
        if k == at {
            altitude_2s = z;
        }
    }
    Ok(Climb {
        top_rate,
        altitude_2s,
    })
}

/// The physics plant's full climb (cycle-averaged, as the data is flown).
pub fn physics(h: f64) -> anyhow::Result<Climb> {
    let mut plant = Plant::new(
        PlantParams {
            amplitude_0: flight::hover(),
            ..PlantParams::default()
        },
        AeroMode::CycleAveraged,
    )?;
    full_step(&mut plant, h)
}

/// An identified plant's full climb, from rest with its input history at the trim.
pub fn model(model: &PlantModel) -> anyhow::Result<Climb> {
    let pose = Pose::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let mut plant =
        IdentifiedPlant::new(model.clone(), pose, flight::hover()).map_err(anyhow::Error::msg)?;
    full_step(&mut plant, model.sample_time)
}
