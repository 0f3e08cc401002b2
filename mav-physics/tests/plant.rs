//! Behaviour of the plant through its public API.

use mav_physics::{
    hover_amplitude_cycle_averaged, AeroMode, Plant, PlantInputs, PlantOutputs, PlantParams,
};
use nalgebra::Vector3;
use std::f64::consts::PI;

const H: f64 = 0.01;
const MODES: [AeroMode; 2] = [AeroMode::Instantaneous, AeroMode::CycleAveraged];

fn hover() -> f64 {
    hover_amplitude_cycle_averaged(&PlantParams::default())
}

/// A plant whose actuators already sit at `amp0` deg.
fn plant_at(amp0: f64, mode: AeroMode) -> Plant {
    let params = PlantParams {
        amplitude_0: amp0,
        ..PlantParams::default()
    };
    Plant::new(params, mode).unwrap()
}

fn inputs(amp_deg: [f64; 4]) -> PlantInputs {
    PlantInputs {
        amp_deg,
        ..PlantInputs::default()
    }
}

/// Runs for `duration` at step `h`, returning the outputs after every step.
fn run(plant: &mut Plant, u: &PlantInputs, duration: f64, h: f64) -> Vec<PlantOutputs> {
    let n = (duration / h).round() as usize;
    (0..n)
        .map(|_| {
            plant.step(u, h).unwrap();
            plant.outputs()
        })
        .collect()
}

#[test]
fn table_1_open_loop() {
    let a0 = hover();
    for mode in MODES {
        // Take-off: all four at 90 deg climbs and stays level.
        let mut p = plant_at(a0, mode);
        let out = run(&mut p, &inputs([90.0; 4]), 3.0, H);
        let last = out.last().unwrap();
        assert!(last.altitude > 1.0, "{mode:?} take-off: {last:?}");
        // measured exactly 0 at 640f6fa: the four wings' moments cancel to the bit
        assert!(last.roll == 0.0 && last.pitch == 0.0, "{last:?}");

        // (inputs, axis 0 = roll / 1 = pitch, sign)
        let cases = [
            ([90.0, 90.0, 60.0, 60.0], 0, 1.0),  // 1,2 > 3,4: roll right
            ([60.0, 60.0, 90.0, 90.0], 0, -1.0), // roll left
            ([90.0, 60.0, 90.0, 60.0], 1, 1.0),  // 1,3 > 2,4: pitch up
            ([60.0, 90.0, 60.0, 90.0], 1, -1.0), // pitch down
        ];
        for (amp, axis, sign) in cases {
            let mut p = plant_at(a0, mode);
            let out = run(&mut p, &inputs(amp), 2.0, H);
            let angle = |o: &PlantOutputs| if axis == 0 { o.roll } else { o.pitch };
            // The angle itself wraps once the vehicle tumbles: check it early, then check
            // that the body rate keeps its sign over the whole run.
            let early = angle(&out[9]);
            assert!(
                sign * early > 0.02,
                "{mode:?} {amp:?}: angle at 0.1 s = {early}"
            );
            for o in &out {
                assert!(sign * o.w_b[axis] > 0.0, "{mode:?} {amp:?}: {o:?}");
            }
            // The other axis moves far less (in instantaneous mode the unequal stroke drag
            // yaws the body, and roll x yaw couples gyroscopically into pitch).
            let other = |o: &PlantOutputs| if axis == 0 { o.pitch } else { o.roll };
            let (o9, a9) = (other(&out[9]), angle(&out[9]));
            // measured at most 0.016 (instantaneous, pitch inputs) at 640f6fa
            assert!(o9.abs() < 0.05 * a9.abs(), "{mode:?} {amp:?}: {o9} vs {a9}");
        }
    }
}

