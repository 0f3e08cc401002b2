mod common;

use fuzzy::{
    Error, Metrics, NarxModel, NarxStructure, NormKind, Normaliser, SignalNames, TsFitOptions,
    FORMAT_NAME,
};
use nalgebra::DMatrix;

fn models() -> (NarxModel, NarxModel) {
    let n = 600;
    let u1 = common::excitation(n, 1.0, 1);
    let u2 = common::excitation(n, 1.0, 2);
    let u = DMatrix::from_fn(n, 2, |k, j| if j == 0 { u1[k] } else { u2[k] });
    let mut y = DMatrix::zeros(n, 2);
    for k in 0..n - 1 {
        y[(k + 1, 0)] = 0.7 * y[(k, 0)] + 0.3 * u[(k, 0)].sin() + 0.1 * u[(k, 1)];
        y[(k + 1, 1)] = 0.5 * y[(k, 1)] + 0.2 * u[(k, 1)] * u[(k, 0)];
    }
    let s = NarxStructure::uniform(2, 1, 2, 2);
    let names = SignalNames::new(["amp_1", "amp_2"], ["v_bz", "w_bx"]);
    let mut o = TsFitOptions::new(3);
    o.fcm.restarts = 2;
    let (mut ts, _) =
        NarxModel::fit_ts(&u, &y, s.clone(), names.clone(), NormKind::ZScore, &o, None).unwrap();
    let ev = ts.evaluate(&u, &y).unwrap();
    ts.metrics.insert("train_one_step".into(), ev.one_step);
    ts.metrics.insert("train_free_run".into(), ev.free_run);
    let arx = NarxModel::fit_arx(&u, &y, s, names, NormKind::MinMax, 1e-8, None).unwrap();
    (ts, arx)
}

#[test]
fn json_round_trip_is_exact() {
    let (ts, arx) = models();
    for m in [ts, arx] {
        let text = m.to_json().unwrap();
        let back = NarxModel::from_json(&text).unwrap();
        assert_eq!(back, m);
        assert_eq!(back.to_json().unwrap(), text);
    }
    let (ts, _) = models();
    let path = std::env::temp_dir().join(format!("fuzzy-model-{}.json", std::process::id()));
    ts.save(&path).unwrap();
    assert_eq!(NarxModel::load(&path).unwrap(), ts);
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn file_says_what_it_is() {
    let (ts, arx) = models();
    let v: serde_json::Value = serde_json::from_str(&ts.to_json().unwrap()).unwrap();
    assert_eq!(v["format"], FORMAT_NAME);
    assert_eq!(v["version"], 1);
    assert_eq!(v["kind"], "ts");
    assert_eq!(v["rules"].as_array().unwrap().len(), 3);
    assert_eq!(v["regressor_names"][0], "v_bz(t-1)");
    assert_eq!(v["training"]["clustering"]["clusters"], 3);
    assert_eq!(v["normalisation"]["inputs"]["kind"], "z_score");
    let a: serde_json::Value = serde_json::from_str(&arx.to_json().unwrap()).unwrap();
    assert_eq!(a["kind"], "arx");
    assert!(a["rules"].as_array().unwrap().is_empty());
    assert!(a["training"]["clustering"].is_null());
}

fn format_err(text: &str) -> String {
    match NarxModel::from_json(text) {
        Err(Error::Format(m)) => m,
        other => panic!("expected a format error, got {other:?}"),
    }
}

#[test]
fn malformed_foreign_unknown_and_inconsistent_files_are_refused() {
    let (ts, arx) = models();
    let good: serde_json::Value = serde_json::from_str(&ts.to_json().unwrap()).unwrap();
    let edit = |f: &dyn Fn(&mut serde_json::Value)| {
        let mut v = good.clone();
        f(&mut v);
        v.to_string()
    };

    assert!(format_err("{\"format\": ").contains("malformed JSON"));
    assert!(format_err("[1, 2]").contains("not a JSON object"));
    assert!(format_err("{\"version\": 1}").contains("no \"format\""));
    assert!(format_err(&edit(&|v| v["format"] = "other-model".into())).contains("other-model"));
    assert!(format_err(&edit(&|v| v["version"] = 2.into())).contains("unknown version 2"));
    assert!(format_err(&edit(&|v| v["version"] = "1".into())).contains("version"));
    assert!(format_err(&edit(&|v| {
        v.as_object_mut().unwrap().remove("consequents");
    }))
    .contains("consequents"));
    assert!(format_err(&edit(&|v| v["surprise"] = 1.into())).contains("surprise"));
    // Dimension mismatches.
    assert!(format_err(&edit(&|v| {
        v["rules"][1]["centres"].as_array_mut().unwrap().pop();
    }))
    .contains("rule 1"));
    assert!(format_err(&edit(&|v| {
        v["consequents"][0].as_array_mut().unwrap().pop();
    }))
    .contains("consequents"));
    assert!(format_err(&edit(&|v| {
        v["output_names"].as_array_mut().unwrap().pop();
    }))
    .contains("names"));
    assert!(format_err(&edit(&|v| {
        v["normalisation"]["outputs"]["scale"][0] = 0.0.into();
    }))
    .contains("scales"));
    assert!(format_err(&edit(&|v| {
        v["structure"]["input_lags"][0] = 3.into();
    }))
    .contains("regressor_names"));
    assert!(format_err(&edit(&|v| {
        v["rules"][0]["sigmas"][0] = (-1.0).into();
    }))
    .contains("sigma"));
    assert!(format_err(&edit(&|v| {
        v["metrics"]["train_one_step"]["vaf"]
            .as_array_mut()
            .unwrap()
            .pop();
    }))
    .contains("metrics"));
    assert!(format_err(&edit(&|v| v["kind"] = "arx".into())).contains("no rules"));
    let a: serde_json::Value = serde_json::from_str(&arx.to_json().unwrap()).unwrap();
    let mut a2 = a.clone();
    a2["kind"] = "ts".into();
    assert!(format_err(&a2.to_string()).contains("at least one rule"));
    assert!(matches!(
        NarxModel::load("/nonexistent/model.json"),
        Err(Error::Io(_))
    ));
}

#[test]
fn normaliser_round_trip_and_constant_columns() {
    let x = DMatrix::from_row_slice(3, 2, &[1.0, 5.0, 2.0, 5.0, 4.0, 5.0]);
    for kind in [NormKind::ZScore, NormKind::MinMax, NormKind::Identity] {
        let n = Normaliser::fit(kind, &x).unwrap();
        let z = n.apply(&x).unwrap();
        // measured exactly 0 at 640f6fa
        assert!((n.invert(&z).unwrap() - &x).abs().max() == 0.0);
        assert_eq!(n.scale[1], 1.0, "constant column keeps scale 1");
    }
    let n = Normaliser::fit(NormKind::MinMax, &x).unwrap();
    let z = n.apply(&x).unwrap();
    assert_eq!((z[(0, 0)], z[(2, 0)]), (0.0, 1.0));
    let m = Metrics::compute(&x, &x, 0).unwrap();
    assert_eq!(m.vaf[0], Some(100.0));
    assert_eq!(m.vaf[1], None, "undefined for a constant signal");
}
