//! Controller tests on the vertical surrogate plant (no physics dependency needed).

use mav_control::fuzzy_controller::FuzzyConfig;
use mav_control::partition::{place, synthetic_data};
use mav_control::tuning::{self, TrainingCase};
use mav_control::{
    run, AltitudeController, AttitudeCommand, ClosingCurve, ControlledPlant, ControllerConfig,
    FuzzyController, Law, LawInput, Measurement, Mixer, Plumbing, Reference, RuleBase, SensorNoise,
    VerticalSurrogate, RULES, SETS,
};

const DT: f64 = 0.01;

/// `law` on `plumbing` with the shipped gains.
fn controller(law: Law, plumbing: Plumbing) -> AltitudeController {
    AltitudeController::new(ControllerConfig::tuned(law, plumbing))
        .expect("shipped config is valid")
}

/// Every law on every plumbing.
fn combinations() -> impl Iterator<Item = (Law, Plumbing)> {
    Plumbing::ALL
        .iter()
        .flat_map(|&p| Law::ALL.iter().map(move |&l| (l, p)))
}

/// The braking curve the shared plumbing builds for the fuzzy config `cfg`, and the command
/// range it plans on.
fn shared_curve(cfg: &FuzzyConfig) -> (ClosingCurve, (f64, f64)) {
    let lift = ControllerConfig::default().lift_law();
    let authority = lift.acceleration_range(1.0);
    let stages = mav_control::StageConfig::default();
    let curve = ClosingCurve {
        gain: cfg.closing_gain,
        brake_climbing: stages.braking_fraction * -authority.0,
        brake_descending: stages.braking_fraction * authority.1,
    };
    (curve, authority)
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
    // A PIN of this implementation's full-precision value, meaningful beside the hand
    // computation above, which fixes it to 1e-6.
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
    // e = 0.5 m: a demand of lambda e = 1 m/s.
    let fc = FuzzyController::new(cfg, false, rb);
    // The pin above, through the scaling.
    assert!((fc.evaluate(1.0, -2.0, 0.0) - 25.682_005_489_517_916).abs() < 1e-12);
    // Inputs beyond the range are clipped to its edge.
    assert_eq!(fc.evaluate(200.0, 0.0, 0.0), fc.evaluate(4.0, 0.0, 0.0));
}

#[test]
fn inference_far_from_every_set_takes_the_nearest_rule_instead_of_dividing_by_a_subnormal_sum() {
    // Sets 0.05 wide around 0.8 on x_e: at x_e = -1 each product is about 1e-316, a subnormal
    // whose reciprocal overflows. The paper's law can crowd its sets like this.
    let c = [0.70, 0.75, 0.80, 0.85, 0.90];
    let r = [-0.08, -0.03, 0.02, 0.07, 0.14];
    let mut consequents = [0.0; RULES];
    for (j, th) in consequents.iter_mut().enumerate() {
        *th = j as f64;
    }
    let rb = RuleBase {
        centres: [c, r],
        widths: [[0.05; SETS]; 2],
        consequents,
    };
    let inf = rb.infer([-1.0, -0.95]);
    assert_eq!(inf.u, 0.0, "the rule of the lowest sets of both inputs");
    assert_eq!(inf.wbar[0], 1.0);
}