#[test]
fn hover_amplitude_by_bisection_matches_analytic() {
    let analytic = hover();
    assert!((55.0..=75.0).contains(&analytic), "hover {analytic} deg");
    // Upward acceleration over one step from rest with the actuators in trim.
    let climb = |a: f64| {
        let mut p = plant_at(a, AeroMode::CycleAveraged);
        p.step(&inputs([a; 4]), H).unwrap();
        -p.outputs().v_b[2]
    };
    let (mut lo, mut hi) = (0.0, 90.0);
    assert!(climb(lo) < 0.0 && climb(hi) > 0.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if climb(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let simulated = 0.5 * (lo + hi);
    assert!(
        // measured 7.1e-15 at 640f6fa
        (simulated - analytic).abs() < 2.2e-14,
        "bisection {simulated} vs analytic {analytic}"
    );
}

#[test]
fn cycle_averaged_lift_equals_closed_form() {
    for k in [2.0, 1.0] {
        let params = PlantParams {
            flap_omega_factor: k,
            ..PlantParams::default()
        };
        let plant = Plant::new(params.clone(), AeroMode::CycleAveraged).unwrap();
        let aero = plant.aero_model();
        let s = params.wing_area();
        let cl = 1.2 * (2.0 * params.alpha_mean.to_radians()).sin();
        let f = params.flap_frequency;
        for amp_deg in [30.0, 60.0, 90.0, -45.0] {
            let phi = f64::to_radians(amp_deg);
            // (pi^2/4) for k = 2, generally k^2 pi^2 / 16.
            let closed = k * k * PI * PI / 16.0
                * params.air_density
                * cl
                * s
                * (params.wing_length * params.r2_hat).powi(2)
                * f
                * f
                * phi
                * phi.abs();
            let one = aero.mean_normal_force_per_wing(phi);
            // measured at most 3.8e-16 (relative) at 640f6fa
            assert!(
                (one - closed).abs() < 1.1e-15 * closed.abs(),
                "{one} vs {closed}"
            );
            let w = aero.cycle_averaged_wrench(&[phi; 4], &Vector3::zeros(), &Vector3::zeros());
            // measured at most 1.5e-15 (relative), and exactly 0 off-axis, at 640f6fa
            assert!((-w.force.z - 4.0 * closed).abs() < 4.5e-15 * closed.abs());
            assert!(w.force.x == 0.0 && w.moment.norm() == 0.0);
        }
    }
}

/// Mean of the instantaneous wrench over `beats` wingbeats at frozen body motion.
fn instantaneous_mean(
    plant: &Plant,
    amp: &[f64; 4],
    v: &Vector3<f64>,
    w: &Vector3<f64>,
    beats: usize,
) -> (Vector3<f64>, Vector3<f64>) {
    let aero = plant.aero_model();
    let period = 2.0 * PI / aero.schedule.omega;
    let per_beat = 400;
    let n = beats * per_beat;
    let dt = period / per_beat as f64;
    let (mut f, mut m) = (Vector3::zeros(), Vector3::zeros());
    for i in 0..n {
        // Midpoint sampling avoids landing exactly on the stroke reversals.
        let wr = aero.instantaneous_wrench((i as f64 + 0.5) * dt, amp, v, w);
        f += wr.force;
        m += wr.moment;
    }
    (f / n as f64, m / n as f64)
}

#[test]
fn instantaneous_mean_matches_cycle_average() {
    let amp = [90.0, 60.0, 75.0, 45.0].map(f64::to_radians);
    let cases = [
        (Vector3::zeros(), Vector3::zeros()),
        (Vector3::new(0.5, -0.2, -0.3), Vector3::new(1.0, -0.5, 0.2)),
    ];
    let pitching = PlantParams {
        alpha_amplitude: 20.0,
        alpha_phase: 30.0,
        stroke_plane_inclination: 20.0,
        ..PlantParams::default()
    };
    for params in [PlantParams::default(), pitching] {
        let plant = Plant::new(params, AeroMode::Instantaneous).unwrap();
        let aero = plant.aero_model();
        for (v, w) in &cases {
            let (f, m) = instantaneous_mean(&plant, &amp, v, w, 50);
            let ca = aero.cycle_averaged_wrench(&amp, v, w);
            let fz = ca.force.z;
            // 50 wingbeats sampled at midpoints against the closed form: measured (commit
            // 1fef7a3) at most 6.2e-7 on the vertical force, 2.1e-6 on the whole force (both
            // relative to it) and 4.7e-7 on the moment (relative to a tenth of it); about 3x
            // each is allowed.
            assert!(
                (f.z - fz).abs() < 2e-6 * fz.abs(),
                "{f:?} vs {:?}",
                ca.force
            );
            // Every component, on the scale of the vertical force and its moments.
            let m_scale = fz.abs() * 0.1;
            assert!(
                (f - ca.force).norm() < 6e-6 * fz.abs(),
                "{f:?} vs {:?}",
                ca.force
            );
            assert!(
                (m - ca.moment).norm() < 1.5e-6 * m_scale,
                "{m:?} vs {:?}",
                ca.moment
            );
        }
    }

    // Simulated: the two modes climb alike (their difference is second order in the
    // wingbeat-induced body oscillation).
    let a0 = hover();
    let mut alt = Vec::new();
    for mode in MODES {
        let mut p = plant_at(a0, mode);
        let out = run(&mut p, &inputs([75.0; 4]), 3.0, H);
        alt.push(out.last().unwrap().altitude);
    }
    assert!(alt[1] > 1.0);
    // Measured: 4.961 m against 4.984 m, 0.45 % apart.
    assert!((alt[0] - alt[1]).abs() < 0.014 * alt[1], "{alt:?}");
}

#[test]
fn symmetric_inputs_stay_level() {
    let a0 = hover();
    for mode in MODES {
        for amp in [a0, 70.0, 40.0] {
            let mut p = plant_at(a0, mode);
            for o in run(&mut p, &inputs([amp; 4]), 10.0, H) {
                // measured exactly 0 on every step at 640f6fa
                assert!(o.roll == 0.0 && o.pitch == 0.0, "{mode:?} {o:?}");
                assert!(o.yaw == 0.0 && o.y == 0.0, "{mode:?} {o:?}");
            }
        }
    }
}

#[test]
fn zero_amplitude_falls_at_g_less_linear_drag() {
    let params = PlantParams::default();
    let (m, c, g) = (params.mass, params.body_drag_z, params.gravity);
    for mode in MODES {
        let mut p = Plant::new(params.clone(), mode).unwrap();
        let out = run(&mut p, &inputs([0.0; 4]), 3.0, H);
        for (i, o) in out.iter().enumerate() {
            let t = (i + 1) as f64 * H;
            let decay = (-c * t / m).exp();
            let v = m * g / c * (1.0 - decay);
            let drop = m * g / c * (t - m / c * (1.0 - decay));
            // measured at most 2.1e-14 (velocity) and 2.4e-11 (drop), relative, at 640f6fa
            assert!(
                (o.v_b[2] - v).abs() < 6e-14 * v,
                "{mode:?} t={t}: {} vs {v}",
                o.v_b[2]
            );
            assert!((-o.altitude - drop).abs() < 7e-11 * drop, "{mode:?} t={t}");
        }
        // Below free fall, i.e. the drag acts.
        let t = 3.0;
        // measured 0.778 g t at 640f6fa
        assert!(out.last().unwrap().v_b[2] < g * t * 0.93);
    }
}

/// Relative difference on a per-quantity scale (absolute floor for quantities near zero).
fn close(a: &PlantOutputs, b: &PlantOutputs, rel: f64) -> Result<(), String> {
    let va = flatten(a);
    let vb = flatten(b);
    for (i, (x, y)) in va.iter().zip(vb.iter()).enumerate() {
        let scale = x.abs().max(y.abs()).max(1.0);
        if (x - y).abs() > rel * scale {
            return Err(format!("component {i}: {x} vs {y}"));
        }
    }
    Ok(())
}

fn flatten(o: &PlantOutputs) -> Vec<f64> {
    let mut v = Vec::new();
    v.extend(o.v_b);
    v.extend(o.w_b);
    v.extend([o.altitude, o.x, o.y, o.roll, o.pitch, o.yaw]);
    v
}

/// Identification-style sweep: four sinusoids of +-`spread` deg around a common climb
/// schedule, changed every 0.01 s.
fn sweep_with(t: f64, spread: f64) -> PlantInputs {
    let a = |f: f64, ph: f64| {
        65.0 + 5.0 * (2.0 * PI * 0.3 * t).sin() + spread * (2.0 * PI * f * t + ph).sin()
    };
    PlantInputs {
        amp_deg: [a(0.3, 0.0), a(0.5, 1.0), a(0.7, 2.0), a(0.4, 3.0)],
        wind: [0.3 * (0.2 * t).sin(), 0.2, 0.0],
        payload: if t > 2.0 { 0.005 } else { 0.0 },
    }
}

/// Spread large enough to tumble the vehicle.
fn sweep(t: f64) -> PlantInputs {
    sweep_with(t, 10.0)
}

#[test]
fn communication_step_independence() {
    // Default sub-steps divide both communication steps, so the grids coincide and the
    // results agree to rounding even through a tumble.
    // The odd grid does not coincide (15 x 0.667 ms vs 8 x 0.625 ms, 3 x 3.33 ms vs
    // 2 x 2.5 ms), so it measures integration error; it flies a milder manoeuvre because a
    // tumbling open-loop vehicle amplifies any difference.
    let odd_grid = PlantParams {
        h_max_instantaneous: 7.0e-4,
        h_max_cycle_averaged: 3.5e-3,
        ..PlantParams::default()
    };
    // Relative tolerances, about 3x the largest difference measured over the 5 s (commit
    // 1fef7a3), per grid and mode: to rounding on the coinciding grid (2.2e-12 instantaneous,
    // 2.2e-13 cycle-averaged); 3.5e-4 and 1.3e-7 on the odd one.
    let tolerance = |odd: bool, mode: AeroMode| match (odd, mode) {
        (false, _) => 1e-11,
        (true, AeroMode::Instantaneous) => 1e-3,
        (true, AeroMode::CycleAveraged) => 4e-7,
    };
    for (params, spread, odd) in [(PlantParams::default(), 10.0, false), (odd_grid, 1.0, true)] {
        for mode in MODES {
            let mut a = Plant::new(params.clone(), mode).unwrap();
            let mut b = a.clone();
            for k in 0..500 {
                let u = sweep_with(k as f64 * H, spread);
                a.step(&u, H).unwrap();
                b.step(&u, H / 2.0).unwrap();
                b.step(&u, H / 2.0).unwrap();
                close(&a.outputs(), &b.outputs(), tolerance(odd, mode))
                    .map_err(|e| format!("{mode:?} t={}: {e}", a.time()))
                    .unwrap();
            }
            // measured 2.2e-14 at 640f6fa
            assert!((a.time() - b.time()).abs() < 7e-14);
        }
    }
}

#[test]
fn non_finite_input_is_rejected_and_state_kept() {
    for mode in MODES {
        let mut p = plant_at(60.0, mode);
        run(&mut p, &inputs([70.0; 4]), 0.2, H);
        let before = p.clone();
        let bad = [
            inputs([f64::NAN, 60.0, 60.0, 60.0]),
            PlantInputs {
                wind: [0.0, f64::INFINITY, 0.0],
                ..inputs([60.0; 4])
            },
            PlantInputs {
                payload: f64::NAN,
                ..inputs([60.0; 4])
            },
        ];
        for u in &bad {
            let e = p.step(u, H).unwrap_err().to_string();
            assert!(e.contains("not finite"), "{e}");
            assert_eq!(p, before);
        }
        assert!(p.step(&inputs([60.0; 4]), f64::NAN).is_err());
        assert!(p.step(&inputs([60.0; 4]), -H).is_err());
        assert_eq!(p, before);
        // h = 0 is a no-op.
        p.step(&inputs([60.0; 4]), 0.0).unwrap();
        assert_eq!(p, before);
    }
}

#[test]
fn clamp_is_reported() {
    let mut a = plant_at(60.0, AeroMode::CycleAveraged);
    let mut b = a.clone();
    let r = a.step(&inputs([120.0, 60.0, -200.0, 60.0]), H).unwrap();
    assert!(r.clamped && r.amp_clamped == [true, false, true, false] && !r.payload_clamped);
    let r = b.step(&inputs([90.0, 60.0, -90.0, 60.0]), H).unwrap();
    assert!(!r.clamped);
    assert_eq!(a.outputs(), b.outputs());
    let r = a
        .step(
            &PlantInputs {
                payload: -0.01,
                ..inputs([60.0; 4])
            },
            H,
        )
        .unwrap();
    assert!(r.clamped && r.payload_clamped);
    assert_eq!(r.substeps, 4);
}

#[test]
fn negative_amplitude_gives_downward_force() {
    for mode in MODES {
        let mut neg = plant_at(-60.0, mode);
        let mut zero = plant_at(0.0, mode);
        let down = run(&mut neg, &inputs([-60.0; 4]), 1.0, H);
        let fall = run(&mut zero, &inputs([0.0; 4]), 1.0, H);
        let (a, b) = (down.last().unwrap(), fall.last().unwrap());
        assert!(a.altitude < b.altitude - 0.3, "{mode:?}: {a:?} vs {b:?}");
    }
    let plant = plant_at(-60.0, AeroMode::Instantaneous);
    let amp = [-60f64.to_radians(); 4];
    let (f, _) = instantaneous_mean(&plant, &amp, &Vector3::zeros(), &Vector3::zeros(), 10);
    let ca = plant
        .aero_model()
        .cycle_averaged_wrench(&amp, &Vector3::zeros(), &Vector3::zeros());
    // z is down in the body frame.
    assert!(f.z > 0.0 && ca.force.z > 0.0);
    // Mirror image of the positive amplitude.
    let pos = plant.aero_model().cycle_averaged_wrench(
        &amp.map(|a| -a),
        &Vector3::zeros(),
        &Vector3::zeros(),
    );
    assert!((pos.force.z + ca.force.z).abs() < 1e-15);
}

#[test]
fn amplitude_to_lift_gain_is_monotone() {
    let aero = plant_at(0.0, AeroMode::CycleAveraged).aero_model();
    let mut last = f64::NEG_INFINITY;
    for i in -90..=90 {
        let l = aero.mean_normal_force_per_wing(f64::from(i).to_radians());
        assert!(l > last);
        last = l;
    }
}

#[test]
fn payload_slows_climb() {
    let a0 = hover();
    for mode in MODES {
        let mut light = plant_at(a0, mode);
        let mut heavy = plant_at(a0, mode);
        let mut switched = plant_at(a0, mode);
        let u = inputs([90.0; 4]);
        let loaded = PlantInputs { payload: 0.01, ..u };
        let l = run(&mut light, &u, 2.0, H);
        let h = run(&mut heavy, &loaded, 2.0, H);
        run(&mut switched, &u, 1.0, H);
        let s = run(&mut switched, &loaded, 1.0, H);
        let (l, h, s) = (l.last().unwrap(), h.last().unwrap(), s.last().unwrap());
        assert!(h.altitude < l.altitude - 0.2, "{mode:?}: {h:?} vs {l:?}");
        assert!(
            s.altitude < l.altitude && s.altitude > h.altitude,
            "{mode:?}"
        );
    }
}

#[test]
fn wind_pushes_downwind() {
    let a0 = hover();
    for mode in MODES {
        for yaw_0 in [0.0, 90.0] {
            for wind in [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0]] {
                let params = PlantParams {
                    amplitude_0: a0,
                    yaw_0,
                    ..PlantParams::default()
                };
                let mut p = Plant::new(params, mode).unwrap();
                let u = PlantInputs {
                    wind,
                    ..inputs([a0; 4])
                };
                let o = *run(&mut p, &u, 2.0, H).last().unwrap();
                let moved = o.x * wind[0] + o.y * wind[1];
                assert!(moved > 0.05, "{mode:?} yaw {yaw_0} wind {wind:?}: {o:?}");
            }
        }
    }
}

#[test]
fn ground_contact_holds_and_releases() {
    for mode in MODES {
        let params = PlantParams {
            ground_contact: 1.0,
            ..PlantParams::default()
        };
        let mut p = Plant::new(params.clone(), mode).unwrap();
        let out = run(&mut p, &inputs([30.0; 4]), 1.0, H);
        assert!(out.iter().all(|o| o.altitude == 0.0), "{mode:?}");
        let out = run(&mut p, &inputs([90.0; 4]), 1.0, H);
        assert!(out.last().unwrap().altitude > 0.2, "{mode:?}");
    }
}

#[test]
fn serde_round_trip_resumes_identically() {
    for mode in MODES {
        let mut a = plant_at(60.0, mode);
        for k in 0..50 {
            a.step(&sweep(k as f64 * H), H).unwrap();
        }
        let json = serde_json::to_string(&a).unwrap();
        let mut b: Plant = serde_json::from_str(&json).unwrap();
        assert_eq!(a, b);
        for k in 50..100 {
            a.step(&sweep(k as f64 * H), H).unwrap();
            b.step(&sweep(k as f64 * H), H).unwrap();
        }
        assert_eq!(a.outputs(), b.outputs());
    }
}

#[test]
fn invalid_params_are_rejected() {
    let params = PlantParams {
        flap_frequency: -1.0,
        ..PlantParams::default()
    };
    let e = Plant::new(params, AeroMode::CycleAveraged).unwrap_err();
    assert!(e.to_string().contains("flap_frequency"), "{e}");
}

#[test]
fn lift_scale_moves_the_hover_trim_as_the_lift_law_says() {
    // Lift ~ C_L a |a|: k times the lift coefficient hovers at 1/sqrt(k) times the amplitude,
    // and k = 1 is the fit itself, bit for bit.
    let base = PlantParams::default();
    let h0 = hover_amplitude_cycle_averaged(&base);
    for k in [0.8, 1.2] {
        let p = PlantParams {
            lift_scale: k,
            ..base.clone()
        };
        p.validate().unwrap();
        let h = hover_amplitude_cycle_averaged(&p);
        assert!((h - h0 / k.sqrt()).abs() < 1e-9 * h0, "{k}: {h} vs {h0}");
        // And the plant flown at the nominal trim climbs with more lift, sinks with less.
        let mut plant = Plant::new(
            PlantParams {
                amplitude_0: h0,
                ..p
            },
            AeroMode::CycleAveraged,
        )
        .unwrap();
        let out = run(&mut plant, &inputs([h0; 4]), 1.0, 0.01);
        let climb = out.last().unwrap().altitude;
        assert_eq!(climb > 0.0, k > 1.0, "{k}: {climb}");
    }
    let same = PlantParams {
        lift_scale: 1.0,
        ..base.clone()
    };
    assert_eq!(
        hover_amplitude_cycle_averaged(&same).to_bits(),
        h0.to_bits()
    );
    assert!(PlantParams {
        lift_scale: 0.0,
        ..base
    }
    .validate()
    .is_err());
}
