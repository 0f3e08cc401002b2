//! The C API as firmware uses it: `tests/c/closed_loop.c` is compiled with `cc` against the
//! committed header and linked with the static library (and, separately, the shared one);
//! its output is replayed on the Rust `AltitudeController`, which must give the same
//! commands and learned parameters bit for bit.
//!
//! The libraries come from this very `cargo test` run: cargo builds every crate type of the
//! package's lib in one rustc invocation, into the `deps` directory that also holds this
//! test executable, so no nested cargo (and no build-lock wait) is needed.
#![cfg(target_os = "linux")]

mod common;

use common::{compile, lib_dir, run};
use std::path::{Path, PathBuf};
use std::process::Command;

use mav_control::{AltitudeController, ControllerConfig, Law, Measurement, Plumbing};

const STEPS: usize = 700;
/// closed_loop.c flies one configuration per law, indexed by the law's code.
const FLOWN: usize = 5;

/// The configurations closed_loop.c flies, as it prints them, and what they must mean.
fn expected_configs() -> Vec<(i32, &'static str, ControllerConfig)> {
    let mut pid = ControllerConfig::tuned(Law::Pid, Plumbing::Plain);
    pid.pid.kp = 15.0;
    vec![
        (0, "", ControllerConfig::default()),
        (1, r#"{"law": 1, "plumbing": 0, "pid": {"kp": 15.0}}"#, pid),
        (
            2,
            r#"{"law": "fixed_fuzzy", "tilt_compensation": true}"#,
            ControllerConfig {
                tilt_compensation: true,
                ..ControllerConfig::tuned(Law::FixedFuzzy, Plumbing::Shared)
            },
        ),
        (
            3,
            r#"{"law": "adrc", "plumbing": "plain"}"#,
            ControllerConfig::tuned(Law::Adrc, Plumbing::Plain),
        ),
        (
            4,
            r#"{"law": 4, "plumbing": "shared"}"#,
            ControllerConfig::tuned(Law::PaperFuzzy, Plumbing::Shared),
        ),
    ]
}

fn num(s: &str) -> f64 {
    s.parse()
        .unwrap_or_else(|e| panic!("bad number {s:?}: {e}"))
}

fn int(s: &str) -> i32 {
    s.parse()
        .unwrap_or_else(|e| panic!("bad integer {s:?}: {e}"))
}

fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits()
}

/// The status the C API must return for these inputs (its documented checks, in order).
fn expected_status(m: &Measurement, reference: f64, dt: f64) -> i32 {
    let finite = reference.is_finite()
        && [m.altitude, m.roll, m.pitch]
            .iter()
            .chain(&m.w_b)
            .all(|v| v.is_finite());
    if !finite {
        -2
    } else if !(dt.is_finite() && dt > 0.0) {
        -3
    } else {
        0
    }
}

