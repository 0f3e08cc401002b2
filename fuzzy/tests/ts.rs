mod common;

use fuzzy::{
    estimate_consequents, fit_affine, fit_ts, mfs_from_fcm_1d, weighted_affine_ls, Antecedent,
    ExactPoint, FcmOptions, GaussianMf, LsMethod, LsOptions, TsFitOptions, TsModel, WidthMethod,
    WidthOptions,
};
use nalgebra::DMatrix;

#[test]
fn ts_inference_matches_hand_computation() {
    // Rule 1: x near 0 -> y = 1 + 2x; rule 2: x near 2 -> y = 3 - x; both sigma 1.
    let ant = Antecedent::new(vec![vec![0.0], vec![2.0]], vec![vec![1.0], vec![1.0]]).unwrap();
    let ts = TsModel::new(ant, vec![vec![vec![2.0, 1.0], vec![-1.0, 3.0]]]).unwrap();
    // x = 1: equal strengths exp(-1/2): y = (3 + 2) / 2.
    // measured exactly 0 at 640f6fa
    assert!((ts.eval(&[1.0]).unwrap()[0] - 2.5).abs() == 0.0);
    // x = 0.5: w1 = exp(-0.125), w2 = exp(-1.125), local outputs 2 and 2.5.
    let (w1, w2) = ((-0.125f64).exp(), (-1.125f64).exp());
    let want = (w1 * 2.0 + w2 * 2.5) / (w1 + w2);
    // measured exactly 0 at 640f6fa
    assert!((ts.eval(&[0.5]).unwrap()[0] - want).abs() == 0.0);

    // Two inputs, product AND, two outputs.
    let ant = Antecedent::new(
        vec![vec![0.0, 0.0], vec![1.0, 2.0]],
        vec![vec![1.0, 2.0], vec![0.5, 1.0]],
    )
    .unwrap();
    let cons = vec![
        vec![vec![1.0, 0.0, 0.0], vec![0.0, 1.0, 1.0]],
        vec![vec![0.0, 0.0, 5.0], vec![0.0, 0.0, -5.0]],
    ];
    let ts = TsModel::new(ant, cons).unwrap();
    let x = [0.5, 1.0];
    let w1 = (-0.5 * (0.5f64 / 1.0).powi(2)).exp() * (-0.5 * (1.0f64 / 2.0).powi(2)).exp();
    let w2 = (-0.5 * (0.5f64 / 0.5).powi(2)).exp() * (-0.5 * (1.0f64 / 1.0).powi(2)).exp();
    let (b1, b2) = (w1 / (w1 + w2), w2 / (w1 + w2));
    let y = ts.eval(&x).unwrap();
    // measured 1.1e-16 at 640f6fa
    assert!((y[0] - (b1 * 0.5 + b2 * (1.0 + 1.0))).abs() < 3.4e-16);
    // measured 2.2e-16 at 640f6fa
    assert!((y[1] - (b1 * 5.0 - b2 * 5.0)).abs() < 6.7e-16);
    let mut raw = [0.0; 2];
    ts.antecedent.strengths(&x, &mut raw);
    assert!((raw[0] - w1).abs() < 1e-15 && (raw[1] - w2).abs() < 1e-15);
    // Far from every rule the normalised strengths stay defined (nearest rule wins).
    let far = ts.eval(&[1e3, 1e3]).unwrap();
    assert!(far.iter().all(|v| v.is_finite()));
    assert!(ts.eval(&[1.0]).is_err());
}

/// y = 2x + 1 on [-3, -1], y = -x + 4 on [1, 3].
fn piecewise() -> (DMatrix<f64>, DMatrix<f64>) {
    let xs: Vec<f64> = (0..200)
        .map(|k| {
            let t = k as f64 / 99.0;
            if k < 100 {
                -3.0 + 2.0 * t
            } else {
                1.0 + 2.0 * (t - 100.0 / 99.0)
            }
        })
        .collect();
    let ys: Vec<f64> = xs
        .iter()
        .map(|&x| if x < 0.0 { 2.0 * x + 1.0 } else { -x + 4.0 })
        .collect();
    (
        DMatrix::from_column_slice(200, 1, &xs),
        DMatrix::from_column_slice(200, 1, &ys),
    )
}

