//! The identified plant (`model = 1`) reads the model file it is given in `model_file`, and
//! flies that model, not the one shipped in resources/.

use fmi2_export::Status;
use fmi2_testing as testing;
use fmu_plant::identified::{INPUTS, OUTPUTS};
use fmu_plant::PlantFmu;
use std::path::{Path, PathBuf};

/// An ARX model of one output with every regressor at lag 1 and identity normalisation:
/// `y = a y(t-1) + b . amp + c`, in physical units.
fn arx(output: &str, a: f64, b: [f64; 4], c: f64) -> serde_json::Value {
    let mut regressors = vec![format!("{output}(t-1)")];
    regressors.extend(INPUTS.iter().map(|i| format!("{i}(t-1)")));
    serde_json::json!({
        "format": "fwmav-fuzzy-model",
        "version": 1,
        "kind": "arx",
        "input_names": INPUTS,
        "output_names": [output],
        "structure": {"output_lags": [1], "input_lags": [1, 1, 1, 1], "input_delay": 1},
        "regressor_names": regressors,
        "normalisation": {
            "inputs": {"kind": "z_score", "offset": [0.0, 0.0, 0.0, 0.0], "scale": [1.0, 1.0, 1.0, 1.0]},
            "outputs": {"kind": "z_score", "offset": [0.0], "scale": [1.0]}
        },
        "rules": [],
        "consequents": [[[a, b[0], b[1], b[2], b[3], c]]],
        "training": null,
        "metrics": {}
    })
}

/// A plant file in which only the vertical body velocity moves: v_bz = 12 - 0.05 (sum of the
/// four amplitudes), so it hovers at 60 deg and climbs at exactly 2 m/s at 70 deg (v_bz is
/// positive down).
fn climbing_model(dir: &Path) -> PathBuf {
    let models: Vec<serde_json::Value> = OUTPUTS
        .iter()
        .map(|&o| match o {
            "v_bz" => arx(o, 0.0, [-0.05; 4], 12.0),
            _ => arx(o, 0.0, [0.0; 4], 0.0),
        })
        .collect();
    let doc = serde_json::json!({
        "format": fmu_plant::identified::FORMAT,
        "version": fmu_plant::identified::VERSION,
        "sample_time": 0.01,
        "inputs": INPUTS,
        "outputs": OUTPUTS,
        "models": models,
    });
    let path = dir.join("climbing_model.json");
    std::fs::write(&path, doc.to_string()).unwrap();
    path
}

fn vr(name: &str) -> u32 {
    testing::vr::<PlantFmu>(name)
}

/// Altitude, x, y, roll, pitch and yaw after `steps` of 0.01 s at `amp` on all four wings,
/// from rest at 60 deg, on the identified plant read from `model_file` ("" = the shipped one).
fn fly(model_file: &str, amp: f64, steps: usize) -> [f64; 6] {
    let resources = Path::new(env!("CARGO_MANIFEST_DIR")).join("resources");
    let (mut inst, _) = testing::instance::<PlantFmu>(Some(resources));
    assert_eq!(inst.set_integer(&[vr("model")], &[1]), Status::Ok);
    assert_eq!(
        inst.set_string(&[vr("model_file")], &[model_file]),
        Status::Ok
    );
    assert_eq!(inst.set_real(&[vr("amplitude_0")], &[60.0]), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    let wings: Vec<u32> = (1..=4).map(|i| vr(&format!("amp_{i}"))).collect();
    for k in 0..steps {
        assert_eq!(inst.set_real(&wings, &[amp; 4]), Status::Ok);
        assert_eq!(inst.do_step(k as f64 * 0.01, 0.01), Status::Ok);
    }
    let names = ["altitude", "x", "y", "roll", "pitch", "yaw"];
    let mut out = [0.0; 6];
    for (x, name) in out.iter_mut().zip(names) {
        assert_eq!(
            inst.get_real(&[vr(name)], std::slice::from_mut(x)),
            Status::Ok
        );
    }
    out
}

#[test]
fn a_custom_model_file_is_the_model_flown() {
    let dir = std::env::temp_dir().join(format!("fmu-plant-identified-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let custom = climbing_model(&dir);
    let custom = custom.to_str().unwrap();
    // At its trim it holds still; at 70 deg it climbs 2 m/s from the first step: 4 m in 2 s,
    // to rounding, with every other output at exactly 0.
    let [z, rest @ ..] = fly(custom, 60.0, 200);
    assert_eq!((z, rest), (0.0, [0.0; 5]));
    let [z, rest @ ..] = fly(custom, 70.0, 200);
    assert!((z - 4.0).abs() < 1e-12, "climbed {z} m");
    assert_eq!(rest, [0.0; 5]);
    // The shipped model, fitted to the physics, climbs otherwise (measured 2.07 m).
    let [shipped, ..] = fly("", 70.0, 200);
    assert!(
        (shipped - z).abs() > 0.1,
        "shipped {shipped} m, custom {z} m"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Found by scripts/fuzz (plant_calls, a timeout): one step of 5.65e14 s on the identified
/// plant ran its 0.01 s sample 5.65e16 times. The physics plant refuses a step that needs
/// more than 1e7 sub-steps; the identified one refuses it too, at once, by name.
#[test]
fn a_step_of_more_samples_than_the_physics_allows_is_refused_at_once() {
    let resources = Path::new(env!("CARGO_MANIFEST_DIR")).join("resources");
    let (mut inst, _) = testing::instance::<PlantFmu>(Some(resources));
    assert_eq!(inst.set_integer(&[vr("model")], &[1]), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    let started = std::time::Instant::now();
    assert_eq!(inst.do_step(0.0, 5.650_115_378_467_201e14), Status::Error);
    assert!(
        started.elapsed().as_secs_f64() < 1.0,
        "refused only after {:?}",
        started.elapsed()
    );
}