#[test]
fn far_gain_acts_only_beyond_the_learning_zone_and_only_for_a_still_reference() {
    let base = FuzzyConfig {
        far_gain: 0.0,
        ..FuzzyConfig::default()
    };
    let boosted = FuzzyConfig {
        far_gain: 3.0,
        ..base.clone()
    };
    let k = base.output_scale * base.rate_scale;
    let (curve, authority) = shared_curve(&base);
    let rules = base.initial_rule_base(&curve, authority);
    for learning in [false, true] {
        let plain = FuzzyController::new(base.clone(), learning, rules);
        let mut far = FuzzyController::new(boosted.clone(), learning, rules);
        let eval =
            |c: &FuzzyController, e: f64, de: f64, rate: f64| c.evaluate(curve.demand(e), de, rate);
        // Inside the zone (|s| below teach_limit) nothing changes.
        let (e, de) = (0.3, -0.2);
        assert!((de + curve.demand(e)).abs() < base.teach_limit);
        assert_eq!(eval(&far, e, de, 0.0), eval(&plain, e, de, 0.0));
        // 5 m below the target and still: |s| beyond the zone, the excess times 3 K added.
        for (e, de) in [(5.0, 0.0), (-5.0, 0.0), (2.0, 6.0)] {
            let s: f64 = de + curve.demand(e);
            let excess = s.abs() - base.teach_limit;
            assert!(excess > 0.0, "s = {s}");
            let extra = eval(&far, e, de, 0.0) - eval(&plain, e, de, 0.0);
            assert!(
                (extra - (3.0 * k * excess).copysign(s)).abs() < 1e-9,
                "learning {learning}, e {e}, de {de}: extra {extra}"
            );
        }
        // Half of it for a reference moving at half the zone's width, none at its width or
        // faster (the sine no law can follow).
        let still = eval(&far, 5.0, 0.0, 0.0) - eval(&plain, 5.0, 0.0, 0.0);
        for (rate, fraction) in [(0.5, 0.5), (1.0, 0.0), (2.0, 0.0)] {
            let r = rate * base.teach_limit;
            let got = eval(&far, 5.0, 0.0, r) - eval(&plain, 5.0, 0.0, r);
            assert!(
                (got - fraction * still).abs() < 1e-9,
                "rate {rate}: {got} vs {still}"
            );
        }
        // `update` applies what `evaluate` reports (dt = 0: no learning step).
        for (e, de) in [(0.3, -0.2), (5.0, 0.0), (-5.0, 1.0)] {
            let before = eval(&far, e, de, 0.0);
            let x = LawInput {
                e,
                e_shaped: curve.demand(e) / curve.gain,
                demand: curve.demand(e),
                de,
                lo: authority.0,
                hi: authority.1,
                ..LawInput::default()
            };
            assert_eq!(far.update(&x), before);
        }
    }
}

#[test]
fn fcm_placement_is_deterministic_sorted_and_bounded() {
    let cfg = FuzzyConfig::default();
    let (curve, authority) = shared_curve(&cfg);
    let a = cfg.initial_rule_base(&curve, authority);
    let b = cfg.initial_rule_base(&curve, authority);
    assert_eq!(a, b);
    let spec = cfg.partition_spec(&curve, authority);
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
    let fc = FuzzyController::new(cfg, false, a);
    let at = |e: f64| fc.evaluate(curve.demand(e), 0.0, 0.0);
    assert!(at(0.0).abs() < 0.05 * fc.config.output_scale);
    assert!(at(1.0) > at(0.2));
    assert!(at(-1.0) < at(-0.2));
}