#[test]
fn local_weighted_ls_recovers_local_linear_models() {
    let (x, y) = piecewise();
    let ant = Antecedent::new(vec![vec![-2.0], vec![2.0]], vec![vec![0.4], vec![0.4]]).unwrap();
    let ts = estimate_consequents(&ant, &x, &y, &LsOptions::default(), None).unwrap();
    let (a, b) = (ts.consequent(0, 0), ts.consequent(0, 1));
    // measured 2.9e-13, 6.2e-13 (rule a) and 1.9e-11, 4.0e-11 (rule b) at 640f6fa
    assert!(
        (a[0] - 2.0).abs() < 2e-12 && (a[1] - 1.0).abs() < 2e-12,
        "{a:?}"
    );
    assert!(
        (b[0] + 1.0).abs() < 1.2e-10 && (b[1] - 4.0).abs() < 1.2e-10,
        "{b:?}"
    );

    // Crisp weights: exact.
    let w: Vec<f64> = (0..200).map(|k| if k < 100 { 1.0 } else { 0.0 }).collect();
    let th = weighted_affine_ls(&x, &w, &y, 0.0).unwrap();
    assert!((th[(0, 0)] - 2.0).abs() < 1e-12 && (th[(1, 0)] - 1.0).abs() < 1e-12);
}

#[test]
fn global_ls_reproduces_a_ts_model_exactly() {
    let ant = Antecedent::new(
        vec![vec![-1.0, 0.0], vec![1.0, 0.5], vec![0.0, -1.0]],
        vec![vec![0.8, 1.0], vec![0.6, 0.9], vec![1.0, 0.7]],
    )
    .unwrap();
    let truth = TsModel::new(
        ant.clone(),
        vec![vec![
            vec![1.0, -2.0, 0.5],
            vec![-0.5, 0.3, 2.0],
            vec![0.0, 1.5, -1.0],
        ]],
    )
    .unwrap();
    let mut rng = fuzzy::SplitMix64::new(3);
    let x = DMatrix::from_fn(400, 2, |_, _| 4.0 * rng.open01() - 2.0);
    let y = truth.predict(&x).unwrap();
    let opts = LsOptions {
        method: LsMethod::Global,
        ridge: 0.0,
    };
    let fit = estimate_consequents(&ant, &x, &y, &opts, None).unwrap();
    for i in 0..3 {
        for (a, b) in fit.consequent(0, i).iter().zip(truth.consequent(0, i)) {
            // measured at most 1.8e-15 at 640f6fa
            assert!((a - b).abs() < 5e-15, "rule {i}: {a} vs {b}");
        }
    }
    // Ridge shrinks the slopes.
    let ridged = estimate_consequents(
        &ant,
        &x,
        &y,
        &LsOptions {
            method: LsMethod::Global,
            ridge: 1e3,
        },
        None,
    )
    .unwrap();
    let norm = |m: &TsModel| -> f64 {
        (0..3)
            .map(|i| m.consequent(0, i)[..2].iter().map(|v| v * v).sum::<f64>())
            .sum()
    };
    assert!(norm(&ridged) < norm(&fit));
}

/// What each method minimises: local, sum_i sum_k wbar_ik (y_k - [x_k 1] theta_i)^2;
/// global, sum_k (y_k - y_hat_k)^2.
fn ls_objective(m: &TsModel, x: &DMatrix<f64>, y: &DMatrix<f64>, method: LsMethod) -> f64 {
    match method {
        LsMethod::Global => (m.predict(x).unwrap() - y).norm_squared(),
        LsMethod::Local => {
            let w = m.antecedent.normalised_strengths_matrix(x).unwrap();
            (0..x.nrows())
                .map(|k| {
                    (0..m.n_rules())
                        .map(|i| {
                            let c = m.consequent(0, i);
                            let r = y[(k, 0)] - c[0] * x[(k, 0)] - c[1];
                            w[(k, i)] * r * r
                        })
                        .sum::<f64>()
                })
                .sum()
        }
    }
}

