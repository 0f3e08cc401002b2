//! `fwmav identify`: the quality it reaches, the shipped model, and its refusals.

use fwmav::identify::{self, config::Config};
use std::process::Command;

fn vaf(id: &identify::Identified, output: &str, model: &str) -> f64 {
    validation_vaf(id, output, model, "free-run")
}

fn validation_vaf(id: &identify::Identified, output: &str, model: &str, mode: &str) -> f64 {
    id.rows
        .iter()
        .find(|r| {
            r.output == output && r.model == model && r.split == "validation" && r.mode == mode
        })
        .and_then(|r| r.vaf)
        .unwrap_or(f64::NEG_INFINITY)
}

#[test]
fn the_default_identification_reaches_the_documented_quality() {
    let id = identify::identify(&Config::default()).unwrap();
    let ts = vaf(&id, "v_bz", "ts");
    assert!(ts >= 90.0, "validation free-run VAF of v_bz is {ts} %");
    assert!(
        ts > vaf(&id, "v_bz", "arx"),
        "TS beats ARX on v_bz in free run"
    );
    // The paper's setting (one MIMO product space, m = 2) collapses; the configured m does not.
    assert!(
        id.clustering_notes[0].contains("m = 2") && id.clustering_notes[0].contains("COLLAPSED")
    );
    assert!(
        id.clustering_notes[1..]
            .iter()
            .all(|n| n.contains("distinct")),
        "{:?}",
        id.clustering_notes
    );
    assert_eq!(
        id.rows.len(),
        6 * 2 * 2 * 3,
        "output x model x split x mode"
    );
    // Flown by the safety pilot, both models follow the physics plant's climb and sink on the
    // held-out flight (95.2 % for TS, 95.6 % for ARX today).
    for model in ["ts", "arx"] {
        let cl = validation_vaf(&id, "v_bz", model, "closed-loop");
        assert!(cl >= 90.0, "{model}: closed-loop VAF of v_bz is {cl} %");
    }
    // Fitted at rest at the trim, both models hover where the physics plant does, in a free
    // run of all six outputs (tilt and the other outputs included).
    let trims = identify::hover_trims(&id).unwrap();
    let physics = trims[0].1.unwrap();
    for (model, trim) in &trims[1..] {
        let trim = trim.unwrap();
        // measured 7.1e-15 for both at 640f6fa
        assert!(
            (trim - physics).abs() < 2.2e-14,
            "{model}: {trim} vs {physics}"
        );
    }
}

#[test]
fn without_the_rest_constraint_the_models_hover_off_the_trim() {
    let mut plain = Config::default();
    plain.model.rest_at_trim = false;
    let id = identify::identify(&plain).unwrap();
    let trims = identify::hover_trims(&id).unwrap();
    let physics = trims[0].1.unwrap();
    for (model, trim) in &trims[1..] {
        let trim = trim.unwrap();
        assert!(trim < physics - 3.0, "plain {model}: {trim} vs {physics}");
    }
}

fn numbers_close(a: &serde_json::Value, b: &serde_json::Value, path: &str) -> Result<(), String> {
    use serde_json::Value::*;
    match (a, b) {
        (Number(x), Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            let ok = (x - y).abs() <= 1e-6 * x.abs().max(y.abs()).max(1e-3);
            ok.then_some(())
                .ok_or_else(|| format!("{path}: {x} vs {y}"))
        }
        (Array(x), Array(y)) if x.len() == y.len() => x
            .iter()
            .zip(y)
            .enumerate()
            .try_for_each(|(i, (p, q))| numbers_close(p, q, &format!("{path}[{i}]"))),
        (Object(x), Object(y)) if x.len() == y.len() => x.iter().try_for_each(|(k, v)| {
            let w = y.get(k).ok_or_else(|| format!("{path}.{k} missing"))?;
            numbers_close(v, w, &format!("{path}.{k}"))
        }),
        _ if a == b => Ok(()),
        _ => Err(format!("{path}: {a} vs {b}")),
    }
}

/// Checks that the model shipped in the plant FMU is `id`'s TS model, as `identify --install`
/// writes it, and that the plant reads it.
fn is_the_shipped_model(id: &identify::Identified) {
    let fresh = fmu_plant::identified::bundle(&id.ts).unwrap();
    let shipped = std::fs::read_to_string(identify::installed_model_path()).unwrap();
    let (a, b): (serde_json::Value, serde_json::Value) = (
        serde_json::from_str(&fresh).unwrap(),
        serde_json::from_str(&shipped).unwrap(),
    );
    numbers_close(&a, &b, "model").unwrap_or_else(|e| {
        panic!(
            "the shipped model differs ({e}): run `cargo run --release -- identify --config {} --install`",
            identify::SHIPPED_CONFIG
        )
    });
    fmu_plant::identified::PlantModel::from_json(&shipped).unwrap();
}

/// The identification of the named configuration in examples/identify/.
fn identify_example(name: &str) -> identify::Identified {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/identify");
    identify::identify(&Config::load(&path.join(name)).unwrap()).unwrap()
}