/// Replays the C program's output on Rust controllers and checks every value.
fn check_output(out: &str) {
    let configs = expected_configs();
    let mut ctl: Vec<Option<AltitudeController>> = vec![None; FLOWN];
    let mut steps = [0usize; FLOWN];
    let (mut learned, mut resets) = ([false; FLOWN], [false; FLOWN]);
    let mut errors = Vec::new();
    let mut statuses = Vec::new();
    let mut version = None;

    for line in out.lines() {
        let (tag, rest) = line.split_once(',').unwrap_or((line, ""));
        match tag {
            "version" => version = Some(rest.to_owned()),
            "config" => {
                let (law, json) = rest.split_once(',').expect("config,<law>,<json>");
                let (code, want_json, config) = &configs[int(law) as usize];
                assert_eq!(json, *want_json, "closed_loop.c and this test disagree");
                ctl[*code as usize] = Some(AltitudeController::new(config.clone()).unwrap());
            }
            "step" => {
                let f: Vec<&str> = rest.split(',').collect();
                assert_eq!(f.len(), 19, "{line}");
                let a = int(f[0]) as usize;
                let k = int(f[1]) as usize;
                assert_eq!(k, steps[a], "steps in order");
                steps[a] += 1;
                let reference = num(f[2]);
                let m = Measurement {
                    altitude: num(f[3]),
                    roll: num(f[4]),
                    pitch: num(f[5]),
                    w_b: [num(f[6]), num(f[7]), num(f[8])],
                };
                let dt = num(f[9]);
                let status = int(f[10]);
                let want_status = expected_status(&m, reference, dt);
                assert_eq!(status, want_status, "status, law {a} step {k}");
                let c = ctl[a].as_mut().expect("config line first");
                let want = if want_status == 0 {
                    c.step(&m, reference, dt)
                } else {
                    *c.last_command()
                };
                let got: Vec<f64> = f[11..18].iter().map(|s| num(s)).collect();
                let want_vals = [
                    want.amp_deg[0],
                    want.amp_deg[1],
                    want.amp_deg[2],
                    want.amp_deg[3],
                    want.collective_deg,
                    want.error,
                    want.error_rate,
                ];
                for (i, (g, w)) in got.iter().zip(&want_vals).enumerate() {
                    assert!(
                        same(*g, *w),
                        "law {a} step {k} output {i}: C {g:e}, Rust {w:e}"
                    );
                }
                assert_eq!(int(f[18]), i32::from(want.saturated), "{line}");
            }
            "reset" => {
                let (a, k) = rest.split_once(',').unwrap();
                let a = int(a) as usize;
                assert_eq!(int(k) as usize + 1, steps[a]);
                ctl[a].as_mut().unwrap().reset();
                resets[a] = true;
            }
            "learned" => {
                let f: Vec<f64> = rest.split(',').map(num).collect();
                assert_eq!(f.len(), 2 + 10 + 10 + 25 + 1 + 1, "{line}");
                let a = f[0] as usize;
                let c = ctl[a].as_ref().unwrap();
                let zero = mav_control::RuleBase {
                    centres: [[0.0; 5]; 2],
                    widths: [[0.0; 5]; 2],
                    consequents: [0.0; 25],
                };
                assert_eq!(f[1], f64::from(u8::from(c.rule_base().is_some())), "{line}");
                let rb = c.rule_base().unwrap_or(&zero);
                let want: Vec<f64> = rb
                    .centres
                    .iter()
                    .flatten()
                    .chain(rb.widths.iter().flatten())
                    .chain(&rb.consequents)
                    .copied()
                    .chain([c.output_offset(), c.pid_integral()])
                    .collect();
                for (i, (g, w)) in f[2..].iter().zip(&want).enumerate() {
                    assert!(same(*g, *w), "law {a} learned {i}: C {g:e}, Rust {w:e}");
                }
                learned[a] = true;
            }
            "error" => errors.push(rest.split_once(',').unwrap()),
            "status" => {
                let (name, code) = rest.split_once(',').unwrap();
                statuses.push((name, int(code)));
            }
            _ => panic!("unexpected line {line:?}"),
        }
    }

    assert_eq!(version.as_deref(), Some(env!("CARGO_PKG_VERSION")));
    assert_eq!(steps, [STEPS; FLOWN]);
    assert_eq!(learned, [true; FLOWN]);
    assert_eq!(resets, [true; FLOWN]);

    // The adaptive laws learned something and the fixed one did not: the comparison above
    // covered a moving rule base, not just a constant one.
    let c = ctl.iter().flatten().collect::<Vec<_>>();
    assert_ne!(c[0].rule_base(), c[0].initial_rule_base());
    assert_ne!(c[4].rule_base(), c[4].initial_rule_base());
    assert_eq!(c[2].rule_base(), c[2].initial_rule_base());
    assert_ne!(c[1].pid_integral(), 0.0);
    assert_ne!(c[0].output_offset(), 0.0);

    let want_errors = [
        (
            "malformed",
            &["not valid JSON", "trailing comma", "line 1 column 20"][..],
        ),
        ("unknown_key", &["unknown setting \"pid.kq\""][..]),
        ("bad_law", &["law = 9", "4 = paper_fuzzy"][..]),
        ("out_of_range", &["amplitude_limit_deg", "120"][..]),
    ];
    assert_eq!(errors.len(), want_errors.len(), "{errors:?}");
    for ((name, msg), (want_name, needles)) in errors.iter().zip(want_errors) {
        assert_eq!(*name, want_name);
        for n in needles {
            assert!(msg.contains(n), "{name}: {msg:?} lacks {n:?}");
        }
    }

    use fwmav_controller::Status::*;
    let want_statuses = [
        ("step_null_controller", FWMAV_ERR_NULL),
        ("step_null_measurement", FWMAV_ERR_NULL),
        ("step_null_out", FWMAV_ERR_NULL),
        ("step_inf_reference", FWMAV_ERR_NONFINITE),
        ("step_negative_dt", FWMAV_ERR_DT),
        ("learned_null_controller", FWMAV_ERR_NULL),
        ("learned_null_out", FWMAV_ERR_NULL),
        ("law_null", FWMAV_ERR_NULL),
        ("plumbing_null", FWMAV_ERR_NULL),
    ];
    let want_statuses: Vec<(&str, i32)> =
        want_statuses.iter().map(|(n, s)| (*n, s.code())).collect();
    assert_eq!(statuses, want_statuses);
}

fn closed_loop() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/c/closed_loop.c")
}

#[test]
fn c_program_on_static_library_matches_rust() {
    let lib = lib_dir().join("libfwmav_controller.a");
    let exe = compile(
        &closed_loop(),
        "closed_loop_static",
        &[lib.display().to_string()],
    );
    let out = run(&mut Command::new(&exe));
    check_output(&out);
}

/// The shared library exports the same entry points (cdylib exports only `#[no_mangle]`
/// items, so a missing one shows here as a link error) and computes the same numbers.
#[test]
fn c_program_on_shared_library_matches_rust() {
    let dir = lib_dir();
    assert!(dir.join("libfwmav_controller.so").is_file());
    let exe = compile(
        &closed_loop(),
        "closed_loop_shared",
        &[
            format!("-L{}", dir.display()),
            "-l:libfwmav_controller.so".into(),
            format!("-Wl,-rpath,{}", dir.display()),
        ],
    );
    // cargo's LD_LIBRARY_PATH names target/release too, where an older `cargo build` may have
    // left a stale copy, and it comes before the rpath: this library, then, first.
    let mut search = std::ffi::OsString::from(&dir);
    if let Some(rest) = std::env::var_os("LD_LIBRARY_PATH") {
        search.push(":");
        search.push(rest);
    }
    let out = run(Command::new(&exe).env("LD_LIBRARY_PATH", search));
    check_output(&out);
}