#[test]
fn an_exact_point_is_reproduced_at_the_least_cost() {
    let (x, y) = piecewise();
    let ant = Antecedent::new(vec![vec![-2.0], vec![2.0]], vec![vec![0.9], vec![0.9]]).unwrap();
    for method in [LsMethod::Local, LsMethod::Global] {
        let opts = LsOptions { method, ridge: 0.0 };
        let free = estimate_consequents(&ant, &x, &y, &opts, None).unwrap();
        let at = 0.3;
        let point = ExactPoint {
            x: vec![at],
            y: vec![free.eval(&[at]).unwrap()[0] + 0.5],
        };
        let fit = estimate_consequents(&ant, &x, &y, &opts, Some(&point)).unwrap();
        let got = fit.eval(&[at]).unwrap()[0];
        // measured at most 4.4e-16 at 640f6fa
        assert!((got - point.y[0]).abs() < 1.5e-15, "{method:?}: {got}");
        // Shifting every bias by the miss also passes through the point (the strengths sum
        // to 1), but the constrained solution moves what the data pins down least.
        let mut shifted = free.clone();
        for i in 0..2 {
            shifted.consequents_mut()[i * 2 + 1] += 0.5;
        }
        // measured exactly 0 for both methods at 640f6fa
        assert_eq!(shifted.eval(&[at]).unwrap()[0], point.y[0]);
        let cost = |m: &TsModel| ls_objective(m, &x, &y, method);
        assert!(
            cost(&free) < cost(&fit) && cost(&fit) < cost(&shifted),
            "{method:?}: free {} constrained {} shifted {}",
            cost(&free),
            cost(&fit),
            cost(&shifted)
        );
    }
    let outside = ExactPoint {
        x: vec![0.0, 0.0],
        y: vec![0.0],
    };
    let err = estimate_consequents(&ant, &x, &y, &LsOptions::default(), Some(&outside));
    assert!(err.unwrap_err().to_string().contains("exact point"));
}

#[test]
fn a_point_already_on_the_data_leaves_the_fit_unchanged() {
    let mut rng = fuzzy::SplitMix64::new(5);
    let x = DMatrix::from_fn(60, 2, |_, _| rng.open01());
    let line = |a: f64, b: f64| 1.5 * a - 0.5 * b + 2.0;
    let y = DMatrix::from_fn(60, 1, |k, _| line(x[(k, 0)], x[(k, 1)]));
    let point = ExactPoint {
        x: vec![0.2, 0.7],
        y: vec![line(0.2, 0.7)],
    };
    let free = fit_affine(&x, &y, 0.0, None).unwrap();
    let through = fit_affine(&x, &y, 0.0, Some(&point)).unwrap();
    for (a, b) in free.coefficients(0).iter().zip(through.coefficients(0)) {
        // measured 3.6e-15 at 640f6fa
        assert!((a - b).abs() < 1.1e-14, "{a} vs {b}");
    }
    // Off the data's line: the fit passes through the point instead.
    let off = ExactPoint {
        x: vec![0.2, 0.7],
        y: vec![line(0.2, 0.7) + 1.0],
    };
    let moved = fit_affine(&x, &y, 0.0, Some(&off)).unwrap();
    let p = DMatrix::from_row_slice(1, 2, &off.x);
    // measured exactly 0 at 640f6fa
    assert!((moved.predict(&p).unwrap()[(0, 0)] - off.y[0]).abs() == 0.0);
}

/// The constrained fit by its Karush-Kuhn-Tucker system, solved directly: minimise
/// sum_b |A_b theta_b - y|^2 + ridge |slopes|^2 over the blocks (one per rule for local LS,
/// one for global) subject to sum g^T theta = y_point, for each output column.
fn kkt_solution(
    ant: &Antecedent,
    x: &DMatrix<f64>,
    y: &DMatrix<f64>,
    opts: &LsOptions,
    point: &ExactPoint,
) -> Vec<f64> {
    let (n, d) = x.shape();
    let (c, q) = (ant.n_rules(), d + 1);
    let wbar = ant.normalised_strengths_matrix(x).unwrap();
    let mut at_point = vec![0.0; c];
    ant.normalised_strengths(&point.x, &mut at_point);
    let row = |k: usize, j: usize| if j < d { x[(k, j)] } else { 1.0 };
    let m = c * q;
    // Parameter index i * q + j is rule i's coefficient j.
    let mut h = DMatrix::<f64>::zeros(m + 1, m + 1);
    let mut rhs = DMatrix::<f64>::zeros(m + 1, y.ncols());
    for k in 0..n {
        for a in 0..m {
            let (ia, ja) = (a / q, a % q);
            let fa = match opts.method {
                LsMethod::Local => wbar[(k, ia)].sqrt() * row(k, ja),
                LsMethod::Global => wbar[(k, ia)] * row(k, ja),
            };
            for b in 0..m {
                let (ib, jb) = (b / q, b % q);
                let fb = match opts.method {
                    LsMethod::Local if ib != ia => 0.0,
                    LsMethod::Local => wbar[(k, ib)].sqrt() * row(k, jb),
                    LsMethod::Global => wbar[(k, ib)] * row(k, jb),
                };
                h[(a, b)] += fa * fb;
            }
            let ya = match opts.method {
                LsMethod::Local => wbar[(k, ia)].sqrt(),
                LsMethod::Global => 1.0,
            };
            for o in 0..y.ncols() {
                rhs[(a, o)] += fa * ya * y[(k, o)];
            }
        }
    }
    for a in 0..m {
        if a % q != d {
            h[(a, a)] += opts.ridge;
        }
        let g = at_point[a / q] * if a % q < d { point.x[a % q] } else { 1.0 };
        h[(a, m)] = g;
        h[(m, a)] = g;
    }
    for (o, &v) in point.y.iter().enumerate() {
        rhs[(m, o)] = v;
    }
    let sol = h.lu().solve(&rhs).unwrap();
    (0..y.ncols())
        .flat_map(|o| (0..m).map(move |a| (o, a)))
        .map(|(o, a)| sol[(a, o)])
        .collect()
}

