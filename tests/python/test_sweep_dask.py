"""scripts/sweep.py (FMPy on Dask) gives the Rust sweep's runs.csv for the same spec.

The spec: PID and adaptive fuzzy x two masses (grid), crossed with a zip of two settings: the
nominal run (constant 3 m) and a run with a `t,z` CSV reference, a payload step, a vertical gust
and altitude noise, 5 s each: 8 runs. The Rust sweep (target/release/fwmav sweep, one job, so its
runs.csv lists the runs in spec order) is the reference. sweep.py runs once as a command (its own
local cluster of 2 worker processes) and once against a LocalCluster started here (--scheduler),
which also resumes a cut-off runs.csv. Measured on the FMUs of 2026-12-12: every measure and the
whole summary.csv are bit-identical to the Rust sweep's (the same coupling, the same SplitMix64
noise, the same sums); asserted to 1e-9 relative.
"""

from __future__ import annotations

import csv
import math
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "scripts"))
import sweep  # noqa: E402

BINARY = REPO / "target" / "release" / "fwmav"
DIST = REPO / "dist"
PYTHON = sys.executable
MEASURES = ["rmse", "iae", "max_error", "overshoot", "settling_time", "saturation_fraction"]
REL = 1e-9

SPEC = """\
duration = 5.0
[fixed]
"controller.ref_level" = 3.0
"disturbance.payload_time" = 2.0
"disturbance.gust_time" = 1.0
"disturbance.gust_duration" = 1.5
"disturbance.gust_axis" = "z"
"noise.seed" = 7
[grid]
"plant.mass" = [0.04, 0.044]
algorithm = ["pid", "fuzzy"]
[zip]
reference = [1, "steps.csv"]
"noise.altitude" = [0.0, 0.01]
"disturbance.payload" = [0, 0.004]
"disturbance.gust" = [0.0, 1.0]
"""
STEPS = "t,z\n0,0\n1,2\n3,2\n3.5,1\n"


def read_csv(path: Path) -> tuple[list[str], list[list[str]]]:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


@pytest.fixture(scope="module")
def spec_dir(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("sweep_spec")
    (d / "spec.toml").write_text(SPEC)
    (d / "steps.csv").write_text(STEPS)
    return d


@pytest.fixture(scope="module")
def rust(spec_dir) -> Path:
    if not BINARY.is_file():
        pytest.skip(f"{BINARY.relative_to(REPO)} is missing: run `cargo build --release` first")
    out = spec_dir / "rust"
    cmd = [str(BINARY), "sweep", str(spec_dir / "spec.toml"), "--out", str(out), "--jobs", "1",
           "--no-plots", "--dist", str(DIST)]
    proc = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, f"{' '.join(cmd)} failed:\n{proc.stdout}\n{proc.stderr}"
    return out


@pytest.fixture(scope="module")
def cluster():
    from distributed import LocalCluster
    import logging
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                      silence_logs=logging.ERROR) as c:
        yield c


def assert_same_runs(rust_out: Path, ours_out: Path) -> float:
    """Same header, same run ids, measures within REL; returns the largest relative difference."""
    rh, rrows = read_csv(rust_out / "runs.csv")
    oh, orows = read_csv(ours_out / "runs.csv")
    assert oh == rh, f"columns differ:\n  rust {rh}\n  dask {oh}"
    rust_runs = {r[0]: dict(zip(rh, r)) for r in rrows}
    ours = {r[0]: dict(zip(oh, r)) for r in orows}
    assert len(ours) == len(orows), "sweep.py wrote a run twice"
    assert sorted(ours) == sorted(rust_runs)
    worst = 0.0
    for rid, r in rust_runs.items():
        o = ours[rid]
        assert r["status"] == "ok", f"the Rust run {rid} failed: {r['status']}"
        assert o["status"] == "ok", f"{rid}: {o['status']}"
        for col in rh[1:-7]:  # the axis values
            assert o[col] == r[col], (rid, col)
        for m in MEASURES:
            if r[m] == "" or o[m] == "":
                assert o[m] == r[m], f"{rid}: {m} is {o[m]!r}, Rust's {r[m]!r}"
                continue
            a, b = float(o[m]), float(r[m])
            rel = abs(a - b) / max(abs(b), 1e-300) if a != b else 0.0
            worst = max(worst, rel)
            assert math.isclose(a, b, rel_tol=REL, abs_tol=1e-300), f"{rid}: {m} {a!r} vs Rust {b!r}"
    return worst


def assert_same_summary(rust_out: Path, ours_out: Path):
    rh, rrows = read_csv(rust_out / "summary.csv")
    oh, orows = read_csv(ours_out / "summary.csv")
    assert oh == rh == sweep.SUMMARY_HEADER.split(",")
    assert [r[:5] for r in orows] == [r[:5] for r in rrows]
    for o, r in zip(orows, rrows):
        for a, b in zip(o[5:], r[5:]):
            assert math.isclose(float(a), float(b), rel_tol=REL), (o, r)


