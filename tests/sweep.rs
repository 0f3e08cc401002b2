//! `fwmav sweep`: specs are checked before any run, runs resume, failures are recorded.

use fwmav::sweep::spec::Spec;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The spec, or its error as the command prints it.
fn parse(text: &str) -> Result<Spec, String> {
    let shipped = fwmav::fmus::plant_and_controller();
    Spec::parse(
        text,
        PathBuf::from("."),
        &shipped.plant.description,
        &shipped.controller.description,
    )
    .map_err(|e| format!("{e:#}"))
}

#[test]
fn every_example_spec_passes_the_checks() {
    let shipped = fwmav::fmus::plant_and_controller();
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let spec = Spec::load(
                &path,
                &shipped.plant.description,
                &shipped.controller.description,
            )
            .unwrap_or_else(|e| panic!("{e}"));
            assert!(!spec.runs.is_empty(), "{} has no runs", path.display());
            n += 1;
        }
    }
    assert!(n >= 3, "found {n} example specs in {}", dir.display());
}

#[test]
fn grids_and_zips_expand_into_runs() {
    let s = parse("[grid]\nlaw = [\"pid\", \"adaptive_fuzzy\"]\nreference = [1, 2, 3]\n[zip]\n\"plant.mass\" = [0.03, 0.04]\n\"plant.flap_frequency\" = [21.0, 23.0]\n").unwrap();
    assert_eq!(s.runs.len(), 2 * 3 * 2);
    assert_eq!(
        s.axes,
        ["law", "reference", "plant.flap_frequency", "plant.mass"]
    );
    let zipped: Vec<_> = s
        .runs
        .iter()
        .map(|r| {
            (
                r["plant.mass"].to_string(),
                r["plant.flap_frequency"].to_string(),
            )
        })
        .collect();
    assert!(zipped
        .iter()
        .all(|z| *z == ("0.03".into(), "21".into()) || *z == ("0.04".into(), "23".into())));
}

#[test]
fn bad_specs_are_refused_naming_the_key() {
    for (text, want) in [
        ("[grid]\n\"plant.mas\" = [1.0]\n", "plant.mas"),
        ("[grid]\nlaw = [\"pd\"]\n", "law"),
        ("[grid]\nreference = [7]\n", "reference"),
        ("[grid]\n\"plant.mass\" = [-1.0]\n", "plant.mass"),
        ("[grid]\n\"plant.model\" = [0.5]\n", "plant.model"),
        (
            "[grid]\n\"plant.aero_coefficients\" = [3]\n",
            "plant.aero_coefficients: 3 is not one of 0 = wang_2004",
        ),
        ("[grid]\nlaw = []\n", "empty"),
        (
            "[zip]\n\"plant.mass\" = [0.03]\n\"plant.flap_frequency\" = [21.0, 22.0]\n",
            "equally long",
        ),
        (
            "[fixed]\nreference = 1\n[grid]\nreference = [2]\n",
            "more than once",
        ),
        ("durations = 3\n", "unknown field"),
        ("duration = -1\n", "duration"),
        ("[grid]\n\"controller.law\" = [1]\n", "use the key"),
        (
            "[grid]\nreference = [\"no-such-file.csv\"]\n",
            "no-such-file.csv",
        ),
        ("[grid]\na = [1,2,3,4,5,6,7,8,9,10]\n", "unknown key"),
        (
            "[grid]\n\"plant.ground_contact\" = [1]\n",
            "plant.ground_contact = 1: expected a Boolean",
        ),
        (
            "[grid]\n\"plant.mass\" = [true]\n",
            "plant.mass = true: expected a Real",
        ),
        ("[grid]\nreference = [false]\n", "reference"),
    ] {
        let err = parse(text)
            .err()
            .unwrap_or_else(|| panic!("accepted: {text}"));
        assert!(err.contains(want), "{text:?}: {err}");
    }
    let huge = format!(
        "[grid]\n\"controller.ref_level\" = [{}]\n\"plant.mass\" = [{}]\n",
        vec!["1.0"; 1001].join(","),
        vec!["0.04"; 1001].join(",")
    );
    assert!(parse(&huge).unwrap_err().contains("more than"));
}

