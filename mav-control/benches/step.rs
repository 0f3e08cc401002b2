//! ns per controller step for each law on each plumbing (not a timed test; target under 1 us).
//! cargo bench -p mav-control --bench step

use std::hint::black_box;
use std::time::Instant;

use mav_control::{AltitudeController, ControllerConfig, Law, Measurement, Plumbing};

fn main() {
    const STEPS: usize = 2_000_000;
    for (&plumbing, &law) in Plumbing::ALL
        .iter()
        .flat_map(|p| Law::ALL.iter().map(move |l| (p, l)))
    {
        let cfg = ControllerConfig::tuned(law, plumbing);
        let mut c = AltitudeController::new(cfg).expect("shipped config is valid");
        // A synthetic but varied measurement stream so the adaptation does real work.
        let mut m = Measurement::default();
        let mut acc = 0.0;
        let t0 = Instant::now();
        for k in 0..STEPS {
            let t = k as f64 * 0.01;
            m.altitude = 2.0 + 0.5 * (0.7 * t).sin();
            m.roll = 0.01 * (3.1 * t).sin();
            m.pitch = 0.01 * (2.3 * t).cos();
            m.w_b = [0.1 * (5.0 * t).cos(), 0.05 * (4.0 * t).sin(), 0.01];
            let cmd = c.step(black_box(&m), black_box(3.0), 0.01);
            acc += cmd.amp_deg[0];
        }
        let ns = t0.elapsed().as_nanos() as f64 / STEPS as f64;
        black_box(acc);
        println!("{:22} {:7.1} ns/step", format!("{law}/{plumbing}"), ns);
    }
}
