//! The plants behind the controller crate's plant interface, the training set and the paper
//! table as the experiment couples them (shared by the tests, the tune and evaluate examples
//! and the benchmark).

#![allow(dead_code)]

use mav_control::tuning::{training_set, TrainingCase};
use mav_control::{
    run, AltitudeController, ControlledPlant, ControllerConfig, Measurement, Reference,
    PAPER_REFERENCE_NAMES,
};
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

    /// Cycle-averaged, with the wings starting at `hover_deg` (as the paper's experiment
    /// starts the plant FMU: `amplitude_0` = the controller's hover trim).
    pub fn cycle_averaged_in_trim(hover_deg: f64) -> Self {
        let params = PlantParams {
            amplitude_0: hover_deg,
            ..PlantParams::default()
        };
        Self::new(params, AeroMode::CycleAveraged)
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

/// The identified TS model shipped in the plant FMU's resources, at rest at altitude 0 with
/// the wings at `hover_deg` (as the paper's experiment starts it).
#[derive(Clone, Debug)]
pub struct IdentifiedPlant(fmu_plant::identified::IdentifiedPlant);

impl IdentifiedPlant {
    pub fn shipped(hover_deg: f64) -> Self {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../fmu-plant/resources/identified_model.json"
        );
        let text = std::fs::read_to_string(path).expect("the shipped identified model");
        let model = fmu_plant::identified::PlantModel::from_json(&text).expect("a valid model");
        let pose = mav_physics::Pose::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        Self(
            fmu_plant::identified::IdentifiedPlant::new(model, pose, hover_deg)
                .expect("a valid start"),
        )
    }
}

impl ControlledPlant for IdentifiedPlant {
    fn measure(&self) -> Measurement {
        let pose = self.0.pose();
        let (roll, pitch, _) = pose.euler();
        Measurement {
            altitude: pose.altitude(),
            roll,
            pitch,
            w_b: self.0.w_b(),
        }
    }

    fn actuate(&mut self, amp_deg: [f64; 4], dt: f64) {
        self.0.step(amp_deg, dt).expect("a step of the sample time");
    }
}

/// Either plant, so one training set can hold cases on both.
#[derive(Clone, Debug)]
pub enum EitherPlant {
    Physics(Box<PhysicsPlant>),
    Identified(Box<IdentifiedPlant>),
}

impl ControlledPlant for EitherPlant {
    fn measure(&self) -> Measurement {
        match self {
            EitherPlant::Physics(p) => p.measure(),
            EitherPlant::Identified(p) => p.measure(),
        }
    }

    fn actuate(&mut self, amp_deg: [f64; 4], dt: f64) {
        match self {
            EitherPlant::Physics(p) => p.actuate(amp_deg, dt),
            EitherPlant::Identified(p) => p.actuate(amp_deg, dt),
        }
    }
}

/// A plant coupled to the controller as the FMUs are by a Jacobi master at one
/// communication step: the command computed from the measurement at t_k reaches the plant
/// one step later (a controller FMU's outputs after fmi2DoStep(t_k) are read at t_k+1).
/// Before the first command the wings hold `initial` (the hover trim the experiment starts
/// in).
#[derive(Clone, Debug)]
pub struct OneStepDelay<P> {
    pub plant: P,
    pending: [f64; 4],
}

impl<P> OneStepDelay<P> {
    pub fn new(plant: P, initial: f64) -> Self {
        Self {
            plant,
            pending: [initial; 4],
        }
    }
}

impl<P: ControlledPlant> ControlledPlant for OneStepDelay<P> {
    fn measure(&self) -> Measurement {
        self.plant.measure()
    }

    fn actuate(&mut self, amp_deg: [f64; 4], dt: f64) {
        let applied = std::mem::replace(&mut self.pending, amp_deg);
        self.plant.actuate(applied, dt);
    }
}

/// The plant coupled as in the paper's experiment: starting in hover trim, the commands
/// one communication step late (the Jacobi coupling of two FMUs).
pub fn as_in_experiment(plant: EitherPlant, hover: f64) -> OneStepDelay<EitherPlant> {
    OneStepDelay::new(plant, hover)
}

/// The training set on the physics plant (cycle-averaged), then again on the identified
/// model the paper flies, without the payload case (that model has no payload input), each
/// starting with the wings at `hover` deg.
pub fn training_cases(hover: f64) -> Vec<TrainingCase<OneStepDelay<EitherPlant>>> {
    let mut cases = training_set(|payload| {
        let p = PhysicsPlant::cycle_averaged_in_trim(hover);
        let p = if payload {
            p.with_payload(TRAINING_PAYLOAD)
        } else {
            p
        };
        as_in_experiment(EitherPlant::Physics(Box::new(p)), hover)
    });
    let identified = training_set(|payload| {
        (!payload).then(|| EitherPlant::Identified(Box::new(IdentifiedPlant::shipped(hover))))
    });
    for case in identified {
        if let Some(plant) = case.plant {
            cases.push(TrainingCase {
                name: format!("{} (identified)", case.name),
                plant: as_in_experiment(plant, hover),
                reference: case.reference,
                duration: case.duration,
                noise: case.noise,
            });
        }
    }
    cases
}

/// RMSE of the paper's six references (40 s each, coupled as in the experiment) flown with
/// `config`, on the physics plant then the identified model: (plant name, six RMSEs).
pub fn paper_rmse(config: &ControllerConfig) -> Vec<(&'static str, [f64; 6])> {
    let hover = config.hover_amplitude_deg;
    let plants = [
        (
            "physics",
            EitherPlant::Physics(Box::new(PhysicsPlant::cycle_averaged_in_trim(hover))),
        ),
        (
            "identified",
            EitherPlant::Identified(Box::new(IdentifiedPlant::shipped(hover))),
        ),
    ];
    plants
        .into_iter()
        .map(|(name, proto)| {
            let mut out = [0.0; 6];
            for (i, v) in out.iter_mut().enumerate() {
                let r = Reference::paper(i).expect("six references");
                let mut ctl = AltitudeController::new(config.clone()).expect("valid");
                let mut plant = as_in_experiment(proto.clone(), hover);
                *v = run(&mut ctl, &mut plant, &r, 40.0, 0.01, None, |_, _, _, _| {}).rmse;
            }
            (name, out)
        })
        .collect()
}

/// Prints [`paper_rmse`] for each of `configs` (a law on a plumbing each).
pub fn print_paper_table(configs: &[ControllerConfig]) {
    println!("\npaper references, RMSE over 40 s (held out; in-process, coupled as the FMUs are):");
    let rows: Vec<_> = configs.iter().map(|c| (c, paper_rmse(c))).collect();
    for p in 0..2 {
        for (i, name) in PAPER_REFERENCE_NAMES.iter().enumerate() {
            let mut line = format!("  {name:20} {:10}", rows[0].1[p].0);
            for (c, plants) in &rows {
                line += &format!("  {}/{}: {:.4}", c.law, c.plumbing, plants[p].1[i]);
            }
            println!("{line}");
        }
    }
}
