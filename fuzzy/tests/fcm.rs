mod common;

use fuzzy::{fcm, memberships_to_centres, Collapse, Error, FcmOptions, Init, SplitMix64, StopRule};
use nalgebra::DMatrix;

const CENTRES: [[f64; 2]; 3] = [[0.0, 0.0], [6.0, 6.0], [0.0, 9.0]];

fn nearest_err(found: &DMatrix<f64>) -> f64 {
    CENTRES
        .iter()
        .map(|c| {
            (0..found.nrows())
                .map(|i| ((found[(i, 0)] - c[0]).powi(2) + (found[(i, 1)] - c[1]).powi(2)).sqrt())
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

fn argmax_row(u: &DMatrix<f64>, k: usize) -> usize {
    (0..u.ncols())
        .max_by(|&a, &b| u[(k, a)].total_cmp(&u[(k, b)]))
        .unwrap()
}

#[test]
fn blobs_recover_centres_with_every_init() {
    let x = common::blobs(&CENTRES, 200, 0.5, 1);
    for init in [
        Init::RandomMembership,
        Init::RandomCentres,
        Init::KMeansPlusPlus,
    ] {
        let mut o = FcmOptions::new(3);
        o.init = init.clone();
        o.restarts = 3;
        o.seed = 7;
        let r = fcm(&x, &o).unwrap();
        assert!(r.converged, "{init:?}");
        assert!(nearest_err(&r.centres) < 0.15, "{init:?}: {}", r.centres);
        assert_eq!(r.collapse.status, Collapse::None);
        // measured 0.968 at 640f6fa (nearest_err 0.050)
        assert!(r.fpc > 0.9, "fpc {}", r.fpc);
        // Each blob's samples are assigned to one cluster.
        for b in 0..3 {
            let best = argmax_row(&r.memberships, b * 200);
            for k in b * 200..(b + 1) * 200 {
                assert_eq!(argmax_row(&r.memberships, k), best);
            }
        }
    }
}

#[test]
fn memberships_rows_sum_to_one_and_history_is_non_increasing() {
    let x = common::blobs(&CENTRES, 100, 1.5, 2);
    for m in [2.0, 1.5, 3.0] {
        let mut o = FcmOptions::new(4);
        o.m = m;
        o.tol = 1e-9;
        let r = fcm(&x, &o).unwrap();
        for k in 0..x.nrows() {
            // measured 3.3e-16 at 640f6fa
            assert!((r.memberships.row(k).sum() - 1.0).abs() < 1e-15);
        }
        for w in r.objective_history.windows(2) {
            assert!(
                w[1] <= w[0] * (1.0 + 1e-12),
                "m {m}: {} then {}",
                w[0],
                w[1]
            );
        }
        assert!(r.final_objective <= r.objective * (1.0 + 1e-12));
        let c = 4.0;
        assert!(r.fpc >= 1.0 / c - 1e-12 && r.fpc <= 1.0 + 1e-12);
        assert_eq!(r.objective, *r.objective_history.last().unwrap());
        assert_eq!(r.iterations, r.objective_history.len());
    }
}

#[test]
fn fpc_in_range_on_noise() {
    let mut rng = SplitMix64::new(3);
    let x = DMatrix::from_fn(500, 3, |_, _| rng.open01());
    for c in [2, 3, 7] {
        let r = fcm(&x, &FcmOptions::new(c)).unwrap();
        assert!(
            r.fpc >= 1.0 / c as f64 - 1e-12 && r.fpc <= 1.0,
            "c {c}: {}",
            r.fpc
        );
    }
}

#[test]
fn collapse_detected_on_high_dimensional_noise_not_on_blobs() {
    let mut rng = SplitMix64::new(4);
    let x = DMatrix::from_fn(2000, 10, |_, _| rng.open01());
    let mut o = FcmOptions::new(3);
    o.m = 2.0;
    let r = fcm(&x, &o).unwrap();
    assert_eq!(r.collapse.status, Collapse::Trivial, "{:?}", r.collapse);
    // measured 7.6e-15 at 640f6fa
    assert!(r.collapse.normalised_fpc < 2.5e-14);
    // measured 3.0e-7 at 640f6fa
    assert!(r.collapse.min_centre_separation < 1e-6);

    let b = common::blobs(&CENTRES, 100, 0.5, 5);
    let rb = fcm(&b, &FcmOptions::new(3)).unwrap();
    assert_eq!(rb.collapse.status, Collapse::None);
    assert!(rb.collapse.coincident_pairs.is_empty());
}

#[test]
fn coincident_centres_reported() {
    // Two tight blobs, four clusters: at least one pair of centres ends up sharing a blob.
    let x = common::blobs(&[[0.0, 0.0], [10.0, 0.0]], 200, 0.01, 6);
    let mut o = FcmOptions::new(4);
    o.collapse.min_centre_separation = 0.05;
    let r = fcm(&x, &o).unwrap();
    assert_eq!(
        r.collapse.status,
        Collapse::CoincidentCentres,
        "{:?}",
        r.collapse
    );
    assert!(!r.collapse.coincident_pairs.is_empty());
}

#[test]
fn restarts_keep_the_lowest_objective() {
    let x = common::blobs(&CENTRES, 60, 1.0, 7);
    let mut o = FcmOptions::new(5);
    o.restarts = 6;
    o.seed = 11;
    let r = fcm(&x, &o).unwrap();
    assert_eq!(r.restarts.len(), 6);
    let best = r
        .restarts
        .iter()
        .map(|s| s.objective)
        .fold(f64::INFINITY, f64::min);
    assert_eq!(r.objective, best);
    assert_eq!(r.restarts[r.best_restart].objective, best);
    assert_eq!(r.seed, r.restarts[r.best_restart].seed);
    // The kept run is reproducible from its seed.
    let mut o1 = o.clone();
    o1.restarts = 1;
    o1.seed = 11;
    let first = fcm(&x, &o1).unwrap();
    assert_eq!(first.objective, r.restarts[0].objective);
}

#[test]
fn objective_stop_rule_and_given_membership_start() {
    let x = common::blobs(&CENTRES, 50, 0.7, 8);
    let mut rng = SplitMix64::new(9);
    let u0 = DMatrix::from_fn(x.nrows(), 3, |_, _| rng.open01());
    let mut o = FcmOptions::new(3);
    o.init = Init::Membership(u0.clone());
    o.stop = StopRule::ObjectiveChange;
    o.tol = 1e-9;
    let a = fcm(&x, &o).unwrap();
    let b = fcm(&x, &o).unwrap();
    assert!(a.converged);
    assert_eq!(a, b, "deterministic from a given start");
    let h = &a.objective_history;
    assert!((h[h.len() - 1] - h[h.len() - 2]).abs() < 1e-9);
    // 50 samples per blob with sd 0.7: sampling error of the centres ~0.1 per axis.
    assert!(nearest_err(&a.centres) < 0.4, "{}", a.centres);
}

#[test]
fn sample_on_a_centre_gets_full_membership() {
    let x = DMatrix::from_row_slice(3, 2, &[0.0, 0.0, 1.0, 1.0, 0.5, 0.2]);
    let v = DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 1.0, 1.0]);
    for m in [2.0, 1.7] {
        let u = memberships_to_centres(&x, &v, m).unwrap();
        // 1 to rounding: the other clusters' share is below 1e-299.
        assert!((u[(0, 0)] - 1.0).abs() <= f64::EPSILON);
        assert!(u[(0, 1)] < 1e-299);
        assert!((u[(1, 1)] - 1.0).abs() <= f64::EPSILON);
        // measured exactly 0 at 640f6fa
        assert!((u.row(2).sum() - 1.0).abs() == 0.0);
    }
    // The m = 2 fast path agrees with the general one.
    let a = memberships_to_centres(&x, &v, 2.0).unwrap();
    let b = memberships_to_centres(&x, &v, 2.0 + 1e-9).unwrap();
    // measured 2.1e-10 at 640f6fa
    assert!((a - b).abs().max() < 6e-10);
    // Given centres start: a run starting on the true centres stays there.
    let blobs = common::blobs(&CENTRES, 80, 0.3, 10);
    let mut o = FcmOptions::new(3);
    o.init = Init::Centres(DMatrix::from_fn(3, 2, |i, j| CENTRES[i][j]));
    let r = fcm(&blobs, &o).unwrap();
    assert!(nearest_err(&r.centres) < 0.1);
}

fn is_setting(e: Error) -> bool {
    matches!(e, Error::InvalidSetting(_))
}

#[test]
fn impossible_settings_are_errors() {
    let x = common::blobs(&CENTRES, 5, 0.5, 11);
    let mut o = FcmOptions::new(1);
    assert!(is_setting(fcm(&x, &o).unwrap_err()));
    o.clusters = 16;
    let e = fcm(&x, &o).unwrap_err();
    assert!(
        is_setting(e.clone()) && e.to_string().contains("c > N"),
        "{e}"
    );
    o.clusters = 3;
    o.m = 1.0;
    assert!(is_setting(fcm(&x, &o).unwrap_err()));
    o.m = f64::NAN;
    assert!(is_setting(fcm(&x, &o).unwrap_err()));
    o.m = 2.0;
    o.tol = 0.0;
    assert!(is_setting(fcm(&x, &o).unwrap_err()));
    o.tol = -1.0;
    assert!(is_setting(fcm(&x, &o).unwrap_err()));
    o.tol = 1e-5;
    o.max_iter = 0;
    assert!(is_setting(fcm(&x, &o).unwrap_err()));
    o.max_iter = 10;
    o.restarts = 0;
    assert!(is_setting(fcm(&x, &o).unwrap_err()));
    o.restarts = 1;

    let mut bad = x.clone();
    bad[(3, 1)] = f64::NAN;
    assert!(matches!(fcm(&bad, &o).unwrap_err(), Error::InvalidData(_)));
    bad[(3, 1)] = f64::INFINITY;
    assert!(matches!(fcm(&bad, &o).unwrap_err(), Error::InvalidData(_)));
    let empty = DMatrix::<f64>::zeros(0, 2);
    assert!(matches!(
        fcm(&empty, &o).unwrap_err(),
        Error::InvalidData(_)
    ));

    o.init = Init::Membership(DMatrix::from_element(4, 3, 1.0));
    assert!(matches!(fcm(&x, &o).unwrap_err(), Error::Dimension(_)));
    o.init = Init::Membership(DMatrix::zeros(15, 3));
    assert!(matches!(fcm(&x, &o).unwrap_err(), Error::InvalidData(_)));
    o.init = Init::Centres(DMatrix::zeros(3, 5));
    assert!(matches!(fcm(&x, &o).unwrap_err(), Error::Dimension(_)));
}
