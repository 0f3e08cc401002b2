//! `examples/c/hover.c`, the C example the README points to, compiles against the committed
//! header and the static library, and holds its toy vehicle at the reference with the default
//! controller and with PID.
#![cfg(target_os = "linux")]

mod common;

use common::{compile, lib_dir, run};
use std::path::Path;
use std::process::Command;

/// (rmse, final altitude) of one run of the example, after checking its printed rows.
fn fly(exe: &Path, config: Option<&str>) -> (f64, f64) {
    let out = run(Command::new(exe).args(config));
    let mut lines = out.lines();
    assert_eq!(lines.next(), Some("t,reference,altitude,amp_1"));
    let value = |key: &str| -> f64 {
        let line = out
            .lines()
            .find(|l| l.starts_with(&format!("{key},")))
            .unwrap_or_else(|| panic!("no {key} line in:\n{out}"));
        line[key.len() + 1..].parse().expect("a number")
    };
    let (rmse, last) = (value("rmse"), value("final"));
    let rows: Vec<Vec<f64>> = lines
        .take_while(|l| !l.starts_with("rmse,"))
        .map(|l| l.split(',').map(|x| x.parse().expect("a number")).collect())
        .collect();
    assert_eq!(rows.len(), 20, "a row every 0.5 s for 10 s");
    for row in &rows {
        assert!(
            row.len() == 4 && (-90.0..=90.0).contains(&row[3]),
            "{row:?}"
        );
    }
    (rmse, last)
}

#[test]
fn the_c_example_holds_its_vehicle_at_the_reference() {
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/c/hover.c");
    let lib = lib_dir().join("libfwmav_controller.a");
    let exe = compile(&source, "hover_example", &[lib.display().to_string()]);
    for config in [None, Some(r#"{"law": "pid", "plumbing": "plain"}"#)] {
        let (rmse, last) = fly(&exe, config);
        // A 1 m step from rest: the error starts at 1 m, so the RMSE is well above 0, and a
        // loop that holds the reference ends near it. Measured (commit 1fef7a3): RMSE 0.166 m
        // (default) and 0.199 m (PID), ending 1.1 mm and 0.5 mm off; a third to three times
        // the RMSE, and 3.5 mm, are allowed.
        assert!((0.055..0.6).contains(&rmse), "{config:?}: rmse {rmse}");
        assert!((last - 1.0).abs() < 3.5e-3, "{config:?}: ends at {last} m");
    }
}