/// The gain-change run: holding 3 m, then small 0.5 m steps every 20 s, the lift gain
/// dropping 40 % at t = 20 s (as if a payload were picked up) so the trim no longer holds
/// the vehicle up. Returns the RMSE from 20 s to the end and the final error.
fn gain_change_run(config: ControllerConfig) -> (f64, f64) {
    let mut c = AltitudeController::new(config).expect("shipped config is valid");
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

/// The adaptation's own effect: the adaptive law against the same law with the same gains and
/// its learning off (the rule base it starts from, frozen). The separately tuned fixed law and
/// PID are printed beside it; how they compare over many vehicles is the benchmark's question
/// (docs/results.md).
#[test]
fn adaptation_removes_the_steady_error_its_frozen_rule_base_keeps_after_a_gain_change() {
    for plumbing in [Plumbing::Shared, Plumbing::Plain] {
        let tuned = ControllerConfig::tuned(Law::AdaptiveFuzzy, plumbing);
        let frozen_config = ControllerConfig {
            law: Law::FixedFuzzy,
            ..tuned.clone()
        };
        let (adaptive, ea) = gain_change_run(tuned);
        let (frozen, ez) = gain_change_run(frozen_config);
        let (fixed, ef) = gain_change_run(ControllerConfig::tuned(Law::FixedFuzzy, plumbing));
        let (pid, ep) = gain_change_run(ControllerConfig::tuned(Law::Pid, plumbing));
        println!(
            "{plumbing}: RMSE after the gain change: adaptive {adaptive:.4} (final error {ea:.4}), \
             frozen {frozen:.4} ({ez:.4}), tuned fixed {fixed:.4} ({ef:.4}), PID {pid:.4} ({ep:.4})"
        );
        // Measured with the shipped gains: final error 0.0014 against 0.115 (shared), 0.095
        // against 1.15 (plain); RMSE 0.144 against 0.164, 0.127 against 1.14.
        assert!(
            ea.abs() < 0.25 * ez.abs(),
            "{plumbing}: final error {ea} adaptive against {ez} frozen"
        );
        assert!(
            adaptive < frozen,
            "{plumbing}: RMSE {adaptive} adaptive against {frozen} frozen"
        );
    }
}

#[test]
fn adaptation_lowers_the_error_over_time_after_a_gain_change() {
    // The same plant and periodic reference; learning shows as a lower error in the last
    // period than in the first period after the change.
    let mut c = controller(Law::AdaptiveFuzzy, Plumbing::Shared);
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
    // Measured (commit 1fef7a3): 0.946 in the first period, 0.455 from the second on.
    assert!(last < 0.6 * period_rmse[0], "{period_rmse:?}");
}

#[test]
fn learned_parameters_stay_bounded_over_one_hour_with_sensor_noise() {
    let adaptive = [
        (Law::AdaptiveFuzzy, Plumbing::Shared),
        (Law::AdaptiveFuzzy, Plumbing::Plain),
        (Law::PaperFuzzy, Plumbing::Shared),
        (Law::PaperFuzzy, Plumbing::Plain),
    ];
    for (law, plumbing) in adaptive {
        let cfg = ControllerConfig::tuned(law, plumbing);
        let (limit, width_min, width_max) = match law {
            Law::PaperFuzzy => (
                cfg.paper.consequent_limit,
                cfg.paper.width_min,
                cfg.paper.width_max,
            ),
            _ => (
                cfg.fuzzy.consequent_limit,
                cfg.fuzzy.width_min,
                cfg.fuzzy.width_max,
            ),
        };
        let offset_limit = cfg.stages.offset_limit;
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
            assert!(
                cmd.amp_deg.iter().all(|a| a.abs() <= 90.0 && a.is_finite()),
                "{law}/{plumbing} at {t} s: {cmd:?}"
            );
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
                let rb = c.rule_base().expect("a fuzzy law");
                assert!(rb.is_finite());
                assert!(rb.consequents.iter().all(|v| v.abs() <= limit));
                assert!(rb.centres.iter().flatten().all(|v| v.abs() <= 1.0));
                assert!(rb
                    .widths
                    .iter()
                    .flatten()
                    .all(|v| (width_min..=width_max).contains(v)));
                assert!(c.output_offset().abs() <= offset_limit);
            }
        }
        let rb = c.rule_base().unwrap();
        let init = c.initial_rule_base().unwrap();
        let drift = rb
            .consequents
            .iter()
            .zip(&init.consequents)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let rmse_tail = (sum_tail / n_tail as f64).sqrt();
        let rmse_head = (sum_head / n_head as f64).sqrt();
        println!(
            "{law}/{plumbing}: RMSE first 10 min {rmse_head:.4} m, last 10 min {rmse_tail:.4} m, largest consequent change {drift:.2} m/s^2"
        );
        // Still tracking after an hour (the gain follows the same 10 min cycle in both
        // windows): no parameter drift has degraded the loop. Claimed for the project's law
        // (see docs/controllers.md); the paper's law is only held to bounded parameters.
        if law == Law::AdaptiveFuzzy {
            assert!(
                rmse_tail < 1.2 * rmse_head,
                "{law}/{plumbing}: tail {rmse_tail} vs head {rmse_head}"
            );
        }
    }
}

