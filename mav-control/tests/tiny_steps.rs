//! Found by fuzzing (fuzz/, target controller_calls): a communication step of 1e-302 s, which
//! FMI allows (h > 0), turned the controller's state into NaN for good, and the FMU's
//! serialized state could then not be read back (JSON has no NaN). Every law must stay finite
//! for every step size > 0, down to the smallest subnormal.

use mav_control::{AltitudeController, ControllerConfig, Law, Measurement, Plumbing};

/// serde_json writes a non-finite number as null, which then does not read back as a number.
fn finite_state(c: &AltitudeController) -> bool {
    serde_json::from_str::<AltitudeController>(&serde_json::to_string(c).unwrap()).is_ok()
}

#[test]
fn tiny_steps_leave_every_law_finite() {
    for &plumbing in Plumbing::ALL {
        for &law in Law::ALL {
            for tiny in [
                0.01,
                1e-6,
                1e-9,
                1e-12,
                1e-160,
                1e-302,
                f64::MIN_POSITIVE,
                5e-324,
            ] {
                let mut c =
                    AltitudeController::new(ControllerConfig::tuned(law, plumbing)).unwrap();
                let mut z = 0.0;
                for k in 0..60 {
                    let m = Measurement {
                        altitude: z,
                        ..Measurement::default()
                    };
                    let dt = if k == 30 { tiny } else { 0.01 };
                    let cmd = c.step(&m, 1.0, dt);
                    assert!(
                        cmd.amp_deg.iter().all(|a| a.is_finite()) && cmd.error_rate.is_finite(),
                        "{law}/{plumbing}: a step of {tiny:e} s gave {cmd:?}"
                    );
                    z += 0.001;
                }
                assert!(
                    finite_state(&c),
                    "{law}/{plumbing}: a step of {tiny:e} s left a non-finite state"
                );
            }
        }
    }
}
