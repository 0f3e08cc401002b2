mod common;

use fuzzy::{
    rmse, vaf, LsMethod, NarxModel, NarxSimulator, NarxStructure, NormKind, SignalNames,
    SteadyState, TsFitOptions,
};
use nalgebra::DMatrix;

/// y(k+1) = 0.8 y(k) + 0.6 tanh(u(k)) + 0.1 u(k)^2 (first-order, nonlinear in u).
fn nonlinear_system(u: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; u.len()];
    for k in 0..u.len() - 1 {
        y[k + 1] = 0.8 * y[k] + 0.6 * u[k].tanh() + 0.1 * u[k] * u[k];
    }
    y
}

fn col(v: &[f64]) -> DMatrix<f64> {
    DMatrix::from_column_slice(v.len(), 1, v)
}

#[test]
fn structure_regressors_and_names() {
    let s = NarxStructure::new(vec![2], vec![1, 2], 1).unwrap();
    assert_eq!(s.first_predicted(), 2);
    assert_eq!(s.n_regressors(), 5);
    let names = s.regressor_names(&["a".into(), "b".into()], &["y".into()]);
    assert_eq!(names, ["y(t-1)", "y(t-2)", "a(t-1)", "b(t-1)", "b(t-2)"]);
    let u = DMatrix::from_fn(6, 2, |k, j| (10 * j + k) as f64);
    let y = DMatrix::from_fn(6, 1, |k, _| 100.0 + k as f64);
    let (x, t) = s.regressors(&u, &y).unwrap();
    assert_eq!(x.nrows(), 4);
    // Row for t = 2: y(1), y(0), a(1), b(1), b(0).
    assert_eq!(
        x.row(0).iter().copied().collect::<Vec<_>>(),
        [101.0, 100.0, 1.0, 11.0, 10.0]
    );
    assert_eq!(t[(0, 0)], 102.0);
    let st = NarxStructure::static_map(1, 2);
    assert_eq!(st.first_predicted(), 0);
    assert!(NarxStructure::new(vec![0], vec![0], 1).is_err());
}

#[test]
fn arx_fits_a_linear_system_exactly() {
    let n = 800;
    let u = common::excitation(n, 1.0, 1);
    let mut y = vec![0.0; n];
    for k in 1..n - 1 {
        y[k + 1] = 0.9 * y[k] - 0.2 * y[k - 1] + 0.5 * u[k] - 0.3 * u[k - 1] + 0.1;
    }
    let (um, ym) = (col(&u), col(&y));
    let s = NarxStructure::uniform(1, 2, 1, 2);
    let m = NarxModel::fit_arx(
        &um,
        &ym,
        s,
        SignalNames::numbered(1, 1),
        NormKind::ZScore,
        0.0,
        None,
    )
    .unwrap();
    let ev = m.evaluate(&um, &ym).unwrap();
    // measured 1.3e-16 (one step), 2.7e-16 (free run) and a VAF of exactly 100 at 640f6fa
    assert!(ev.one_step.rmse[0].unwrap() < 4e-16, "{:?}", ev.one_step);
    assert!(ev.free_run.rmse[0].unwrap() < 8e-16, "{:?}", ev.free_run);
    assert_eq!(ev.free_run.vaf[0].unwrap(), 100.0);
}

#[test]
fn narx_free_run_of_a_nonlinear_system_has_high_vaf() {
    let (n, nv) = (3000, 1500);
    let u_tr = common::excitation(n, 2.0, 2);
    let u_va = common::excitation(nv, 2.0, 3);
    let (y_tr, y_va) = (nonlinear_system(&u_tr), nonlinear_system(&u_va));
    let s = NarxStructure::uniform(1, 1, 1, 1);
    let mut o = TsFitOptions::new(4);
    o.fcm.restarts = 3;
    o.fcm.seed = 5;
    o.ls.method = LsMethod::Global;
    o.ls.ridge = 1e-6;
    let names = SignalNames::new(["u"], ["y"]);
    let (ts, fcm) = NarxModel::fit_ts(
        &col(&u_tr),
        &col(&y_tr),
        s.clone(),
        names.clone(),
        NormKind::ZScore,
        &o,
        None,
    )
    .unwrap();
    assert_eq!(fcm.collapse.status, fuzzy::Collapse::None);
    let arx = NarxModel::fit_arx(
        &col(&u_tr),
        &col(&y_tr),
        s,
        names,
        NormKind::ZScore,
        0.0,
        None,
    )
    .unwrap();
    let ev = ts.evaluate(&col(&u_va), &col(&y_va)).unwrap();
    let ev_arx = arx.evaluate(&col(&u_va), &col(&y_va)).unwrap();
    let v_ts = ev.free_run.vaf[0].unwrap();
    let v_arx = ev_arx.free_run.vaf[0].unwrap();
    // measured 99.84 % (ARX 97.29 %) at 640f6fa; 3x the shortfall from 100 is allowed
    assert!(v_ts > 99.5, "TS free-run VAF {v_ts}");
    assert!(v_ts > v_arx, "TS {v_ts} should beat ARX {v_arx}");
    assert!(ev.one_step.vaf[0].unwrap() > v_ts - 1e-9);

    // The step simulator reproduces the batch free run.
    let mut sim = NarxSimulator::new(ts.clone(), &[y_va[0]], &[u_va[0]]).unwrap();
    let batch = ts.simulate(&col(&u_va), &col(&y_va)).unwrap();
    for (k, &uk) in u_va.iter().enumerate().take(nv - 1) {
        let y = sim.step(&[uk])[0];
        // measured exactly 0 at 640f6fa
        assert!((y - batch.y[(k + 1, 0)]).abs() == 0.0, "k {k}");
    }
}