#[test]
fn a_boolean_parameter_is_swept_and_reaches_the_plant() {
    // The square wave's -1 m half, 5-8 s, is below the ground at 0 m: with the contact on the
    // vehicle sits on it, 1 m off, instead of following.
    let dir = sweep_dir(
        "boolean",
        "duration = 8.0\n[fixed]\nreference = 3\n[grid]\n\"plant.ground_contact\" = [false, true]\n",
    );
    let (ok, said) = sweep(&dir, "out", &[]);
    assert!(ok, "{said}");
    let (header, lines) = rows(&dir.join("out").join("runs.csv"));
    let column = |name: &str| header.split(',').position(|c| c == name).unwrap();
    let (axis, rmse) = (column("plant.ground_contact"), column("rmse"));
    let rmse_when = |on: &str| -> f64 {
        let line = lines
            .iter()
            .find(|l| l.split(',').nth(axis) == Some(on))
            .unwrap_or_else(|| panic!("no run with ground_contact = {on}: {lines:?}"));
        line.split(',').nth(rmse).unwrap().parse().unwrap()
    };
    assert!(
        rmse_when("true") > rmse_when("false") + 0.2,
        "{header}\n{lines:?}"
    );
}

#[test]
fn a_warning_every_run_gives_is_printed_once_and_counted() {
    // Wind does not act on the identified model: each of the three instances says so.
    let dir = sweep_dir(
        "warnings",
        "duration = 1.0\n[fixed]\n\"plant.model\" = 1\n\"disturbance.gust\" = 1.0\n\"disturbance.gust_time\" = 0.2\n[grid]\nlaw = [\"pid\", \"adaptive_fuzzy\", \"adrc\"]\n",
    );
    let (ok, said) = sweep(&dir, "out", &[]);
    assert!(ok, "{said}");
    let warning = "wind does not act on the identified model";
    let lines: Vec<&str> = said.lines().filter(|l| l.contains(warning)).collect();
    assert_eq!(lines.len(), 2, "{said}");
    assert!(
        lines[0].starts_with("fwmav: warn: FWMAVPlant_0: "),
        "{said}"
    );
    assert!(lines[1].ends_with("[said 2 more times]"), "{said}");
}

fn fwmav(args: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_fwmav"))
        .current_dir(fwmav::dist::workspace_root())
        .args(args)
        .output()
        .unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    (out.status.success(), text)
}

