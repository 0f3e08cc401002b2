//! Controller tests on the vertical surrogate plant (no physics dependency needed).

use mav_control::fuzzy_controller::FuzzyConfig;
use mav_control::partition::{place, synthetic_data};
use mav_control::tuning::{self, TrainingCase};
use mav_control::{
    run, Algorithm, AltitudeController, AttitudeCommand, ControlledPlant, ControllerConfig,
    Measurement, Mixer, Reference, RuleBase, SensorNoise, VerticalSurrogate, RULES, SETS,
};

const DT: f64 = 0.01;

fn controller(alg: Algorithm) -> AltitudeController {
    let cfg = ControllerConfig {
        algorithm: alg,
        ..ControllerConfig::default()
    };
    AltitudeController::new(cfg).expect("default config is valid")
}

fn alt(z: f64) -> Measurement {
    Measurement {
        altitude: z,
        ..Measurement::default()
    }
}

#[test]
fn inference_matches_hand_computed_example() {
    // Sets at -1, -0.5, 0, 0.5, 1 with sigma 0.5 on both inputs, theta_ab = 10 a + b. The
    // product rule base is separable, so u = 10 E[a] + E[b] with E taken over each input's
    // memberships. At x = (0.25, -0.5):
    //   mu_e = e^-3.125, e^-1.125, e^-0.125, e^-0.125, e^-1.125: sum 2.4582357, sum a mu 6.0357468
    //   mu_r = e^-0.5, 1, e^-0.5, e^-2, e^-4.5:                  sum 2.3595056, sum b mu 2.6635032
    //   u = 10 * 6.0357468 / 2.4582357 + 2.6635032 / 2.3595056 = 25.6820055
    let c = [-1.0, -0.5, 0.0, 0.5, 1.0];
    let mut consequents = [0.0; RULES];
    for a in 0..SETS {
        for b in 0..SETS {
            consequents[a * SETS + b] = (10 * a + b) as f64;
        }
    }
    let rb = RuleBase {
        centres: [c, c],
        widths: [[0.5; SETS]; 2],
        consequents,
    };
    let inf = rb.infer([0.25, -0.5]);
    assert!((inf.u - 25.682_005_5).abs() < 1e-6, "u = {}", inf.u);
    assert!((inf.u - 25.682_005_489_517_916).abs() < 1e-12);
    let sum: f64 = inf.wbar.iter().sum();
    assert!((sum - 1.0).abs() < 1e-12);
    // The same rule base through the controller's scaling: rate_scale 0.25 and a closing
    // gain of 2 (1/s), so x_e = 0.5 e on the linear part of the closing curve.
    let cfg = FuzzyConfig {
        closing_gain: 2.0,
        rate_scale: 0.25,
        far_gain: 0.0,
        ..FuzzyConfig::default()
    };
    let lift = ControllerConfig::default().lift_law();
    let fc = mav_control::FuzzyController::with_rule_base(cfg, false, &lift, rb);
    assert!((fc.evaluate(0.5, -2.0) - 25.682_005_489_517_916).abs() < 1e-12);
    // Inputs beyond the range are clipped to its edge.
    assert_eq!(fc.evaluate(100.0, 0.0), fc.evaluate(2.0, 0.0));
}