#[test]
fn a_model_fitted_at_a_steady_state_rests_there() {
    let n = 3000;
    let u = common::excitation(n, 2.0, 2);
    let y = nonlinear_system(&u);
    let s = NarxStructure::uniform(1, 2, 1, 2);
    let mut o = TsFitOptions::new(3);
    o.fcm.restarts = 2;
    // The system's equilibrium at u = 0.5: y = (0.6 tanh 0.5 + 0.1 0.25) / 0.2.
    let held = 0.5f64;
    let steady = SteadyState {
        u: vec![held],
        y: vec![(0.6 * held.tanh() + 0.1 * held * held) / 0.2],
    };
    let names = SignalNames::new(["u"], ["y"]);
    let (ts, _) = NarxModel::fit_ts(
        &col(&u),
        &col(&y),
        s.clone(),
        names.clone(),
        NormKind::ZScore,
        &o,
        Some(&steady),
    )
    .unwrap();
    let arx = NarxModel::fit_arx(
        &col(&u),
        &col(&y),
        s,
        names,
        NormKind::ZScore,
        0.0,
        Some(&steady),
    )
    .unwrap();
    for model in [ts, arx] {
        let mut sim = NarxSimulator::new(model.clone(), &steady.y, &steady.u).unwrap();
        for _ in 0..500 {
            sim.step(&steady.u);
        }
        let rest = sim.output()[0];
        assert!(
            (rest - steady.y[0]).abs() < 1e-9,
            "{:?}: {rest}",
            model.kind()
        );
        let info = model.training.as_ref().unwrap();
        assert_eq!(info.steady_state.as_ref(), Some(&steady));
        let back = NarxModel::from_json(&model.to_json().unwrap()).unwrap();
        assert_eq!(back.training, model.training);
    }
    // A static map (no output lags, delay 0): the steady state is a point of y = f(u).
    let squares: Vec<f64> = u.iter().map(|v| v * v).collect();
    let on_map = SteadyState {
        u: vec![0.5],
        y: vec![0.3],
    };
    let (map, _) = NarxModel::fit_ts(
        &col(&u),
        &col(&squares),
        NarxStructure::static_map(1, 1),
        SignalNames::numbered(1, 1),
        NormKind::MinMax,
        &o,
        Some(&on_map),
    )
    .unwrap();
    let p = map.predict_one_step(&col(&[0.5]), &col(&[0.0])).unwrap();
    // measured 2.8e-16 at 640f6fa
    assert!((p.y[(0, 0)] - 0.3).abs() < 8e-16, "{}", p.y[(0, 0)]);
    let wrong = SteadyState {
        u: vec![0.5, 0.5],
        y: vec![0.0],
    };
    let err = NarxModel::fit_arx(
        &col(&u),
        &col(&y),
        NarxStructure::uniform(1, 1, 1, 1),
        SignalNames::numbered(1, 1),
        NormKind::ZScore,
        0.0,
        Some(&wrong),
    );
    assert!(err.unwrap_err().to_string().contains("steady state"));
}

#[test]
fn static_map_structure_fits_without_dynamics() {
    let n = 500;
    let u = common::excitation(n, 2.0, 4);
    let y: Vec<f64> = u.iter().map(|v| v * v).collect();
    let s = NarxStructure::static_map(1, 1);
    let mut o = TsFitOptions::new(3);
    o.ls.method = LsMethod::Global;
    let (m, _) = NarxModel::fit_ts(
        &col(&u),
        &col(&y),
        s,
        SignalNames::numbered(1, 1),
        NormKind::MinMax,
        &o,
        None,
    )
    .unwrap();
    let p = m.predict_one_step(&col(&u), &col(&y)).unwrap();
    assert_eq!(p.start, 0);
    let yh: Vec<f64> = p.y.column(0).iter().copied().collect();
    // measured VAF 99.23 % (3x the shortfall allowed) and RMSE 0.047 at 640f6fa
    assert!(vaf(&y, &yh).unwrap() > 97.7);
    assert!(rmse(&y, &yh).unwrap() < 0.15);
}

#[test]
fn metrics_definitions() {
    let y = [1.0, 2.0, 3.0, 4.0];
    assert_eq!(vaf(&y, &y).unwrap(), 100.0);
    // A constant offset keeps VAF at 100 % but not RMSE.
    let off: Vec<f64> = y.iter().map(|v| v + 1.0).collect();
    // measured exactly 0 at 640f6fa
    assert!((vaf(&y, &off).unwrap() - 100.0).abs() == 0.0);
    // measured exactly 0 at 640f6fa
    assert!((rmse(&y, &off).unwrap() - 1.0).abs() == 0.0);
    let std = (1.25f64).sqrt();
    // measured exactly 0 at 640f6fa
    assert!((fuzzy::nrmse(&y, &off).unwrap() - 1.0 / std).abs() == 0.0);
    assert!(rmse(&y, &y[..2]).is_err());
}

#[test]
fn bad_series_are_refused() {
    let s = NarxStructure::uniform(1, 3, 1, 1);
    let u = DMatrix::zeros(3, 1);
    let y = DMatrix::zeros(3, 1);
    let e = NarxModel::fit_arx(
        &u,
        &y,
        s.clone(),
        SignalNames::numbered(1, 1),
        NormKind::ZScore,
        0.0,
        None,
    );
    assert!(e.is_err());
    let u = DMatrix::zeros(10, 2);
    let y = DMatrix::zeros(10, 1);
    assert!(NarxModel::fit_arx(
        &u,
        &y,
        s,
        SignalNames::numbered(2, 1),
        NormKind::ZScore,
        0.0,
        None,
    )
    .is_err());
}