/// Flies 60 s of an unreachable request, then 30 s of a 2 m hold on the nominal plant.
/// Returns (fraction of the first 60 s saturated, time to reach 2 m +/- 0.1, peak after the
/// switch, final altitude).
fn long_saturation(
    law: Law,
    plumbing: Plumbing,
    weak_gain: f64,
    first_ref: f64,
) -> (f64, f64, f64, f64) {
    let mut c = controller(law, plumbing);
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

/// What a 2 m step from rest on the floor does, after one step of `first_ref`: the recovery
/// is compared with this, which sees the same reference jump (and so the same derivative
/// kick) without the saturated history.
struct FreshStep {
    peak: f64,
    /// s to 2 m +/- 0.1.
    reached: f64,
    /// The altitude's range over the last 10 s of 30: where the law settles, a band when it
    /// holds 2 m in a limit cycle.
    settled: (f64, f64),
}

fn fresh_step(law: Law, plumbing: Plumbing, first_ref: f64) -> FreshStep {
    let mut c = controller(law, plumbing);
    let mut plant = VerticalSurrogate {
        ground: Some(0.0),
        ..VerticalSurrogate::default()
    };
    let (mut peak, mut reached) = (f64::MIN, None);
    let mut settled = (f64::INFINITY, f64::NEG_INFINITY);
    c.step(&plant.measure(), first_ref, DT);
    for k in 0..(30.0 / DT) as usize {
        let cmd = c.step(&plant.measure(), 2.0, DT);
        plant.actuate(cmd.amp_deg, DT);
        peak = peak.max(plant.altitude);
        if reached.is_none() && (plant.altitude - 2.0).abs() < 0.1 {
            reached = Some(k as f64 * DT);
        }
        if k as f64 * DT >= 20.0 {
            settled = (settled.0.min(plant.altitude), settled.1.max(plant.altitude));
        }
    }
    FreshStep {
        peak,
        reached: reached.unwrap_or(f64::INFINITY),
        settled,
    }
}

/// How the recovery from a long saturation is worse than the same step from rest (windup):
/// empty when it is not.
fn windup(name: &str, fresh: &FreshStep, (reached, peak, fin): (f64, f64, f64)) -> Vec<String> {
    let (lo, hi) = fresh.settled;
    println!(
        "{name}: a fresh step peaks at {:.2} m, reaches 2 m +/- 0.1 after {:.2} s and settles within {lo:.3}..{hi:.3} m",
        fresh.peak, fresh.reached
    );
    assert!(
        lo > 1.9 && hi < 2.1,
        "{name}: a fresh step settles within {lo}..{hi}"
    );
    let mut worse = Vec::new();
    if reached >= fresh.reached + 0.5 {
        worse.push(format!("took {reached} s"));
    }
    if peak >= fresh.peak + 0.25 {
        worse.push(format!("overshoot to {peak}"));
    }
    if !(lo - 0.02..=hi + 0.02).contains(&fin) {
        worse.push(format!(
            "final {fin}, where a fresh step settles within {lo}..{hi}"
        ));
    }
    worse
}

/// The two long saturations of the recovery test.
#[derive(Clone, Copy, PartialEq)]
enum Saturation {
    /// Too heavy to climb, asked for 20 m.
    PinnedHigh,
    /// On the floor, asked for -5 m.
    BelowTheFloor,
}

/// The laws that wind up in a long saturation, and why (docs/results.md): none of them is the
/// plumbing's doing.
fn known_windup(law: Law, plumbing: Plumbing, case: Saturation) -> Option<&'static str> {
    match (law, plumbing, case) {
        (Law::Adrc, _, Saturation::BelowTheFloor) => Some(
            "ADRC feeds its extended state observer's disturbance forward (its own observer on plain, the stage's on shared), which takes the floor's reaction for a disturbance and must unlearn it first",
        ),
        (Law::PaperFuzzy, _, Saturation::BelowTheFloor) => Some(
            "the paper's law has no learning zone and adapts through 60 s of saturated error; docs/results.md has what each case does",
        ),
        _ => None,
    }
}