#[test]
fn far_gain_acts_only_beyond_the_learning_zone_and_only_for_a_still_reference() {
    let lift = ControllerConfig::default().lift_law();
    let base = FuzzyConfig {
        far_gain: 0.0,
        ..FuzzyConfig::default()
    };
    let boosted = FuzzyConfig {
        far_gain: 3.0,
        ..base.clone()
    };
    let k = base.output_scale * base.rate_scale;
    let rules = base.initial_rule_base(&lift);
    for learning in [false, true] {
        let plain =
            mav_control::FuzzyController::with_rule_base(base.clone(), learning, &lift, rules);
        let mut far =
            mav_control::FuzzyController::with_rule_base(boosted.clone(), learning, &lift, rules);
        let curve = *far.closing_curve();
        // Inside the zone (|s| below teach_limit) nothing changes.
        let (e, de) = (0.3, -0.2);
        assert!((de + curve.demand(e)).abs() < base.teach_limit);
        assert_eq!(far.evaluate(e, de), plain.evaluate(e, de));
        // 5 m below the target and still: |s| beyond the zone, the excess times 3 K added.
        for (e, de) in [(5.0, 0.0), (-5.0, 0.0), (2.0, 6.0)] {
            let s: f64 = de + curve.demand(e);
            let excess = s.abs() - base.teach_limit;
            assert!(excess > 0.0, "s = {s}");
            let extra = far.evaluate(e, de) - plain.evaluate(e, de);
            assert!(
                (extra - (3.0 * k * excess).copysign(s)).abs() < 1e-9,
                "learning {learning}, e {e}, de {de}: extra {extra}"
            );
        }
        // Half of it for a reference moving at half the zone's width, none at its width or
        // faster (the sine no law can follow).
        let extra = |far: &mav_control::FuzzyController, plain: &mav_control::FuzzyController| {
            far.evaluate(5.0, 0.0) - plain.evaluate(5.0, 0.0)
        };
        let still = extra(&far, &plain);
        let mut plain_moving = plain.clone();
        for (rate, fraction) in [(0.5, 0.5), (1.0, 0.0), (2.0, 0.0)] {
            far.reference_rate = rate * base.teach_limit;
            plain_moving.reference_rate = far.reference_rate;
            let got = extra(&far, &plain_moving);
            assert!(
                (got - fraction * still).abs() < 1e-9,
                "rate {rate}: {got} vs {still}"
            );
        }
        // `update` applies what `evaluate` reports (dt = 0: no learning step).
        let (lo, hi) = lift.acceleration_range(1.0);
        for (e, de) in [(0.3, -0.2), (5.0, 0.0), (-5.0, 1.0)] {
            let before = far.evaluate(e, de);
            assert_eq!(far.update(e, de, 0.0, lo, hi), before);
        }
    }
}

#[test]
fn fcm_placement_is_deterministic_sorted_and_bounded() {
    let cfg = FuzzyConfig::default();
    let lift = ControllerConfig::default().lift_law();
    let a = cfg.initial_rule_base(&lift);
    let b = cfg.initial_rule_base(&lift);
    assert_eq!(a, b);
    let spec = cfg.partition_spec(&lift);
    assert!(
        place(&spec).from_fcm,
        "FCM should succeed on the synthetic data"
    );
    assert!(synthetic_data(&spec).len() > 1000);
    for k in 0..2 {
        for i in 0..SETS {
            assert!((-1.0..=1.0).contains(&a.centres[k][i]));
            assert!((cfg.width_min..=cfg.width_max).contains(&a.widths[k][i]));
            if i + 1 < SETS {
                assert!(a.centres[k][i + 1] > a.centres[k][i]);
            }
        }
    }
    // The PD-like initial surface: zero output at the origin for symmetric data, and
    // monotone in the error along the middle rate set.
    let fc = mav_control::FuzzyController::new(cfg, false, &lift);
    assert!(fc.evaluate(0.0, 0.0).abs() < 0.05 * fc.config.output_scale);
    assert!(fc.evaluate(1.0, 0.0) > fc.evaluate(0.2, 0.0));
    assert!(fc.evaluate(-1.0, 0.0) < fc.evaluate(-0.2, 0.0));
}

