//! The packaged controller closes the loop on the packaged plant in the built-in master.

use fwmav::master::{Fmu, Loop, NoDrive, Side, StartValues};

fn dist(id: &str) -> Fmu {
    let path = fwmav::dist::workspace_root()
        .join("dist")
        .join(format!("{id}.fmu"));
    assert!(
        path.exists(),
        "{} is missing: run `cargo run --release -- dist`",
        path.display()
    );
    Fmu::load(&path).unwrap()
}

#[test]
fn every_law_on_every_plumbing_holds_3_m_on_the_physics_plant() {
    let plant = dist("FWMAVPlant");
    let controller = dist("FWMAVController");
    for (law, plumbing) in [0, 1].into_iter().flat_map(|p| (0..5).map(move |l| (l, p))) {
        let name = format!("law {law}, plumbing {plumbing}");
        let ctrl = StartValues {
            integers: vec![
                ("law".into(), law),
                ("plumbing".into(), plumbing),
                ("reference".into(), 1),
            ],
            reals: vec![("ref_level".into(), 3.0)],
            ..Default::default()
        };
        let mut lp = Loop::new(&plant, &StartValues::default(), &controller, &ctrl, 30.0).unwrap();
        assert_eq!(
            lp.connections(),
            4 + 6,
            "amp_1..4 one way; altitude, roll, pitch, w_b* back"
        );
        let altitude = lp.probe(Side::Plant, "altitude").unwrap();
        let roll = lp.probe(Side::Plant, "roll").unwrap();
        let rows = lp
            .run_with(0.01, 3000, &mut NoDrive, |lp| {
                Ok((lp.read(altitude)?, lp.read(roll)?))
            })
            .unwrap();
        let tail = &rows[2000..];
        let worst = tail
            .iter()
            .map(|(z, _)| (z - 3.0).abs())
            .fold(0.0, f64::max);
        assert!(
            worst < 0.2,
            "{name}: |altitude - 3| up to {worst} m over the last 10 s"
        );
        assert!(
            tail.iter().all(|(_, roll)| roll.abs() < 0.05),
            "{name}: level flight"
        );
    }
}