#[test]
fn the_constrained_fit_is_the_kkt_solution_with_ridge_and_two_outputs() {
    let mut rng = fuzzy::SplitMix64::new(11);
    let x = DMatrix::from_fn(300, 2, |_, _| 4.0 * rng.open01() - 2.0);
    let y = DMatrix::from_fn(300, 2, |k, o| {
        let (a, b) = (x[(k, 0)], x[(k, 1)]);
        if o == 0 {
            (a * b).sin() + 0.3 * a
        } else {
            a * a - b
        }
    });
    let ant = Antecedent::new(
        vec![vec![-1.0, 0.0], vec![1.0, 0.5], vec![0.0, -1.0]],
        vec![vec![0.8, 1.0], vec![0.6, 0.9], vec![1.0, 0.7]],
    )
    .unwrap();
    let point = ExactPoint {
        x: vec![0.4, -0.3],
        y: vec![1.5, -2.0],
    };
    for method in [LsMethod::Local, LsMethod::Global] {
        let opts = LsOptions { method, ridge: 0.5 };
        let fit = estimate_consequents(&ant, &x, &y, &opts, Some(&point)).unwrap();
        let got: Vec<f64> = (0..2)
            .flat_map(|o| (0..3).map(move |i| (o, i)))
            .flat_map(|(o, i)| fit.consequent(o, i).to_vec())
            .collect();
        let want = kkt_solution(&ant, &x, &y, &opts, &point);
        for (k, (a, b)) in got.iter().zip(&want).enumerate() {
            assert!(
                (a - b).abs() < 1e-8 * b.abs().max(1.0),
                "{method:?} [{k}]: {a} vs {b}"
            );
        }
        let at = fit.eval(&point.x).unwrap();
        assert!(
            (at[0] - 1.5).abs() < 1e-9 && (at[1] + 2.0).abs() < 1e-9,
            "{at:?}"
        );
    }
}

#[test]
fn a_point_on_undetermined_parameters_is_met_at_no_cost() {
    // The second regressor is 0 in every sample, so its slope is free: the fit meets a point
    // with a non-zero second regressor by that slope alone and keeps its cost.
    let x = DMatrix::from_fn(40, 2, |k, j| if j == 0 { k as f64 / 10.0 } else { 0.0 });
    let y = DMatrix::from_fn(40, 1, |k, _| 0.5 * x[(k, 0)] + 1.0 + 0.01 * (k % 3) as f64);
    let point = ExactPoint {
        x: vec![1.0, 2.0],
        y: vec![5.0],
    };
    let free = fit_affine(&x, &y, 0.0, None).unwrap();
    let fit = fit_affine(&x, &y, 0.0, Some(&point)).unwrap();
    let p = DMatrix::from_row_slice(1, 2, &point.x);
    // measured exactly 0 at 640f6fa
    assert!((fit.predict(&p).unwrap()[(0, 0)] - 5.0).abs() == 0.0);
    let sse = |m: &fuzzy::AffineModel| (m.predict(&x).unwrap() - &y).norm_squared();
    assert!(
        (sse(&fit) - sse(&free)).abs() < 1e-12,
        "{} vs {}",
        sse(&fit),
        sse(&free)
    );
    for j in [0, 2] {
        let (a, b) = (fit.coefficients(0)[j], free.coefficients(0)[j]);
        // measured 8.9e-16 at 640f6fa
        assert!((a - b).abs() < 2.7e-15, "coefficient {j}: {a} vs {b}");
    }
}

