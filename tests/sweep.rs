//! `fwmav sweep`: specs are checked before any run, runs resume, failures are recorded.

use fwmav::sweep::spec::Spec;
use std::path::PathBuf;
use std::process::Command;

fn parse(text: &str) -> Result<Spec, String> {
    let shipped = fwmav::fmus::shipped();
    Spec::parse(
        text,
        PathBuf::from("."),
        &shipped[0].description,
        &shipped[1].description,
    )
}

#[test]
fn every_example_spec_passes_the_checks() {
    let shipped = fwmav::fmus::shipped();
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let spec = Spec::load(&path, &shipped[0].description, &shipped[1].description)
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

#[test]
fn a_sweep_resumes_and_records_failures() {
    let dir = std::env::temp_dir().join(format!("fwmav-sweep-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let spec = dir.join("spec.toml");
    // The second model file does not exist: that run fails, the others go on.
    std::fs::write(
        &spec,
        "duration = 3.0\n[fixed]\nreference = 1\n\"controller.ref_level\" = 1.0\n[grid]\nlaw = [\"pid\", \"adaptive_fuzzy\"]\n\"plant.model_file\" = [\"\", \"/no/such/model.json\"]\n\"plant.model\" = [1]\n",
    )
    .unwrap();
    let out = dir.join("out");
    let args = [
        "sweep",
        spec.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--no-plots",
    ];
    let (ok, text) = fwmav(&args);
    assert!(ok, "{text}");
    let runs = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    assert_eq!(runs.lines().count(), 1 + 4);
    assert_eq!(
        runs.lines().filter(|l| l.ends_with(",ok")).count(),
        2,
        "{runs}"
    );
    assert_eq!(
        runs.lines()
            .filter(|l| l.contains("error: ") && l.contains("model.json"))
            .count(),
        2,
        "{runs}"
    );
    // Cut the last run off mid-line, as an interruption would: only it is done again.
    std::fs::write(out.join("runs.csv"), &runs[..runs.len() - 5]).unwrap();
    let (ok, text) = fwmav(&args);
    assert!(
        ok && text.contains("3 already in") && text.contains("1 to do"),
        "{text}"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("runs.csv"))
            .unwrap()
            .lines()
            .count(),
        5
    );
    assert!(std::fs::read_to_string(out.join("summary.csv"))
        .unwrap()
        .starts_with("axis,value,controller"));
}