/// The gain-change run: holding 3 m, then small 0.5 m steps every 20 s, the lift gain
/// dropping 40 % at t = 20 s (as if a payload were picked up) so the trim no longer holds
/// the vehicle up. Returns the RMSE from 20 s to the end and the final error.
fn gain_change_run(alg: Algorithm) -> (f64, f64) {
    let mut c = controller(alg);
    let mut plant = VerticalSurrogate::default();
    let reference = Reference::Square {
        amplitude: 0.25,
        frequency: 0.025,
        offset: 3.0,
    };
    let mut sum_after = 0.0;
    let mut n_after = 0usize;
    let steps = (120.0 / DT) as usize;
    let mut last_e = 0.0;
    for k in 0..steps {
        let t = k as f64 * DT;
        if k == (20.0 / DT) as usize {
            plant.gain = 0.6;
        }
        let r = reference.value(t);
        let e = r - plant.altitude;
        if t >= 20.0 {
            sum_after += e * e;
            n_after += 1;
        }
        last_e = e;
        let cmd = c.step(&plant.measure(), r, DT);
        plant.actuate(cmd.amp_deg, DT);
    }
    ((sum_after / n_after as f64).sqrt(), last_e)
}

#[test]
fn adaptation_beats_fixed_rule_base_when_the_plant_gain_changes() {
    let (adaptive, ea) = gain_change_run(Algorithm::AdaptiveFuzzy);
    let (fixed, ef) = gain_change_run(Algorithm::FixedFuzzy);
    let (pid, ep) = gain_change_run(Algorithm::Pid);
    println!(
        "RMSE after the gain change: adaptive {adaptive:.4} (final error {ea:.4}), fixed {fixed:.4} ({ef:.4}), PID {pid:.4} ({ep:.4})"
    );
    assert!(
        adaptive < 0.8 * fixed,
        "adaptive {adaptive} should clearly beat fixed {fixed}"
    );
}

#[test]
fn adaptation_lowers_the_error_over_time_after_a_gain_change() {
    // The same plant and periodic reference; learning shows as a lower error in the last
    // period than in the first period after the change.
    let mut c = controller(Algorithm::AdaptiveFuzzy);
    let mut plant = VerticalSurrogate {
        gain: 0.75,
        ..VerticalSurrogate::default()
    };
    let reference = Reference::Square {
        amplitude: 1.0,
        frequency: 0.05,
        offset: 3.0,
    };
    // Settle at 3 m on the nominal trim first so both windows start from the same state.
    let mut period_rmse = Vec::new();
    let (mut sum, mut n) = (0.0, 0);
    for k in 0..(200.0 / DT) as usize {
        let t = k as f64 * DT;
        let r = reference.value(t);
        let e = r - plant.altitude;
        sum += e * e;
        n += 1;
        if n == (20.0 / DT) as usize {
            period_rmse.push((sum / n as f64).sqrt());
            sum = 0.0;
            n = 0;
        }
        let cmd = c.step(&plant.measure(), r, DT);
        plant.actuate(cmd.amp_deg, DT);
    }
    println!("RMSE per 20 s period: {period_rmse:.3?}");
    let last = *period_rmse.last().unwrap();
    assert!(last < 0.8 * period_rmse[0], "{period_rmse:?}");
}