def test_expands_runs_like_rust(rust, spec_dir):
    """Same run ids in the same order (the Rust sweep ran with one job, in spec order)."""
    spec = sweep.load_spec(spec_dir / "spec.toml", DIST)
    header, rows = read_csv(rust / "runs.csv")
    assert header == sweep.header(spec).split(",")
    assert [r[0] for r in rows] == [sweep.run_id(run) for run in spec.runs]


def test_command_on_its_local_cluster_equals_rust(rust, spec_dir):
    out = spec_dir / "dask_cli"
    cmd = [PYTHON, str(REPO / "scripts" / "sweep.py"), str(spec_dir / "spec.toml"), "--out", str(out),
           "--workers", "2", "--dist", str(DIST)]
    proc = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, f"{' '.join(cmd)} failed:\n{proc.stdout}\n{proc.stderr}"
    assert "8 runs in the spec, 0 already in" in proc.stdout, proc.stdout
    assert "8/8 runs" in proc.stdout, proc.stdout
    worst = assert_same_runs(rust, out)
    print(f"largest relative difference to the Rust sweep: {worst:.3g}")
    assert_same_summary(rust, out)


def test_existing_cluster_resumes(rust, spec_dir, cluster, capsys):
    out = spec_dir / "dask_scheduler"
    args = [str(spec_dir / "spec.toml"), "--out", str(out), "--scheduler", cluster.scheduler_address,
            "--dist", str(DIST)]
    assert sweep.main(args) == 0
    assert_same_runs(rust, out)
    # Cut the file inside its last run, as an interruption would: that run alone is done again.
    path = out / "runs.csv"
    text = path.read_text()
    lines = text.splitlines(keepends=True)
    path.write_text("".join(lines[:-1]) + lines[-1][:40])
    capsys.readouterr()
    assert sweep.main(args) == 0
    said = capsys.readouterr().out
    assert "8 runs in the spec, 7 already in" in said and "1 to do" in said, said
    assert_same_runs(rust, out)
    assert_same_summary(rust, out)
    assert sweep.main(args) == 0
    assert "8 already in" in capsys.readouterr().out
    assert len(read_csv(path)[1]) == 8


def test_other_sweeps_runs_are_refused(spec_dir):
    out = spec_dir / "other"
    out.mkdir()
    (out / "runs.csv").write_text("run_id,rmse,status\nx,1,ok\n")
    spec = sweep.load_spec(spec_dir / "spec.toml", DIST)
    with pytest.raises(sweep.SpecError, match="another sweep"):
        sweep.done(out / "runs.csv", spec)


@pytest.mark.parametrize("text, want", [
    ('[grid]\n"plant.mas" = [1.0]\n', "plant.mas"),
    ('[grid]\nalgorithm = ["pd"]\n', "algorithm"),
    ("[grid]\nreference = [7]\n", "reference"),
    ('[grid]\n"plant.mass" = [-1.0]\n', "plant.mass"),
    ('[grid]\n"plant.model" = [0.5]\n', "plant.model"),
    ("[grid]\nalgorithm = []\n", "empty"),
    ('[zip]\n"plant.mass" = [0.03]\n"plant.flap_frequency" = [21.0, 22.0]\n', "equally long"),
    ("[fixed]\nreference = 1\n[grid]\nreference = [2]\n", "more than once"),
    ("durations = 3\n", "unknown field `durations`"),
    ("duration = -1\n", "duration"),
    ('[grid]\n"controller.algorithm" = [1]\n', "use the key"),
    ('[grid]\nreference = ["no-such-file.csv"]\n', "no-such-file.csv"),
    ("[grid]\na = [1,2,3,4,5,6,7,8,9,10]\n", "unknown key"),
    ('[fixed]\n"controller.nope" = 1\n', "FWMAVController has no parameter"),
    ('[fixed]\n"disturbance.gust_axis" = "w"\n', "disturbance.gust_axis"),
    ('[fixed]\n"noise.seed" = 1.5\n', "noise.seed"),
])
def test_bad_specs_are_refused_naming_the_key(text, want, tmp_path):
    path = tmp_path / "spec.toml"
    path.write_text(text)
    with pytest.raises(sweep.SpecError) as err:
        sweep.load_spec(path, DIST)
    assert want in str(err.value), str(err.value)


def test_numbers_and_noise_as_in_rust():
    # SplitMix64 of seed 0 (the reference implementation's first outputs).
    rng = sweep.SplitMix64(0)
    assert [rng.next_u64() for _ in range(2)] == [0xE220A8397B1DCDAF, 0x6E789E6AA1B965F4]
    # f64 Display: shortest round-trip digits, no exponent.
    cases = {1.0: "1", 0.04: "0.04", 2.7800000000000002: "2.7800000000000002", 1e-7: "0.0000001",
             1e21: "1000000000000000000000", -0.0: "-0", math.nan: "NaN", math.inf: "inf"}
    for x, want in cases.items():
        assert sweep.fmt_f64(x) == want, x
    assert sweep.rust_round(2.5) == 3 and sweep.rust_round(0.5) == 1