/// Asserts the recovery is no worse than a fresh step, or, for a documented windup, that it
/// still is: a PIN of a limitation, meaningful beside the same law's fresh step from rest,
/// which settles within 0.1 m of 2 m (when a change fixes it, this fails and the docs must say
/// so).
fn assert_recovers(name: &str, why: Option<&str>, fresh: &FreshStep, run: (f64, f64, f64)) {
    let worse = windup(name, fresh, run);
    match why {
        Some(why) => {
            println!("{name}: winds up ({why}): {worse:?}");
            assert!(!worse.is_empty(), "{name}: no longer winds up");
        }
        None => assert!(worse.is_empty(), "{name}: {worse:?}"),
    }
}

#[test]
fn saturates_cleanly_and_recovers_after_a_long_saturation() {
    for (law, plumbing) in combinations() {
        let name = format!("{law}/{plumbing}");
        // Too heavy to climb (0.4 x lift: 0.9 g at full amplitude), asked for 20 m for
        // 60 s: every law pins the collective at +90 deg. Then the vehicle recovers its
        // lift and the reference drops to 2 m.
        let (sat, reached, peak, fin) = long_saturation(law, plumbing, 0.4, 20.0);
        println!(
            "{name} (pinned high): saturated {:.0} % of 60 s, 2 m +/- 0.1 after {reached:.2} s, peak {peak:.2} m, final {fin:.3} m",
            100.0 * sat
        );
        assert!(sat > 0.95, "{name}: saturated only {sat}");
        assert_recovers(
            &format!("{name} (pinned high)"),
            known_windup(law, plumbing, Saturation::PinnedHigh),
            &fresh_step(law, plumbing, 20.0),
            (reached, peak, fin),
        );

        // On the floor and asked for -5 m (below it) for 60 s, then 2 m.
        let (sat, reached, peak, fin) = long_saturation(law, plumbing, 1.0, -5.0);
        println!(
            "{name} (below the floor): saturated {:.0} % of 60 s, 2 m +/- 0.1 after {reached:.2} s, peak {peak:.2} m, final {fin:.3} m",
            100.0 * sat
        );
        assert_recovers(
            &format!("{name} (below the floor)"),
            known_windup(law, plumbing, Saturation::BelowTheFloor),
            &fresh_step(law, plumbing, -5.0),
            (reached, peak, fin),
        );
    }
}