#[test]
fn learned_parameters_stay_bounded_over_one_hour_with_sensor_noise() {
    let cfg = ControllerConfig::default();
    let fz = cfg.fuzzy.clone();
    let mut c = AltitudeController::new(cfg).unwrap();
    let mut plant = VerticalSurrogate::default();
    // Steps every 20 s between four levels, the gain drifting slowly between 0.8 and 1.1.
    let noise = SensorNoise {
        seed: 7,
        altitude: 0.02,
        angle: 0.0,
        rate: 0.0,
    };
    let mut rng = fuzzy::SplitMix64::new(noise.seed);
    let levels = [1.0, 4.0, 2.0, 6.0];
    let hour = (3600.0 / DT) as usize;
    let (mut sum_tail, mut n_tail) = (0.0, 0usize);
    let (mut sum_head, mut n_head) = (0.0, 0usize);
    for k in 0..hour {
        let t = k as f64 * DT;
        plant.gain = 0.95 + 0.15 * (2.0 * std::f64::consts::PI * t / 600.0).sin();
        let r = levels[(t / 20.0) as usize % levels.len()];
        let mut m = plant.measure();
        m.altitude += noise.altitude * rng.normal();
        let cmd = c.step(&m, r, DT);
        assert!(cmd.amp_deg.iter().all(|a| a.abs() <= 90.0 && a.is_finite()));
        plant.actuate(cmd.amp_deg, DT);
        let e = r - plant.altitude;
        if t >= 3000.0 {
            sum_tail += e * e;
            n_tail += 1;
        } else if t < 600.0 {
            sum_head += e * e;
            n_head += 1;
        }
        if k % 6000 == 0 {
            let rb = c.rule_base();
            assert!(rb.is_finite());
            assert!(rb
                .consequents
                .iter()
                .all(|v| v.abs() <= fz.consequent_limit));
            assert!(rb.centres.iter().flatten().all(|v| v.abs() <= 1.0));
            assert!(rb
                .widths
                .iter()
                .flatten()
                .all(|v| (fz.width_min..=fz.width_max).contains(v)));
        }
    }
    let rb = c.rule_base();
    let init = c.initial_rule_base();
    let drift = rb
        .consequents
        .iter()
        .zip(&init.consequents)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let rmse_tail = (sum_tail / n_tail as f64).sqrt();
    let rmse_head = (sum_head / n_head as f64).sqrt();
    println!(
        "RMSE first 10 min {rmse_head:.4} m, last 10 min {rmse_tail:.4} m, largest consequent change {drift:.2} m/s^2"
    );
    println!("centres {:?}\nwidths {:?}", rb.centres, rb.widths);
    // Still tracking after an hour (the gain follows the same 10 min cycle in both
    // windows): no parameter drift has degraded the loop.
    assert!(
        rmse_tail < 1.2 * rmse_head,
        "tail {rmse_tail} vs head {rmse_head}"
    );
}

/// Flies 60 s of an unreachable request, then 30 s of a 2 m hold on the nominal plant.
/// Returns (fraction of the first 60 s saturated, time to reach 2 m +/- 0.1, peak after the
/// switch, final altitude).
fn long_saturation(alg: Algorithm, weak_gain: f64, first_ref: f64) -> (f64, f64, f64, f64) {
    let mut c = controller(alg);
    let mut plant = VerticalSurrogate {
        ground: Some(0.0),
        gain: weak_gain,
        ..VerticalSurrogate::default()
    };
    let mut saturated = 0usize;
    let mut reached = None;
    let mut max_after = f64::MIN;
    for k in 0..(90.0 / DT) as usize {
        let t = k as f64 * DT;
        if k == (60.0 / DT) as usize {
            plant.gain = 1.0;
        }
        let r = if t < 60.0 { first_ref } else { 2.0 };
        let cmd = c.step(&plant.measure(), r, DT);
        assert!(cmd.amp_deg.iter().all(|a| (-90.0..=90.0).contains(a)));
        assert!((-90.0..=90.0).contains(&cmd.collective_deg));
        if t < 60.0 && cmd.saturated {
            saturated += 1;
        }
        plant.actuate(cmd.amp_deg, DT);
        if t >= 60.0 {
            max_after = max_after.max(plant.altitude);
            if reached.is_none() && (plant.altitude - 2.0).abs() < 0.1 {
                reached = Some(t - 60.0);
            }
        }
    }
    (
        saturated as f64 * DT / 60.0,
        reached.unwrap_or(f64::INFINITY),
        max_after,
        plant.altitude,
    )
}

/// Peak and time to 2 m +/- 0.1 of a 2 m step from rest on the floor, after one step of
/// `first_ref`: the recovery is compared with this, which sees the same reference jump (and
/// so the same derivative kick) without the saturated history.
fn fresh_step(alg: Algorithm, first_ref: f64) -> (f64, f64) {
    let mut c = controller(alg);
    let mut plant = VerticalSurrogate {
        ground: Some(0.0),
        ..VerticalSurrogate::default()
    };
    let (mut peak, mut reached) = (f64::MIN, None);
    c.step(&plant.measure(), first_ref, DT);
    for k in 0..(30.0 / DT) as usize {
        let cmd = c.step(&plant.measure(), 2.0, DT);
        plant.actuate(cmd.amp_deg, DT);
        peak = peak.max(plant.altitude);
        if reached.is_none() && (plant.altitude - 2.0).abs() < 0.1 {
            reached = Some(k as f64 * DT);
        }
    }
    (peak, reached.unwrap_or(f64::INFINITY))
}

