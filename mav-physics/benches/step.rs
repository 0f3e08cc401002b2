//! Cost of one 0.01 s communication step in each aero mode, and the real-time factor of a
//! 100 s identification-style run. Run with `cargo bench -p mav-physics`.

use mav_physics::{AeroMode, Plant, PlantInputs, PlantParams};
use std::hint::black_box;
use std::time::Instant;

const H: f64 = 0.01;

fn inputs(t: f64) -> PlantInputs {
    let a = |f: f64, ph: f64| 65.0 + 5.0 * (2.0 * std::f64::consts::PI * f * t + ph).sin();
    PlantInputs {
        amp_deg: [a(0.3, 0.0), a(0.5, 1.0), a(0.7, 2.0), a(0.4, 3.0)],
        wind: [0.2, 0.0, 0.0],
        payload: 0.0,
    }
}

fn main() {
    for mode in [AeroMode::CycleAveraged, AeroMode::Instantaneous] {
        let params = PlantParams {
            amplitude_0: 60.0,
            ..PlantParams::default()
        };
        // Best of a few 100 s runs: the machine is shared, the minimum is the cost.
        let mut best = f64::INFINITY;
        for _ in 0..5 {
            let mut plant = Plant::new(params.clone(), mode).unwrap();
            let n = (100.0 / H) as usize;
            let start = Instant::now();
            for k in 0..n {
                plant.step(black_box(&inputs(k as f64 * H)), H).unwrap();
            }
            black_box(plant.outputs());
            best = best.min(start.elapsed().as_secs_f64());
        }
        let per_step_ns = best / (100.0 / H) * 1e9;
        println!(
            "{mode:?}: {per_step_ns:.0} ns per 0.01 s step, 100 s run in {:.3} ms, real-time factor {:.0}",
            best * 1e3,
            100.0 / best
        );
    }
}
