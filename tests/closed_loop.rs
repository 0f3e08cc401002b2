//! The packaged controller closes the loop on the packaged plant in the built-in master.

mod common;

use fwmav::master::{Fmu, Loop, NoDrive, Side, StartValues};
use mav_control::{Law, Plumbing};

fn dist(id: &str) -> Fmu {
    Fmu::load(&common::packaged(id)).unwrap()
}

/// How far from 3 m each law on each plumbing was over the last 10 s when measured (commit
/// 1fef7a3; the plant starts at its default amplitude 0, not in trim, so the figures differ
/// from tests/python/test_closed_loop.py's). It may grow 3x, and no less than to 1 um where
/// the hold is exact to rounding.
fn measured_hold(law: Law, plumbing: Plumbing) -> f64 {
    match (law, plumbing) {
        (Law::AdaptiveFuzzy, Plumbing::Plain) => 5.15e-3,
        (Law::AdaptiveFuzzy, Plumbing::Shared) => 3.29e-4,
        (Law::Pid, Plumbing::Plain) => 1.24e-3,
        (Law::Pid, Plumbing::Shared) => 2.42e-7,
        (Law::FixedFuzzy, Plumbing::Plain) => 1.96e-13,
        (Law::FixedFuzzy, Plumbing::Shared) => 9.26e-5,
        (Law::Adrc, Plumbing::Plain) => 1.74e-11,
        (Law::Adrc, Plumbing::Shared) => 9.06e-6,
        (Law::PaperFuzzy, Plumbing::Plain) => 1.68e-2, // it hunts (docs/results.md)
        (Law::PaperFuzzy, Plumbing::Shared) => 3.34e-3,
    }
}

#[test]
fn every_law_on_every_plumbing_holds_3_m_on_the_physics_plant() {
    let plant = dist("FWMAVPlant");
    let controller = dist("FWMAVController");
    for &plumbing in Plumbing::ALL {
        for &law in Law::ALL {
            let name = format!("{law}/{plumbing}");
            let ctrl = StartValues {
                integers: vec![
                    ("law".into(), law.code()),
                    ("plumbing".into(), plumbing.code()),
                    ("reference".into(), 1),
                ],
                reals: vec![("ref_level".into(), 3.0)],
                ..Default::default()
            };
            let mut lp =
                Loop::new(&plant, &StartValues::default(), &controller, &ctrl, 30.0).unwrap();
            assert_eq!(
                lp.connections(),
                4 + 6,
                "amp_1..4 one way; altitude, roll, pitch, w_b* back"
            );
            let probes = [
                lp.probe(Side::Plant, "altitude").unwrap(),
                lp.probe(Side::Plant, "roll").unwrap(),
                lp.probe(Side::Plant, "pitch").unwrap(),
            ];
            let rows = lp
                .run_with(0.01, 3000, &mut NoDrive, |lp| {
                    probes
                        .iter()
                        .map(|&p| lp.read(p))
                        .collect::<Result<Vec<_>, _>>()
                })
                .unwrap();
            let tail = &rows[2000..];
            let worst = tail.iter().map(|r| (r[0] - 3.0).abs()).fold(0.0, f64::max);
            let tolerance = (3.0 * measured_hold(law, plumbing)).max(1e-6);
            assert!(
                worst <= tolerance,
                "{name}: |altitude - 3| up to {worst:e} m over the last 10 s (allowed {tolerance:e})"
            );
            // Equal amplitudes on the four wings of a symmetric vehicle: exactly level
            // (measured: 0 for every law).
            assert!(
                rows.iter().all(|r| r[1] == 0.0 && r[2] == 0.0),
                "{name}: level flight"
            );
        }
    }
}
