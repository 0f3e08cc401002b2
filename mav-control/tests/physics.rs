//! Closed-loop tests on the six-degree-of-freedom physics plant (`mav-physics`).

mod common;

use common::PhysicsPlant;
use mav_control::{run, Algorithm, AltitudeController, ControllerConfig, Reference, RunStats};
use mav_physics::{hover_amplitude_cycle_averaged, AeroMode, PlantParams};

const DT: f64 = 0.01;

fn fly(alg: Algorithm, plant: &mut PhysicsPlant, reference: &Reference, duration: f64) -> RunStats {
    let cfg = ControllerConfig {
        algorithm: alg,
        ..ControllerConfig::default()
    };
    let mut c = AltitudeController::new(cfg).unwrap();
    run(
        &mut c,
        plant,
        reference,
        duration,
        DT,
        None,
        |_, _, _, cmd| {
            assert!(cmd.amp_deg.iter().all(|a| (-90.0..=90.0).contains(a)));
        },
    )
}

#[test]
fn default_trim_is_the_physics_hover_amplitude() {
    let h = hover_amplitude_cycle_averaged(&PlantParams::default());
    assert!(
        (h - mav_control::DEFAULT_HOVER_AMPLITUDE_DEG).abs() < 1e-9,
        "{h}"
    );
}

#[test]
fn every_algorithm_holds_3_m_on_the_cycle_averaged_plant() {
    for alg in Algorithm::ALL {
        let mut plant = PhysicsPlant::cycle_averaged();
        let s = fly(alg, &mut plant, &Reference::Constant { level: 3.0 }, 40.0);
        println!(
            "{}: RMSE {:.4} m, last 10 s RMSE {:.5} m, final error {:.5} m, max |roll| {:.2e}, max |pitch| {:.2e} rad",
            alg.name(),
            s.rmse,
            s.rmse_last_quarter,
            s.final_error,
            s.max_abs_roll,
            s.max_abs_pitch
        );
        assert!(s.rmse_last_quarter < 0.02, "{}: {s:?}", alg.name());
        assert!(s.final_error.abs() < 0.02, "{}: {s:?}", alg.name());
    }
}

#[test]
fn every_algorithm_holds_3_m_with_an_unmodelled_payload() {
    // 15 % extra mass: the trim is wrong, so the fixed fuzzy law (a PD surface) settles
    // with an offset while PID and the adaptive law remove it.
    for alg in Algorithm::ALL {
        let mut plant = PhysicsPlant::cycle_averaged().with_payload(common::TRAINING_PAYLOAD);
        let s = fly(alg, &mut plant, &Reference::Constant { level: 3.0 }, 60.0);
        println!(
            "{} with payload: last 15 s RMSE {:.4} m, final error {:.4} m",
            alg.name(),
            s.rmse_last_quarter,
            s.final_error
        );
        let tol = if alg == Algorithm::FixedFuzzy {
            0.5
        } else {
            0.03
        };
        assert!(s.rmse_last_quarter < tol, "{}: {s:?}", alg.name());
    }
}

#[test]
fn attitude_stays_level_under_a_crosswind() {
    // With the default geometry (centres of pressure level with the CG) the wind's force
    // passes through the CG, so this checks that wind-induced drift and the changed
    // counter-force leave the loops undisturbed; `attitude_hold_levels_an_initial_tilt_
    // disturbance` is the test that exercises the attitude loops themselves.
    for alg in Algorithm::ALL {
        for wind in [[0.0, 3.0, 0.0], [3.0, 0.0, 0.0], [2.0, -2.0, 0.0]] {
            let mut plant = PhysicsPlant::cycle_averaged().with_wind(wind);
            let s = fly(alg, &mut plant, &Reference::Constant { level: 3.0 }, 40.0);
            println!(
                "{} wind {wind:?}: max |roll| {:.2} deg, max |pitch| {:.2} deg, last 10 s altitude RMSE {:.4} m, drift to ({:.1}, {:.1}) m",
                alg.name(),
                s.max_abs_roll.to_degrees(),
                s.max_abs_pitch.to_degrees(),
                s.rmse_last_quarter,
                plant.plant.outputs().x,
                plant.plant.outputs().y
            );
            assert!(s.max_abs_roll.to_degrees() < 3.0, "{}: {s:?}", alg.name());
            assert!(s.max_abs_pitch.to_degrees() < 3.0, "{}: {s:?}", alg.name());
            assert!(s.rmse_last_quarter < 0.05, "{}: {s:?}", alg.name());
        }
    }
}

#[test]
fn attitude_hold_levels_an_initial_tilt_disturbance() {
    // A 5 deg differential kick for 0.1 s rolls and pitches the vehicle; the loops must
    // bring it back level.
    for alg in Algorithm::ALL {
        let cfg = ControllerConfig {
            algorithm: alg,
            ..ControllerConfig::default()
        };
        let mut c = AltitudeController::new(cfg).unwrap();
        let mut plant = PhysicsPlant::cycle_averaged();
        use mav_control::ControlledPlant;
        let mut max_tilt: f64 = 0.0;
        for k in 0..2000 {
            let m = plant.measure();
            let mut cmd = c.step(&m, 3.0, DT);
            if (1000..1010).contains(&k) {
                cmd.amp_deg[0] += 5.0;
                cmd.amp_deg[1] -= 5.0;
                cmd.amp_deg[2] += 3.0;
            }
            plant.actuate(cmd.amp_deg, DT);
            max_tilt = max_tilt.max(m.roll.abs()).max(m.pitch.abs());
        }
        let o = plant.plant.outputs();
        println!(
            "{}: peak tilt {:.2} deg, after 10 s roll {:.3} pitch {:.3} deg",
            alg.name(),
            max_tilt.to_degrees(),
            o.roll.to_degrees(),
            o.pitch.to_degrees()
        );
        assert!(max_tilt > 0.01, "the kick should tilt it");
        assert!(o.roll.abs() < 0.005 && o.pitch.abs() < 0.005);
    }
}

#[test]
fn adaptive_fuzzy_holds_3_m_on_the_instantaneous_plant() {
    // The wingbeat-resolved mode: the same controller, looser bound for the wingbeat ripple.
    let mut plant = PhysicsPlant::new(PlantParams::default(), AeroMode::Instantaneous);
    let s = fly(
        Algorithm::AdaptiveFuzzy,
        &mut plant,
        &Reference::Constant { level: 3.0 },
        30.0,
    );
    println!("instantaneous: {s:?}");
    assert!(s.rmse_last_quarter < 0.05, "{s:?}");
    assert!(s.max_abs_roll < 0.05 && s.max_abs_pitch < 0.05, "{s:?}");
}