#[test]
fn affine_fit_is_exact_on_linear_data() {
    let mut rng = fuzzy::SplitMix64::new(4);
    let x = DMatrix::from_fn(50, 3, |_, _| rng.open01());
    let y = DMatrix::from_fn(50, 2, |k, o| {
        let l = 1.0 * x[(k, 0)] - 2.0 * x[(k, 1)] + 0.5 * x[(k, 2)];
        if o == 0 {
            l + 3.0
        } else {
            -l
        }
    });
    let m = fit_affine(&x, &y, 0.0, None).unwrap();
    let c0 = m.coefficients(0);
    assert!((c0[0] - 1.0).abs() < 1e-10 && (c0[1] + 2.0).abs() < 1e-10);
    // measured 4.4e-16 at 640f6fa
    assert!((c0[3] - 3.0).abs() < 1.4e-15);
    // measured 1.1e-15 at 640f6fa
    assert!((m.predict(&x).unwrap() - &y).abs().max() < 3.4e-15);
}

#[test]
fn fcm_ts_fits_a_smooth_map_and_widths_follow_the_method() {
    let n = 600;
    let x = DMatrix::from_fn(n, 1, |k, _| -3.0 + 6.0 * k as f64 / (n - 1) as f64);
    let y = DMatrix::from_fn(n, 1, |k, _| x[(k, 0)].tanh());
    for method in [WidthMethod::Genfis3, WidthMethod::FuzzyStd] {
        let mut o = TsFitOptions::new(3);
        o.width = WidthOptions {
            method,
            floor: 1e-3,
        };
        o.fcm.restarts = 3;
        let fit = fit_ts(&x, &y, &o, None).unwrap();
        let p = fit.model.predict(&x).unwrap();
        let rmse = ((p - &y).norm_squared() / n as f64).sqrt();
        let sig: Vec<f64> = (0..3).map(|i| fit.model.antecedent.sigma(i, 0)).collect();
        let cen: Vec<f64> = (0..3).map(|i| fit.model.antecedent.centre(i, 0)).collect();
        o.ls.method = LsMethod::Global;
        let g = fit_ts(&x, &y, &o, None).unwrap();
        let pg = g.model.predict(&x).unwrap();
        let rg = ((pg - &y).norm_squared() / n as f64).sqrt();
        // Local LS keeps each rule a local linearisation at the price of fit; global LS is
        // the best fit of the same antecedents.
        assert!(rmse < 0.15, "{method:?}: local rmse {rmse}");
        assert!(rg < 0.03 && rg < rmse, "{method:?}: global rmse {rg}");
        // measured 3.5e-6 at 640f6fa
        assert!(cen.iter().any(|c| c.abs() < 1e-5), "{cen:?}");
        assert!(
            sig.iter().all(|&s| s > 0.1 && s < 3.0),
            "{method:?}: {sig:?}"
        );
    }
}

#[test]
fn grid_and_one_dimensional_mfs() {
    let mfs = |cs: &[f64]| -> Vec<GaussianMf> {
        cs.iter()
            .map(|&c| GaussianMf {
                centre: c,
                sigma: 0.5,
            })
            .collect()
    };
    let g = Antecedent::grid(&[mfs(&[-1.0, 0.0, 1.0]), mfs(&[-2.0, 2.0])]).unwrap();
    assert_eq!(g.n_rules(), 6);
    assert_eq!(g.centre(0, 0), -1.0);
    assert_eq!(g.centre(1, 1), 2.0);
    assert_eq!(g.centre(5, 0), 1.0);

    // 1-D FCM on three well separated groups gives sorted MFs on them.
    let mut v: Vec<f64> = Vec::new();
    let mut rng = fuzzy::SplitMix64::new(5);
    for c in [-1.0, 0.2, 1.5] {
        for _ in 0..100 {
            v.push(c + 0.05 * common::normal(&mut rng));
        }
    }
    let (mfs, res) = mfs_from_fcm_1d(&v, &FcmOptions::new(3), &WidthOptions::default()).unwrap();
    assert_eq!(res.collapse.status, fuzzy::Collapse::None);
    for (mf, c) in mfs.iter().zip([-1.0, 0.2, 1.5]) {
        // measured at most 5.8e-3 at 640f6fa
        assert!((mf.centre - c).abs() < 0.018, "{mfs:?}");
        assert!(mf.sigma > 0.0);
    }
    assert!(Antecedent::new(vec![vec![0.0]], vec![vec![0.0]]).is_err());
}