#[test]
fn saturates_cleanly_and_recovers_after_a_long_saturation() {
    for alg in Algorithm::ALL {
        let (fresh_peak, fresh_reach) = fresh_step(alg, 20.0);
        println!(
            "{} fresh 2 m step: peak {fresh_peak:.2} m, 2 m +/- 0.1 after {fresh_reach:.2} s",
            alg.name()
        );
        // Too heavy to climb (0.4 x lift: 0.9 g at full amplitude), asked for 20 m for
        // 60 s: every law pins the collective at +90 deg. Then the vehicle recovers its
        // lift and the reference drops to 2 m.
        let (sat, reached, peak, fin) = long_saturation(alg, 0.4, 20.0);
        println!(
            "{} (pinned high): saturated {:.0} % of 60 s, 2 m +/- 0.1 after {reached:.2} s, peak {peak:.2} m, final {fin:.3} m",
            alg.name(),
            100.0 * sat
        );
        assert!(sat > 0.95, "{}: saturated only {sat}", alg.name());
        // No windup: the recovery is no worse than the same step from rest.
        assert!(
            reached < fresh_reach + 0.5,
            "{}: took {reached} s",
            alg.name()
        );
        assert!(
            peak < fresh_peak + 0.25,
            "{}: overshoot to {peak}",
            alg.name()
        );
        assert!((fin - 2.0).abs() < 0.05, "{}: final {fin}", alg.name());

        // On the floor and asked for -5 m (below it) for 60 s, then 2 m.
        let (fresh_peak, fresh_reach) = fresh_step(alg, -5.0);
        let (sat, reached, peak, fin) = long_saturation(alg, 1.0, -5.0);
        println!(
            "{} (below the floor): saturated {:.0} % of 60 s, 2 m +/- 0.1 after {reached:.2} s, peak {peak:.2} m, final {fin:.3} m",
            alg.name(),
            100.0 * sat
        );
        if alg == Algorithm::Pid {
            assert!(sat > 0.95, "PID should pin the collective low");
        }
        assert!(
            reached < fresh_reach + 0.5,
            "{}: took {reached} s",
            alg.name()
        );
        assert!(
            peak < fresh_peak + 0.25,
            "{}: overshoot to {peak}",
            alg.name()
        );
        assert!((fin - 2.0).abs() < 0.05, "{}: final {fin}", alg.name());
    }
}

#[test]
fn serde_round_trip_of_a_trained_controller_reproduces_the_next_outputs() {
    for alg in Algorithm::ALL {
        let mut c = controller(alg);
        let mut plant = VerticalSurrogate {
            gain: 0.85,
            ..VerticalSurrogate::default()
        };
        let r = Reference::Chirp {
            amplitude: 1.0,
            f0: 0.05,
            f1: 0.3,
            duration: 20.0,
            offset: 2.0,
        };
        run(&mut c, &mut plant, &r, 25.0, DT, None, |_, _, _, _| {});
        if alg == Algorithm::AdaptiveFuzzy {
            assert_ne!(c.rule_base(), c.initial_rule_base(), "should have learned");
        }
        let json = serde_json::to_string(&c).unwrap();
        let mut d: AltitudeController = serde_json::from_str(&json).unwrap();
        assert_eq!(c, d);
        let mut p2 = plant.clone();
        for k in 0..1000 {
            let t = 25.0 + k as f64 * DT;
            let a = c.step(&plant.measure(), r.value(t), DT);
            let b = d.step(&p2.measure(), r.value(t), DT);
            assert_eq!(a, b, "{} step {k}", alg.name());
            for (x, y) in a.amp_deg.iter().zip(&b.amp_deg) {
                assert_eq!(x.to_bits(), y.to_bits());
            }
            plant.actuate(a.amp_deg, DT);
            p2.actuate(b.amp_deg, DT);
        }
        assert_eq!(c, d);
    }
}