/// A fresh directory for one test's sweep, holding `spec.toml`.
fn sweep_dir(name: &str, spec: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("fwmav-sweep-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("spec.toml"), spec).unwrap();
    dir
}

fn sweep(dir: &Path, out: &str, extra: &[&str]) -> (bool, String) {
    let spec = dir.join("spec.toml");
    let out = dir.join(out);
    let mut args = vec![
        "sweep",
        spec.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--no-plots",
    ];
    args.extend(extra);
    fwmav(&args)
}

/// runs.csv's header and its rows, sorted (runs are written in the order they finish).
fn rows(path: &Path) -> (String, Vec<String>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let header = lines.remove(0);
    lines.sort();
    (header, lines)
}

/// PID and adaptive fuzzy on the identified plant read from each of `model_files` ("" is the
/// shipped model), 3 s each.
fn model_file_runs(model_files: &str) -> String {
    format!(
        "duration = 3.0\n[fixed]\nreference = 1\n\"controller.ref_level\" = 1.0\n\"plant.model\" = 1\n[grid]\nlaw = [\"pid\", \"adaptive_fuzzy\"]\n\"plant.model_file\" = [{model_files}]\n"
    )
}

#[test]
fn failed_runs_carry_the_fmus_message_and_fail_the_command() {
    let dir = sweep_dir("failing", &model_file_runs("\"\", \"/no/such/model.json\""));
    let (ok, text) = sweep(&dir, "out", &[]);
    assert!(!ok, "a sweep with failed runs exited 0:\n{text}");
    assert!(text.contains("2 of 4 runs failed"), "{text}");
    let (_, lines) = rows(&dir.join("out/runs.csv"));
    assert_eq!(lines.iter().filter(|l| l.ends_with(",ok")).count(), 2);
    // What the plant FMU logged, not only which call returned fmi2Error.
    let want = "FWMAVPlant (FWMAVPlant_0): fmi2ExitInitializationMode: Error: cannot read the identified model /no/such/model.json";
    assert_eq!(
        lines.iter().filter(|l| l.contains(want)).count(),
        2,
        "{lines:#?}"
    );
    // The summary is written (some runs succeeded) and counts the failures.
    let summary = std::fs::read_to_string(dir.join("out/summary.csv")).unwrap();
    assert!(
        summary
            .lines()
            .any(|l| l.starts_with("plant.model_file,/no/such/model.json,pid/shared,1,1,NaN")),
        "{summary}"
    );
    // Again: the failed runs, and only they, are done again (and fail again).
    let (ok, text) = sweep(&dir, "out", &[]);
    assert!(!ok);
    assert!(
        text.contains("2 already in")
            && text.contains("(2 failed runs dropped from it, to do again), 2 to do"),
        "{text}"
    );
    assert_eq!(rows(&dir.join("out/runs.csv")).1, lines);
}

#[test]
fn a_sweep_of_failures_alone_writes_no_summary() {
    let dir = sweep_dir(
        "all-failing",
        &model_file_runs("\"/no/such/model.json\", \"/nor/this.json\""),
    );
    std::fs::create_dir_all(dir.join("out")).unwrap();
    std::fs::write(dir.join("out/summary.csv"), "an old summary\n").unwrap();
    let (ok, text) = sweep(&dir, "out", &[]);
    assert!(!ok, "{text}");
    assert!(text.contains("all 4 runs failed"), "{text}");
    // The first failed run of the spec says why.
    assert!(
        text.contains("cannot read the identified model /no/such/model.json"),
        "{text}"
    );
    assert!(
        !dir.join("out/summary.csv").exists(),
        "a summary of failures was left"
    );
    let (_, lines) = rows(&dir.join("out/runs.csv"));
    assert_eq!(lines.len(), 4);
    assert!(
        lines.iter().all(|l| l
            .contains("fmi2ExitInitializationMode: Error: cannot read the identified model /n")),
        "{lines:#?}"
    );
}

#[test]
fn an_interrupted_sweep_resumes_to_the_same_rows() {
    let dir = sweep_dir("resume", &model_file_runs("\"\""));
    let (ok, text) = sweep(&dir, "out", &[]);
    assert!(ok, "{text}");
    let path = dir.join("out/runs.csv");
    let whole = std::fs::read_to_string(&path).unwrap();
    let before = rows(&path);
    // Cut the last run off mid-line, as an interruption would: only it is done again.
    std::fs::write(&path, &whole[..whole.len() - 5]).unwrap();
    let (ok, text) = sweep(&dir, "out", &[]);
    assert!(
        ok && text.contains("1 already in") && text.contains("1 to do"),
        "{text}"
    );
    assert_eq!(rows(&path), before);
}

#[test]
fn parts_done_apart_merge_into_the_whole_sweep() {
    let dir = sweep_dir(
        "parts",
        "duration = 3.0\n[fixed]\n\"noise.altitude\" = 0.01\n[grid]\nlaw = [\"pid\", \"adaptive_fuzzy\", \"fixed_fuzzy\"]\nreference = [1, 5]\n\"noise.seed\" = [1, 2]\n",
    );
    let (ok, text) = sweep(&dir, "whole", &["--jobs", "2"]);
    assert!(ok, "{text}");
    // The plan of an empty directory: every run to do, with its settings.
    let (ok, text) = sweep(&dir, "parts", &["--plan"]);
    assert!(ok, "{text}");
    let plan: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(plan[0]["runs"], 12);
    assert_eq!(plan[0]["done"], 0);
    assert_eq!(plan.len(), 1 + 12);
    assert_eq!(plan[1]["index"], 0);
    assert_eq!(plan[1]["settings"]["law"], "pid");
    for (chunk, want) in [("0-4", "5 to do"), ("5,6,7-11", "7 to do")] {
        let (ok, text) = sweep(&dir, "parts", &["--runs", chunk, "--jobs", "1"]);
        assert!(
            ok && text.contains(want) && text.contains("summary.csv not written"),
            "{text}"
        );
        assert!(!dir.join("parts/summary.csv").exists());
    }
    // Done again: nothing to do.
    let (ok, text) = sweep(&dir, "parts", &["--runs", "0-11"]);
    assert!(ok && text.contains("0 to do"), "{text}");
    let (ok, text) = sweep(&dir, "parts", &["--summarize"]);
    assert!(ok, "{text}");
    assert_eq!(
        rows(&dir.join("parts/runs.csv")),
        rows(&dir.join("whole/runs.csv"))
    );
    assert_eq!(
        std::fs::read(dir.join("parts/summary.csv")).unwrap(),
        std::fs::read(dir.join("whole/summary.csv")).unwrap()
    );
    let (ok, text) = sweep(&dir, "parts", &["--plan"]);
    assert!(
        ok && text.lines().count() == 1 && text.contains("\"done\":12"),
        "{text}"
    );
}

#[test]
fn partial_sweeps_and_bad_run_lists_are_refused() {
    let dir = sweep_dir("refused", &model_file_runs("\"\""));
    for (runs, want) in [
        ("9", "run 9 is not in the spec, which has 2 runs (0-1)"),
        ("1-0", "is empty"),
        ("x", "is not a run position"),
    ] {
        let (ok, text) = sweep(&dir, "out", &["--runs", runs]);
        assert!(!ok && text.contains(want), "--runs {runs}: {text}");
    }
    let (ok, text) = sweep(&dir, "out", &["--runs", "1"]);
    assert!(ok, "{text}");
    let (ok, text) = sweep(&dir, "out", &["--summarize"]);
    assert!(
        !ok && text.contains("1 of 2 runs of the spec are not in"),
        "{text}"
    );
    assert!(!dir.join("out/summary.csv").exists());
}

/// A sweep whose process is killed outright (SIGKILL: no destructor, no flush, no clean-up)
/// part of the way through, then run again, ends with the rows and summary of the same sweep
/// run without interruption.
#[test]
fn a_sweep_killed_mid_run_resumes_to_the_rows_of_an_uninterrupted_one() {
    // 20 runs of 30 s, tens of milliseconds each: it is killed once 3 are in runs.csv
    // (measured: 3 done, 17 to do when it was run again).
    let dir = sweep_dir(
        "killed",
        "duration = 30.0\n[fixed]\nreference = 3\n[grid]\nlaw = [\"pid\", \"adaptive_fuzzy\", \"fixed_fuzzy\", \"adrc\", \"paper_fuzzy\"]\n\"plant.mass\" = [0.038, 0.04, 0.042, 0.044]\n",
    );
    let total = 20;
    let (ok, text) = sweep(&dir, "whole", &["--jobs", "2"]);
    assert!(ok, "{text}");
    let whole = rows(&dir.join("whole/runs.csv"));
    assert_eq!(whole.1.len(), total);

    let out = dir.join("killed");
    let runs = out.join("runs.csv");
    let mut child = Command::new(env!("CARGO_BIN_EXE_fwmav"))
        .current_dir(fwmav::dist::workspace_root())
        .args(["sweep", dir.join("spec.toml").to_str().unwrap()])
        .args(["--out", out.to_str().unwrap(), "--no-plots", "--jobs", "2"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    // Whole rows only: the kill may cut the last one.
    let finished = |text: &str| {
        text.split_inclusive('\n')
            .filter(|l| l.ends_with(",ok\n"))
            .count()
    };
    while finished(&std::fs::read_to_string(&runs).unwrap_or_default()) < 3 {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the sweep ended before it was killed"
        );
        assert!(
            started.elapsed().as_secs() < 120,
            "no run finished in 120 s"
        );
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    child.kill().unwrap(); // SIGKILL on Unix
    child.wait().unwrap();
    let done = finished(&std::fs::read_to_string(&runs).unwrap());
    assert!(
        (3..total).contains(&done),
        "killed with {done} of {total} runs done"
    );

    let (ok, text) = sweep(&dir, "killed", &["--jobs", "2"]);
    assert!(
        ok && text.contains(&format!("{done} already in"))
            && text.contains(&format!("{} to do", total - done)),
        "{text}"
    );
    assert_eq!(rows(&runs), whole, "runs.csv row for row");
    assert_eq!(
        std::fs::read(out.join("summary.csv")).unwrap(),
        std::fs::read(dir.join("whole/summary.csv")).unwrap()
    );
}
