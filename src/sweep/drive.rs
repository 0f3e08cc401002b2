//! What the master adds to a sweep's run from its settings: a payload dropped on, a gust of
//! wind, noise on the altitude the controller sees, and a reference fed to `altitude_ref`.

use super::number;
use super::spec::Value;
use crate::closed_loop::Fmus;
use crate::master::{Drive, Probe, Side};
use fuzzy::SplitMix64;
use std::collections::BTreeMap;

/// What the master feeds `altitude_ref`: samples from a file or a shaped reference.
pub enum Fed<'a> {
    Table(&'a [(f64, f64)]),
    Shape(mav_control::Reference),
}

/// `kg` of payload on the plant from `at` (s) on.
struct Payload {
    input: Probe,
    kg: f64,
    at: f64,
}

/// A 1-cosine gust of wind peaking at `peak` (m/s), from `at` (s) for `length` (s).
struct Gust {
    input: Probe,
    peak: f64,
    at: f64,
    length: f64,
}

/// Gaussian noise of standard deviation `sigma` (m) on the altitude the controller sees.
struct Noise {
    sigma: f64,
    rng: SplitMix64,
}

/// A reference the master feeds the controller.
struct FedReference<'a> {
    input: Probe,
    values: Fed<'a>,
}

/// Disturbances, sensor noise and a fed reference, applied by the master.
pub struct Disturbances<'a> {
    payload: Option<Payload>,
    gust: Option<Gust>,
    noise: Option<Noise>,
    reference: Option<FedReference<'a>>,
}

impl<'a> Disturbances<'a> {
    /// What the run's `disturbance.*` and `noise.*` settings ask for, and the reference `fed`.
    pub fn of(
        run: &BTreeMap<String, Value>,
        fmus: &Fmus,
        fed: Option<Fed<'a>>,
    ) -> anyhow::Result<Disturbances<'a>> {
        let plant_input = |name: &str| Probe::of(Side::Plant, &fmus.plant, name);
        let payload = number(run, "disturbance.payload", 0.0);
        let gust = number(run, "disturbance.gust", 0.0);
        let noise = number(run, "noise.altitude", 0.0);
        Ok(Disturbances {
            payload: (payload > 0.0)
                .then(|| -> anyhow::Result<Payload> {
                    Ok(Payload {
                        input: plant_input("payload")?,
                        kg: payload,
                        at: number(run, "disturbance.payload_time", 0.0),
                    })
                })
                .transpose()?,
            gust: (gust > 0.0)
                .then(|| -> anyhow::Result<Gust> {
                    let axis = match run.get("disturbance.gust_axis") {
                        Some(Value::Text(a)) => a.as_str(),
                        _ => "x",
                    };
                    Ok(Gust {
                        input: plant_input(&format!("wind_{axis}"))?,
                        peak: gust,
                        at: number(run, "disturbance.gust_time", 10.0),
                        length: number(run, "disturbance.gust_duration", 2.0).max(1e-3),
                    })
                })
                .transpose()?,
            noise: (noise > 0.0).then(|| Noise {
                sigma: noise,
                rng: SplitMix64::new(number(run, "noise.seed", 0.0) as u64),
            }),
            reference: fed
                .map(|values| -> anyhow::Result<FedReference> {
                    Ok(FedReference {
                        input: Probe::of(Side::Controller, &fmus.controller, "altitude_ref")?,
                        values,
                    })
                })
                .transpose()?,
        })
    }
}

impl Drive for Disturbances<'_> {
    fn inputs(&mut self, t: f64, out: &mut Vec<(Probe, f64)>) {
        if let Some(p) = &self.payload {
            out.push((p.input, if t >= p.at { p.kg } else { 0.0 }));
        }
        if let Some(g) = &self.gust {
            let phase = (t - g.at) / g.length;
            let w = if (0.0..=1.0).contains(&phase) {
                0.5 * g.peak * (1.0 - (std::f64::consts::TAU * phase).cos())
            } else {
                0.0
            };
            out.push((g.input, w));
        }
        if let (Some(r), Some(value)) = (&self.reference, self.reference(t)) {
            out.push((r.input, value));
        }
    }

    fn reference(&self, t: f64) -> Option<f64> {
        self.reference.as_ref().map(|r| match &r.values {
            Fed::Table(samples) => crate::paper::interpolate(samples, t),
            Fed::Shape(shape) => shape.value(t),
        })
    }

    fn transfer(&mut self, name: &str, value: f64) -> f64 {
        match (&mut self.noise, name) {
            (Some(n), "altitude") => value + n.sigma * n.rng.normal(),
            _ => value,
        }
    }
}