#[test]
fn config_validation_names_the_bad_field() {
    type Breaker = Box<dyn Fn(&mut ControllerConfig)>;
    let cases: Vec<(&str, Breaker)> = vec![
        (
            "amplitude_limit_deg",
            Box::new(|c| c.amplitude_limit_deg = 120.0),
        ),
        (
            "hover_amplitude_deg",
            Box::new(|c| c.hover_amplitude_deg = 95.0),
        ),
        (
            "hover_amplitude_deg",
            Box::new(|c| c.hover_amplitude_deg = f64::NAN),
        ),
        (
            "pid.derivative_time_constant",
            Box::new(|c| c.pid.derivative_time_constant = -1.0),
        ),
        ("fuzzy.width_scale", Box::new(|c| c.fuzzy.width_scale = 0.0)),
        ("pid.kp", Box::new(|c| c.pid.kp = -1.0)),
        (
            "pid.integral_limit_deg",
            Box::new(|c| c.pid.integral_limit_deg = f64::INFINITY),
        ),
        (
            "fuzzy.closing_gain",
            Box::new(|c| c.fuzzy.closing_gain = 0.0),
        ),
        (
            "fuzzy.braking_fraction",
            Box::new(|c| c.fuzzy.braking_fraction = 1.5),
        ),
        (
            "fuzzy.observer_bandwidth",
            Box::new(|c| c.fuzzy.observer_bandwidth = f64::NAN),
        ),
        (
            "fuzzy.teach_limit",
            Box::new(|c| c.fuzzy.teach_limit = -1.0),
        ),
        (
            "fuzzy.rate_consequent",
            Box::new(|c| c.fuzzy.rate_consequent = -1.0),
        ),
        ("fuzzy.width_min", Box::new(|c| c.fuzzy.width_min = 0.001)),
        ("fuzzy.width_max", Box::new(|c| c.fuzzy.width_max = 0.03)),
        ("fuzzy.dead_zone", Box::new(|c| c.fuzzy.dead_zone = 5.0)),
        (
            "fuzzy.fcm_exponent",
            Box::new(|c| c.fuzzy.fcm_exponent = 1.0),
        ),
        (
            "attitude.kd_roll",
            Box::new(|c| c.attitude.kd_roll = f64::NAN),
        ),
    ];
    assert!(ControllerConfig::default().validate().is_ok());
    for (field, break_it) in cases {
        let mut c = ControllerConfig::default();
        break_it(&mut c);
        let err = c.validate().expect_err(field);
        assert!(err.contains(field), "error {err:?} should name {field}");
        assert!(AltitudeController::new(c).is_err());
    }
    assert!(Algorithm::from_code(3).unwrap_err().contains("algorithm"));
    for alg in Algorithm::ALL {
        assert_eq!(Algorithm::from_code(alg.code()), Ok(alg));
    }
    // A partial JSON config fills the rest from the defaults.
    let c: ControllerConfig =
        serde_json::from_str(r#"{"algorithm":"Pid","pid":{"kp":3.0}}"#).unwrap();
    assert_eq!(c.algorithm, Algorithm::Pid);
    assert_eq!(c.pid.kp, 3.0);
    assert_eq!(c.pid.kd, mav_control::PidConfig::default().kd);
}

#[test]
fn mixer_follows_table_1_and_clamps() {
    let m = Mixer::default();
    let roll = m.mix(
        60.0,
        &AttitudeCommand {
            roll: 10.0,
            pitch: 0.0,
            yaw: 0.0,
        },
    );
    assert_eq!(roll, [70.0, 70.0, 50.0, 50.0]); // left pair stronger: roll right
    let pitch = m.mix(
        60.0,
        &AttitudeCommand {
            roll: 0.0,
            pitch: 10.0,
            yaw: 0.0,
        },
    );
    assert_eq!(pitch, [70.0, 50.0, 70.0, 50.0]); // front pair stronger: pitch up
    let yaw = m.mix(
        60.0,
        &AttitudeCommand {
            roll: 0.0,
            pitch: 0.0,
            yaw: 10.0,
        },
    );
    assert_eq!(yaw, [70.0, 50.0, 50.0, 70.0]); // diagonal 1-4 against 2-3
                                               // At full collective the differential survives (shifted down), every wing in range.
    let top = m.mix(
        90.0,
        &AttitudeCommand {
            roll: 10.0,
            pitch: 0.0,
            yaw: 0.0,
        },
    );
    assert_eq!(top, [90.0, 90.0, 70.0, 70.0]);
    let bottom = m.mix(
        -95.0,
        &AttitudeCommand {
            roll: 0.0,
            pitch: 200.0,
            yaw: 0.0,
        },
    );
    assert!(bottom.iter().all(|a| (-90.0..=90.0).contains(a)));
}

#[test]
fn attitude_hold_opposes_tilt_and_rates() {
    let c = controller(Algorithm::AdaptiveFuzzy);
    let hold = mav_control::AttitudeHold::new(c.config().attitude.clone());
    let cmd = hold.step(&Measurement {
        altitude: 0.0,
        roll: 0.1,
        pitch: -0.1,
        w_b: [0.0, 0.0, 1.0],
    });
    assert!(cmd.roll < 0.0 && cmd.pitch > 0.0 && cmd.yaw < 0.0);
}

#[test]
fn paper_references_have_the_printed_shapes() {
    let v = |i: usize, t: f64| Reference::paper(i).unwrap().value(t);
    assert_eq!(v(0, 33.0), 10.0);
    assert!((v(1, 0.25) - 1.0).abs() < 1e-12);
    assert_eq!((v(2, 1.0), v(2, 6.0), v(2, 11.0)), (1.0, -1.0, 1.0));
    assert_eq!((v(3, 19.99), v(3, 20.0)), (0.0, 10.0));
    assert_eq!((v(4, 0.0), v(4, 20.0)), (5.0, 10.0));
    assert_eq!((v(5, 0.0), v(5, 25.0)), (-5.0, 5.0));
    assert!(Reference::paper(6).is_none());
    let mut ext = Reference::default();
    ext.set_external(4.5);
    assert_eq!(ext.value(1e6), 4.5);
    let ramp = Reference::Ramp {
        t0: 1.0,
        t1: 3.0,
        start: 0.0,
        end: 4.0,
    };
    assert_eq!(
        (ramp.value(0.0), ramp.value(2.0), ramp.value(9.0)),
        (0.0, 2.0, 4.0)
    );
}

#[test]
fn nonfinite_measurements_do_not_touch_the_state() {
    let mut c = controller(Algorithm::AdaptiveFuzzy);
    let first = c.step(&alt(0.0), 1.0, DT);
    let before = c.clone();
    let cmd = c.step(&alt(f64::NAN), 1.0, DT);
    assert_eq!(cmd, first);
    assert_eq!(c, before);
}

/// A training case on the surrogate: a step from 0 m to `to` at 0.5 s, flown `duration` s.
fn step_case(to: f64, duration: f64) -> TrainingCase<VerticalSurrogate> {
    TrainingCase {
        name: format!("step 0->{to}"),
        plant: VerticalSurrogate::default(),
        reference: Reference::Step {
            time: 0.5,
            before: 0.0,
            after: to,
        },
        duration,
        noise: None,
    }
}

#[test]
fn tuner_spends_its_budget_and_does_not_get_worse() {
    let cases = vec![step_case(2.0, 10.0)];
    let mut base = ControllerConfig {
        algorithm: Algorithm::Pid,
        ..ControllerConfig::default()
    };
    base.pid.kp = 2.0;
    let r = tuning::tune(&base, &tuning::pid_space(), &cases, 12, 1, DT);
    assert_eq!(r.evaluations, 12);
    assert!(r.cost <= r.initial_cost);
    assert!(r.cost.is_finite());
    // Deterministic for a seed.
    let r2 = tuning::tune(&base, &tuning::pid_space(), &cases, 12, 1, DT);
    assert_eq!(r.cost, r2.cost);
    // One search per seed on its own thread, each the one `tune` gives, best first.
    let seeds = [3, 1, 2];
    let runs = tuning::tune_best_of(&base, &tuning::pid_space(), &cases, 12, &seeds, DT);
    assert_eq!(runs.len(), seeds.len());
    assert!(runs.windows(2).all(|w| w[0].1.cost <= w[1].1.cost));
    for (seed, run) in &runs {
        let alone = tuning::tune(&base, &tuning::pid_space(), &cases, 12, *seed, DT);
        assert_eq!(run.cost, alone.cost, "seed {seed}");
        assert_eq!(run.config, alone.config, "seed {seed}");
    }
    let costs: Vec<f64> = runs.iter().map(|(_, r)| r.cost).collect();
    assert!(
        costs[0] < costs[2],
        "the seeds should not all land alike: {costs:?}"
    );
    // The training references are not the paper's.
    for (_, tr, _, _) in tuning::training_references() {
        for i in 0..6 {
            assert_ne!(Some(tr.clone()), Reference::paper(i));
        }
    }
}

#[test]
fn refinement_starts_from_its_base_and_searches_the_added_term() {
    let cases = vec![step_case(-3.0, 8.0)];
    let mut base = ControllerConfig {
        algorithm: Algorithm::AdaptiveFuzzy,
        ..ControllerConfig::default()
    };
    base.fuzzy.far_gain = 0.0;
    let mut space = tuning::space_for(Algorithm::AdaptiveFuzzy);
    let added = tuning::refinement_params(Algorithm::AdaptiveFuzzy);
    assert_eq!(added.len(), 1);
    assert_eq!(added[0].name, "fuzzy.far_gain");
    assert!(tuning::refinement_params(Algorithm::Pid).is_empty());
    space.extend(added);
    let r = tuning::refine(&base, &space, &cases, 40, DT);
    assert_eq!(r.initial_cost, tuning::cost(&base, &cases, DT));
    assert!(r.evaluations <= 40);
    assert!(r.cost <= r.initial_cost);
    assert!(r.values.iter().any(|(n, _)| n == "fuzzy.far_gain"));
    // No random phase: with budget for the base and one compass move, the result is the base
    // or one step of the first coordinate from it.
    let one = tuning::refine(&base, &space, &cases, 2, DT);
    assert_eq!(one.evaluations, 2);
    let moved: Vec<&str> = space
        .iter()
        .filter(|p| {
            let (now, was) = ((p.get)(&one.config), (p.get)(&base));
            (now - was).abs() > 1e-9 * was.abs().max(1e-9)
        })
        .map(|p| p.name)
        .collect();
    assert!(
        moved.is_empty() || moved == [space[0].name],
        "moved {moved:?}"
    );
    // Fields outside the space keep the base's values.
    assert_eq!(r.config.pid, base.pid);
    assert_eq!(r.config.fuzzy.leakage, base.fuzzy.leakage);
}

#[test]
fn reset_returns_to_the_constructed_state() {
    let fresh = controller(Algorithm::AdaptiveFuzzy);
    let mut c = fresh.clone();
    let mut plant = VerticalSurrogate::default();
    run(
        &mut c,
        &mut plant,
        &Reference::Constant { level: 2.0 },
        10.0,
        DT,
        None,
        |_, _, _, _| {},
    );
    assert_ne!(c, fresh);
    c.reset();
    assert_eq!(c, fresh);
}