#[test]
fn serde_round_trip_of_a_trained_controller_reproduces_the_next_outputs() {
    for (law, plumbing) in combinations() {
        let mut c = controller(law, plumbing);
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
        if matches!(law, Law::AdaptiveFuzzy | Law::PaperFuzzy) {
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
            assert_eq!(a, b, "{law}/{plumbing} step {k}");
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
            "stages.rate_filter_tau",
            Box::new(|c| c.stages.rate_filter_tau = -1.0),
        ),
        ("fuzzy.width_scale", Box::new(|c| c.fuzzy.width_scale = 0.0)),
        ("pid.kp", Box::new(|c| c.pid.kp = -1.0)),
        ("pid.kd", Box::new(|c| c.pid.kd = 0.0)),
        (
            "pid.integral_limit",
            Box::new(|c| c.pid.integral_limit = f64::INFINITY),
        ),
        (
            "fuzzy.closing_gain",
            Box::new(|c| c.fuzzy.closing_gain = 0.0),
        ),
        (
            "stages.braking_fraction",
            Box::new(|c| c.stages.braking_fraction = 1.5),
        ),
        (
            "stages.observer_bandwidth",
            Box::new(|c| c.stages.observer_bandwidth = f64::NAN),
        ),
        (
            "stages.offset_dead_zone",
            Box::new(|c| c.stages.offset_dead_zone = 50.0),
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
        ("adrc.b0", Box::new(|c| c.adrc.b0 = 0.0)),
        ("paper.replacement", Box::new(|c| c.paper.replacement = 2.0)),
        ("paper.width_max", Box::new(|c| c.paper.width_max = 0.03)),
        (
            "attitude.kd_roll",
            Box::new(|c| c.attitude.kd_roll = f64::NAN),
        ),
    ];
    assert!(ControllerConfig::default().validate().is_ok());
    for (field, break_it) in cases {
        let mut c = ControllerConfig::default();
        break_it(&mut c);
        let err = c.validate().expect_err(field).to_string();
        assert!(err.contains(field), "error {err:?} should name {field}");
        assert!(AltitudeController::new(c).is_err());
    }
    // A partial JSON config: that law's shipped gains with the given fields over them.
    let c = ControllerConfig::from_json(r#"{"law":"pid","plumbing":0,"pid":{"kp":3.0}}"#).unwrap();
    assert_eq!((c.law, c.plumbing), (Law::Pid, Plumbing::Plain));
    assert_eq!(c.pid.kp, 3.0);
    assert_eq!(
        c.pid.kd,
        ControllerConfig::tuned(Law::Pid, Plumbing::Plain).pid.kd
    );
    for (json, needle) in [
        (r#"{"law": 9}"#, "law = 9"),
        (r#"{"law": "bang"}"#, "\"bang\""),
        (r#"{"pid": {"kq": 1}}"#, "pid.kq"),
        (r#"{"pid": {"kp": -1}}"#, "pid.kp"),
        (r#"[1]"#, "JSON object"),
        ("{", "not valid JSON"),
    ] {
        let err = ControllerConfig::from_json(json).unwrap_err().to_string();
        assert!(err.contains(needle), "{json}: {err}");
    }
    assert_eq!(
        ControllerConfig::from_json("").unwrap(),
        ControllerConfig::default()
    );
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
    let c = controller(Law::AdaptiveFuzzy, Plumbing::Shared);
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
    let mut c = controller(Law::AdaptiveFuzzy, Plumbing::Shared);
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
fn tuner_spends_its_budget_and_improves_on_a_poor_start() {
    let cases = vec![step_case(2.0, 10.0)];
    let mut base = ControllerConfig::untuned(Law::Pid, Plumbing::Plain);
    base.pid.kp = 2.0;
    let space = tuning::space(Law::Pid, Plumbing::Plain);
    let r = tuning::tune(&base, &space, &cases, 12, 1, DT);
    assert_eq!(r.evaluations, 12);
    // Measured (commit 1fef7a3): 1.131 -> 0.397 from kp = 2 in 12 evaluations.
    assert!(
        r.cost < 0.5 * r.initial_cost,
        "{} -> {}",
        r.initial_cost,
        r.cost
    );
    // Deterministic for a seed.
    let r2 = tuning::tune(&base, &space, &cases, 12, 1, DT);
    assert_eq!(r.cost, r2.cost);
    // One search per seed on its own thread, each the one `tune` gives, best first.
    let seeds = [3, 1, 2];
    let runs = tuning::tune_best_of(&base, &space, &cases, 12, &seeds, DT);
    assert_eq!(runs.len(), seeds.len());
    assert!(runs.windows(2).all(|w| w[0].1.cost <= w[1].1.cost));
    for (seed, run) in &runs {
        let alone = tuning::tune(&base, &space, &cases, 12, *seed, DT);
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
fn every_law_searches_the_knobs_of_the_stages_it_reads_and_no_others() {
    for (law, plumbing) in combinations() {
        let space: Vec<&str> = tuning::space(law, plumbing)
            .iter()
            .map(|p| p.path)
            .collect();
        let has = |k: &str| space.contains(&k);
        let plain = plumbing == Plumbing::Plain;
        // ADRC brings its own observer where the plumbing has none, and uses the plumbing's
        // where it has one.
        let own_observer = law == Law::Adrc && plain;
        assert_eq!(
            has("stages.rate_filter_tau"),
            plain && !own_observer,
            "{law}/{plumbing}"
        );
        assert_eq!(has("stages.observer_bandwidth"), !plain, "{law}/{plumbing}");
        assert_eq!(
            has("adrc.observer_bandwidth"),
            own_observer,
            "{law}/{plumbing}"
        );
        for k in [
            "stages.braking_fraction",
            "stages.offset_rate",
            "stages.offset_limit",
            "stages.offset_zone",
        ] {
            assert_eq!(has(k), !plain, "{law}/{plumbing}: {k}");
        }
        let prefix = match law {
            Law::Pid => "pid.",
            Law::AdaptiveFuzzy | Law::FixedFuzzy => "fuzzy.",
            Law::Adrc => "adrc.",
            Law::PaperFuzzy => "paper.",
        };
        assert!(
            space
                .iter()
                .all(|k| k.starts_with(prefix) || k.starts_with("stages.")),
            "{law}/{plumbing}: {space:?}"
        );
        // The relative rates come after the gains they are relative to.
        let first_relative = tuning::space(law, plumbing)
            .iter()
            .position(|p| matches!(p.search, mav_control::Search::RelativeRate(..)));
        if let Some(i) = first_relative {
            assert!(tuning::space(law, plumbing)[i..]
                .iter()
                .all(|p| matches!(p.search, mav_control::Search::RelativeRate(..))));
        }
    }
    // The fixed law is tuned on its own, without the learning rates.
    let fixed = tuning::space(Law::FixedFuzzy, Plumbing::Shared);
    for learning in [
        "fuzzy.rate_consequent",
        "fuzzy.rate_centre",
        "fuzzy.rate_width",
    ] {
        assert!(fixed.iter().all(|p| p.path != learning), "{learning}");
    }
}

#[test]
fn refinement_starts_from_its_base_and_spends_no_more_than_its_budget() {
    let cases = vec![step_case(-3.0, 8.0)];
    let base = ControllerConfig::untuned(Law::AdaptiveFuzzy, Plumbing::Shared);
    let space = tuning::space(Law::AdaptiveFuzzy, Plumbing::Shared);
    let r = tuning::refine(&base, &space, &cases, 40, DT);
    assert_eq!(r.initial_cost, tuning::cost(&base, &cases, DT));
    assert!(r.evaluations <= 40);
    // Measured (commit 1fef7a3): 0.818 -> 0.651 in 40 evaluations, a fifth off.
    assert!(
        r.cost < 0.85 * r.initial_cost,
        "{} -> {}",
        r.initial_cost,
        r.cost
    );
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
        .map(|p| p.path)
        .collect();
    assert!(
        moved.is_empty() || moved == [space[0].path],
        "moved {moved:?}"
    );
    // Fields outside the space keep the base's values.
    assert_eq!(r.config.pid, base.pid);
    assert_eq!(r.config.fuzzy.leakage, base.fuzzy.leakage);
}

#[test]
fn reset_returns_to_the_constructed_state() {
    for (law, plumbing) in combinations() {
        let fresh = controller(law, plumbing);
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
        assert_ne!(c, fresh, "{law}/{plumbing}");
        c.reset();
        assert_eq!(c, fresh, "{law}/{plumbing}");
    }
}

/// A controller read back from its saved state passes the check of a restored state, with
/// every law on every plumbing and after steps; one whose law holds other settings than its
/// configuration, or another law, does not.
#[test]
fn a_saved_controller_passes_the_restore_check_and_a_tampered_one_does_not() {
    let meas = alt(0.5);
    for (law, plumbing) in combinations() {
        let mut c = controller(law, plumbing);
        for _ in 0..5 {
            c.step(&meas, 1.0, 0.01);
        }
        let saved = serde_json::to_value(&c).unwrap();
        let back: AltitudeController = serde_json::from_value(saved.clone()).unwrap();
        if let Err(e) = back.check_restored() {
            panic!("{law}/{plumbing}: {e}");
        }

        let mut other_law = saved.clone();
        let code = (law.code() + 1) % Law::ALL.len() as i32;
        other_law["config"]["law"] = serde_json::to_value(Law::from_code(code).unwrap()).unwrap();
        let back: AltitudeController = serde_json::from_value(other_law).unwrap();
        assert!(
            back.check_restored().is_err(),
            "{law}/{plumbing} as another law"
        );
    }
    let c = controller(Law::AdaptiveFuzzy, Plumbing::Shared);
    let mut saved = serde_json::to_value(&c).unwrap();
    saved["law"]["Fuzzy"]["config"]["width_max"] = 0.0.into();
    let back: AltitudeController = serde_json::from_value(saved).unwrap();
    let e = back.check_restored().unwrap_err().to_string();
    assert!(e.contains("law"), "{e}");
}