/// Both models' full-amplitude climb, top rate and altitude after 2 s, within 5 % of the
/// physics plant's.
fn climbs_within_5_percent(id: &identify::Identified) {
    let climbs = identify::climbs(id).unwrap();
    let physics = climbs[0].1;
    for (model, climb) in &climbs[1..] {
        let top = climb.top_rate / physics.top_rate - 1.0;
        let two = climb.altitude_2s / physics.altitude_2s - 1.0;
        assert!(top.abs() < 0.05 && two.abs() < 0.05, "{model}: {top} {two}");
    }
}

/// The TS model as the plant FMU reads it from its file, checked to hover at the vehicle's
/// trim (the rest constraint survives the file).
fn read_as_the_plant_does(id: &identify::Identified) -> fmu_plant::identified::PlantModel {
    let text = fmu_plant::identified::bundle(&id.ts).unwrap();
    let model = fmu_plant::identified::PlantModel::from_json(&text).unwrap();
    let trim = model.hover_amplitude(0.0, 90.0).unwrap().unwrap();
    // measured 7.1e-15 at 640f6fa
    assert!((trim - identify::flight::hover()).abs() < 2.2e-14, "{trim}");
    model
}

#[test]
fn with_the_attitude_as_input_the_lateral_velocities_follow_in_closed_loop() {
    let mut c = Config::default();
    c.model.attitude_inputs = vec!["v_bx".into(), "v_by".into()];
    let id = identify::identify(&c).unwrap();
    // 92.6 % today for TS (0.4 % without the attitude), 89.9 % for ARX.
    let ts = validation_vaf(&id, "v_by", "ts", "closed-loop");
    assert!(ts >= 85.0, "closed-loop VAF of v_by is {ts} %");
    // The plant FMU reads such a model, and flies it.
    let model = read_as_the_plant_does(&id);
    assert_eq!(model.models[1].input_names.len(), 6);
}

#[test]
fn through_the_actuator_with_lift_and_damping_v_bz_climbs_like_the_vehicle() {
    let id = identify_example("climb.toml");
    // -1.0 % and -0.5 % today (the default: +39 % and +9.7 %).
    climbs_within_5_percent(&id);
    // 99.5 % free run, its own output in the damping (93.7 % in the default); 99.1 % closed loop.
    for mode in ["free-run", "closed-loop"] {
        let ts = validation_vaf(&id, "v_bz", "ts", mode);
        assert!(ts >= 98.0, "{mode}: VAF of v_bz is {ts} %");
    }
    // The plant FMU reads the lag and the inputs back, and flies the same climb.
    let model = fmu_plant::identified::PlantModel::from_json(
        &fmu_plant::identified::bundle(&id.ts).unwrap(),
    )
    .unwrap();
    assert_eq!(model.actuator_time_constant, 0.05);
    assert_eq!(
        identify::climb::model(&model).unwrap(),
        identify::climb::model(&id.ts).unwrap()
    );
}

#[test]
fn with_the_same_structure_on_the_rates_w_by_follows_closer_in_closed_loop() {
    let id = identify_example("structured.toml");
    // 69.5 % today (58.4 % in the default, 55.7 % with the lag alone), 90.3 % for v_by
    // (79.1 % ARX) and 99.5 % for v_bz.
    let cl = |output, model| validation_vaf(&id, output, model, "closed-loop");
    assert!(cl("w_by", "ts") >= 65.0, "w_by: {} %", cl("w_by", "ts"));
    assert!(cl("v_by", "ts") >= 85.0, "v_by: {} %", cl("v_by", "ts"));
    assert!(cl("v_by", "ts") > cl("v_by", "arx"));
    assert!(cl("v_bz", "ts") >= 98.0, "v_bz: {} %", cl("v_bz", "ts"));
}

#[test]
fn the_plant_fmu_flies_the_product_inputs_as_identify_scored_them() {
    let mut c = Config::default();
    let terms = |t: &[&str]| t.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let v_by = terms(&["cos_pitch*sin_roll", "w_bz*v_bx", "w_bx*v_bz"]);
    let v_bz = terms(&["abs_1*v_bz", "abs_2*v_bz", "abs_3*v_bz", "abs_4*v_bz"]);
    c.model.product_inputs = [("v_by".into(), v_by.clone()), ("v_bz".into(), v_bz.clone())].into();
    let id = identify::identify(&c).unwrap();
    // The gravity projection and the Coriolis terms: 92.3 % today (0.4 % without them).
    let ts = validation_vaf(&id, "v_by", "ts", "closed-loop");
    assert!(ts >= 85.0, "closed-loop VAF of v_by is {ts} %");
    let model = read_as_the_plant_does(&id);
    assert_eq!(model.models[1].input_names[4..], v_by);
    assert_eq!(model.models[2].input_names[4..], v_bz);
    // Read back, the plant flies the closed loop identify scored, sample for sample: it
    // evaluates the products from its own state as the training did from the recorded one.
    let signal = identify::flight::Signal::RandomSteps(&c.excitation, c.seed);
    let flown = identify::flight::fly_model(&model, signal, c.duration, c.step).unwrap();
    assert_eq!(flown.y, id.ts_closed_loop.y);
}

