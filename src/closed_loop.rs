//! One closed-loop run of the packaged FMUs, as `paper`, `sweep` and `benchmark` fly it: the
//! controller against the plant, the signals of every communication point recorded by name.

use crate::csv_file::Column;
use crate::master::{Drive, Fmu, Loop, Probe, Side, StartValues};
use anyhow::anyhow;
use mav_control::{ControllerConfig, Law, Plumbing};

/// One communication point t = k h of a run: the reference the controller tracks, what the
/// plant does, and the commands between them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    /// s.
    pub t: f64,
    /// The reference at t, m.
    pub reference: f64,
    /// The plant's altitude at t, m.
    pub altitude: f64,
    /// The four wing amplitudes the controller commands, deg.
    pub amp: [f64; 4],
    /// rad.
    pub roll: f64,
    /// rad.
    pub pitch: f64,
}

impl Row {
    /// The columns of a run's CSV file.
    pub const COLUMNS: [Column<Row>; 9] = [
        ("t", |r| format!("{}", r.t)),
        ("reference", |r| format!("{}", r.reference)),
        ("altitude", |r| format!("{}", r.altitude)),
        ("amp_1", |r| format!("{}", r.amp[0])),
        ("amp_2", |r| format!("{}", r.amp[1])),
        ("amp_3", |r| format!("{}", r.amp[2])),
        ("amp_4", |r| format!("{}", r.amp[3])),
        ("roll", |r| format!("{}", r.roll)),
        ("pitch", |r| format!("{}", r.pitch)),
    ];

    /// Reference minus altitude, m.
    pub fn error(&self) -> f64 {
        self.reference - self.altitude
    }
}

/// The variables a [`Row`] is read from.
struct Signals {
    reference_value: Probe,
    altitude: Probe,
    amp: [Probe; 4],
    roll: Probe,
    pitch: Probe,
}

/// What the master reads at one communication point.
struct Sample {
    reference_value: f64,
    altitude: f64,
    amp: [f64; 4],
    roll: f64,
    pitch: f64,
}

impl Signals {
    fn new(lp: &Loop) -> anyhow::Result<Signals> {
        let amp = |i: usize| lp.probe(Side::Controller, &format!("amp_{i}"));
        Ok(Signals {
            reference_value: lp.probe(Side::Controller, "reference_value")?,
            altitude: lp.probe(Side::Plant, "altitude")?,
            amp: [amp(1)?, amp(2)?, amp(3)?, amp(4)?],
            roll: lp.probe(Side::Plant, "roll")?,
            pitch: lp.probe(Side::Plant, "pitch")?,
        })
    }

    fn read(&self, lp: &mut Loop) -> anyhow::Result<Sample> {
        Ok(Sample {
            reference_value: lp.read(self.reference_value)?,
            altitude: lp.read(self.altitude)?,
            amp: [
                lp.read(self.amp[0])?,
                lp.read(self.amp[1])?,
                lp.read(self.amp[2])?,
                lp.read(self.amp[3])?,
            ],
            roll: lp.read(self.roll)?,
            pitch: lp.read(self.pitch)?,
        })
    }
}

/// Everything of one closed-loop run but the FMUs: start values, length, communication step
/// and what the master drives from outside.
pub struct LoopSpec<'a> {
    pub plant: StartValues,
    pub controller: StartValues,
    pub duration: f64,
    pub step: f64,
    pub drive: &'a mut dyn Drive,
}

/// Run the controller FMU against the plant FMU and return the rows t = 0, h, ..., T - h:
/// every signal at t_k.
pub fn closed_loop(plant: &Fmu, controller: &Fmu, spec: LoopSpec) -> anyhow::Result<Vec<Row>> {
    let mut lp = Loop::new(
        plant,
        &spec.plant,
        controller,
        &spec.controller,
        spec.duration,
    )?;
    let signals = Signals::new(&lp)?;
    let h = spec.step;
    let steps = (spec.duration / h).round() as usize;
    let samples = lp.run_with(h, steps, &mut *spec.drive, |lp| signals.read(lp))?;
    // Every signal read at t_k refers to t_k: reference_value is the reference at the end of
    // the step that ended there, as altitude is. Only a reference the master feeds is its own:
    // the controller's reference_value then repeats the input it held over the step before.
    let rows: Vec<Row> = samples[..steps]
        .iter()
        .enumerate()
        .map(|(k, now)| {
            let t = k as f64 * h;
            Row {
                t,
                reference: spec.drive.reference(t).unwrap_or(now.reference_value),
                altitude: now.altitude,
                amp: now.amp,
                roll: now.roll,
                pitch: now.pitch,
            }
        })
        .collect();
    if rows.iter().any(|r| !r.altitude.is_finite()) {
        return Err(anyhow!("the closed loop diverged (non-finite altitude)"));
    }
    Ok(rows)
}

pub fn rmse(rows: &[Row]) -> f64 {
    (rows.iter().map(|r| r.error().powi(2)).sum::<f64>() / rows.len().max(1) as f64).sqrt()
}

/// The plant starts in hover trim: its actuators at the controller's `hover_amplitude`.
pub fn hover_trim(controller: &Fmu) -> anyhow::Result<f64> {
    controller
        .real_start("hover_amplitude")
        .ok_or_else(|| anyhow!("FWMAVController declares no hover_amplitude start value"))
}

/// The controller's start values for a law on a plumbing with the gains of the `rank`-th
/// seeded tune (0 = shipped, the FMU's own defaults).
pub fn controller_starts(law: Law, plumbing: Plumbing, rank: usize) -> anyhow::Result<StartValues> {
    let mut starts = StartValues {
        integers: vec![
            ("law".into(), law.code()),
            ("plumbing".into(), plumbing.code()),
        ],
        ..Default::default()
    };
    if rank > 0 {
        let config = ControllerConfig::tuned_rank(law, plumbing, rank).ok_or_else(|| {
            anyhow!("the shipped tune of {law} on {plumbing} has no seed of rank {rank}")
        })?;
        starts.reals = fmu_controller::gain_starts(&config);
    }
    Ok(starts)
}

/// The packaged plant and controller, loaded once per worker thread.
pub struct Fmus {
    pub plant: Fmu,
    pub controller: Fmu,
}

impl Fmus {
    /// `<dist>/FWMAVPlant.fmu` and `<dist>/FWMAVController.fmu`.
    pub fn load(dist: &std::path::Path) -> anyhow::Result<Fmus> {
        let path = |id: &str| dist.join(format!("{id}.fmu"));
        Ok(Fmus {
            plant: Fmu::load(&path(fmu_plant::MODEL_IDENTIFIER))?,
            controller: Fmu::load(&path(fmu_controller::MODEL_IDENTIFIER))?,
        })
    }
}