/// The shipped configuration, `products.toml`, identified once for both checks: what it
/// reaches, and that it is what the plant FMU carries.
#[test]
fn the_shipped_model_follows_every_output_in_closed_loop_on_the_physics_regressors() {
    let config = fwmav::dist::workspace_root().join(identify::SHIPPED_CONFIG);
    let id = identify::identify(&Config::load(&config).unwrap()).unwrap();
    is_the_shipped_model(&id);
    // Closed loop, TS / ARX today: v_bx 98.9 / 98.9, v_by 99.9 / 100.0, v_bz 100.0 / 100.0,
    // w_bx 99.7 / 99.7, w_by 99.0 / 99.1 % (structured.toml: -0.1, 90.3, 99.5, 32.3, 69.5 %
    // for TS), and w_bz, not followed at all before, 95.4 / 95.2 %.
    for model in ["ts", "arx"] {
        for output in ["v_bx", "v_by", "v_bz", "w_bx", "w_by"] {
            let cl = validation_vaf(&id, output, model, "closed-loop");
            assert!(cl >= 97.0, "{model} {output}: closed-loop VAF {cl} %");
        }
        let w_bz = validation_vaf(&id, "w_bz", model, "closed-loop");
        assert!(w_bz >= 90.0, "{model} w_bz: closed-loop VAF {w_bz} %");
        // 99.98 % today, its own output fed back into its products.
        let free = validation_vaf(&id, "v_bz", model, "free-run");
        assert!(free >= 99.5, "{model} v_bz: free-run VAF {free} %");
    }
    // -1.0 % and -0.2 % (TS), -0.8 % and -0.1 % (ARX) today.
    climbs_within_5_percent(&id);
}

#[test]
fn the_named_configurations_load() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/identify");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        Config::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        n += 1;
    }
    assert!(n > 0, "no configurations in {}", dir.display());
}

#[test]
fn impossible_settings_are_refused_with_the_key() {
    let mut c = Config::default();
    c.model.clusters = 1;
    assert!(c
        .validate()
        .unwrap_err()
        .to_string()
        .contains("model.clusters"));
    let mut c = Config::default();
    c.model.m = 1.0;
    assert!(c.validate().unwrap_err().to_string().contains("model.m"));
    let c = Config {
        duration: 1.0,
        ..Config::default()
    };
    assert!(c.validate().unwrap_err().to_string().contains("duration"));
    let mut c = Config::default();
    c.excitation.full_climb_hold = c.excitation.full_climb_period;
    assert!(c
        .validate()
        .unwrap_err()
        .to_string()
        .contains("full_climb_hold"));
    let mut c = Config::default();
    c.model.damping_inputs = vec!["v_bq".into()];
    let e = c.validate().unwrap_err().to_string();
    assert!(
        e.contains("model.damping_inputs") && e.contains("v_bq"),
        "{e}"
    );
    let mut c = Config::default();
    c.model.lift_inputs = vec!["altitude".into()];
    assert!(c
        .validate()
        .unwrap_err()
        .to_string()
        .contains("model.lift_inputs"));
    let mut c = Config::default();
    c.excitation.differential_binary = [f64::NAN, 1.0];
    assert!(c
        .validate()
        .unwrap_err()
        .to_string()
        .contains("excitation.differential_binary"));
    let mut c = Config::default();
    c.model.product_inputs = [("v_bx".to_string(), vec!["w_by*v_bz".into(); 2])].into();
    let e = c.validate().unwrap_err().to_string();
    assert!(
        e.contains("model.product_inputs.v_bx") && e.contains("listed twice"),
        "{e}"
    );
    let mut c = Config::default();
    c.model.actuator_time_constant = -0.05;
    assert!(c
        .validate()
        .unwrap_err()
        .to_string()
        .contains("model.actuator_time_constant"));
}

fn fwmav(args: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_fwmav"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn the_command_exits_non_zero_on_bad_config_files() {
    let dir = std::env::temp_dir().join(format!("fwmav-identify-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cases = [
        ("unknown.toml", "[model]\nclustrs = 3\n", "unknown field"),
        ("bad_m.toml", "[model]\nm = 0.5\n", "model.m"),
        ("syntax.toml", "[model\n", "config"),
        (
            "bad_product.toml",
            "[model.product_inputs]\nv_bx = [\"w_by*v_bz\", \"w_by*q\"]\n",
            "model.product_inputs.v_bx: \"w_by*q\": \"q\" is not a signal",
        ),
        (
            "product_key.toml",
            "[model.product_inputs]\nv_bq = [\"w_by*v_bz\"]\n",
            "model.product_inputs: \"v_bq\" is not an output",
        ),
    ];
    for (name, text, want) in cases {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let (ok, err) = fwmav(&[
            "identify",
            "--no-plots",
            "--out",
            dir.to_str().unwrap(),
            "--config",
            path.to_str().unwrap(),
        ]);
        assert!(!ok && err.contains(want), "{name}: {err}");
    }
    let (ok, err) = fwmav(&["identify", "--config", "/no/such/file.toml"]);
    assert!(!ok && err.contains("cannot read config"), "{err}");
}
