"""scripts/sweep.py on a real Dask cluster gives the local Rust sweep's runs.csv and summary.csv.

The cluster is the one a user starts by hand: a `dask scheduler` process and two `dask worker`
processes on 127.0.0.1 (scripts/dask_processes.py), each in its own working directory and with no
PYTHONPATH, so none of them can import a module of this project; they are stopped at the end
whatever happens, and every wait is bounded.

The spec: PID and adaptive fuzzy x two masses (grid), crossed with a zip of two settings: the
nominal run (constant 3 m) and a run with a `t,z` CSV reference in a subdirectory of the spec, a
payload step, a vertical gust, altitude noise and the ground contact (a Boolean) on, 5 s each:
8 runs. The reference is
`fwmav sweep --jobs 1` on this machine.

- The Rust engine (fwmav on chunks of 2 runs, shipped to the workers): runs.csv holds the same rows
  byte for byte (in the order they finished), summary.csv is the same file.
- The FMPy engine (scripts/sweep_fmpy.py, an independent master): every measure and the
  summary equal to the last bit (measured at commit 1fef7a3: bit-identical).
- Failures: the status carries the FMU's own message, the command exits non-zero saying how many
  failed, and a sweep of failures alone writes no summary.
"""

from __future__ import annotations

import csv
import math
import signal
import subprocess
import tempfile
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "scripts"))
import dask_processes  # noqa: E402
import sweep  # noqa: E402
import sweep_fmpy  # noqa: E402

DIST = REPO / "dist"
PYTHON = sys.executable
MEASURES = ["rmse", "iae", "max_error", "overshoot", "settling_time", "saturation_fraction",
            "command_tv"]
REL = 0.0  # relative difference allowed between the engines' measures: none (measured)
TIMEOUT = 300  # s, for any one command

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
law = ["pid", "adaptive_fuzzy"]
[zip]
reference = [1, "tables/steps.csv"]
"noise.altitude" = [0.0, 0.01]
"disturbance.payload" = [0, 0.004]
"disturbance.gust" = [0.0, 1.0]
"plant.ground_contact" = [false, true]
"""
STEPS = "t,z\n0,0\n1,2\n3,2\n3.5,1\n"
# The identified plant from a model file: "" is the shipped one, the other does not exist.
FAILING = """\
duration = 2.0
[fixed]
"plant.model" = 1
[grid]
law = ["pid", "adaptive_fuzzy"]
"plant.model_file" = [{}]
"""
MISSING = "cannot read the identified model /nonexistent.json"


def read_csv(path: Path) -> tuple[list[str], list[list[str]]]:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def lines(path: Path) -> tuple[str, list[str]]:
    """runs.csv's header and its rows sorted (they are written in the order runs finish)."""
    header, *rows = path.read_text().splitlines()
    return header, sorted(rows)


def run_sweep(*args, cwd: Path) -> subprocess.CompletedProcess:
    cmd = [PYTHON, str(REPO / "scripts" / "sweep.py"), *map(str, args), "--dist", str(DIST),
           "--no-plots"]
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=TIMEOUT)


@pytest.fixture(scope="module")
def spec_dir(fwmav, tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("sweep_spec")
    (d / "spec.toml").write_text(SPEC)
    (d / "tables").mkdir()
    (d / "tables" / "steps.csv").write_text(STEPS)
    return d


@pytest.fixture(scope="module")
def rust(fwmav, spec_dir) -> Path:
    out = spec_dir / "rust"
    cmd = [str(fwmav), "sweep", str(spec_dir / "spec.toml"), "--out", str(out), "--jobs", "1",
           "--no-plots", "--dist", str(DIST)]
    proc = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, timeout=TIMEOUT)
    assert proc.returncode == 0, f"{' '.join(cmd)} failed:\n{proc.stdout}\n{proc.stderr}"
    return out


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    root = tmp_path_factory.mktemp("cluster")
    with dask_processes.cluster(root, workers=2, threads=1) as c:
        yield c.address, root


def assert_same_runs(rust_out: Path, ours_out: Path) -> float:
    """Same header, same run ids, measures within REL; returns the largest relative difference."""
    rh, rrows = read_csv(rust_out / "runs.csv")
    oh, orows = read_csv(ours_out / "runs.csv")
    assert oh == rh, f"columns differ:\n  rust {rh}\n  dask {oh}"
    rust_runs = {r[0]: dict(zip(rh, r)) for r in rrows}
    ours = {r[0]: dict(zip(oh, r)) for r in orows}
    assert len(ours) == len(orows), "a run was written twice"
    assert sorted(ours) == sorted(rust_runs)
    worst = 0.0
    for rid, r in rust_runs.items():
        o = ours[rid]
        assert r["status"] == "ok", f"the Rust run {rid} failed: {r['status']}"
        assert o["status"] == "ok", f"{rid}: {o['status']}"
        for col in rh[1:rh.index("rmse")]:  # the axis values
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


def test_rust_engine_on_a_real_cluster_equals_the_local_sweep(rust, spec_dir, cluster, tmp_path):
    address, root = cluster
    out = spec_dir / "dask_rust"
    proc = run_sweep(spec_dir / "spec.toml", "--out", out, "--scheduler", address,
                     "--chunk-size", "2", cwd=tmp_path)
    said = proc.stdout + proc.stderr
    assert proc.returncode == 0, said
    assert "8 to do on 2 worker(s) with 2 thread(s), in 4 chunk(s) of up to 2, engine rust" in said
    assert lines(out / "runs.csv") == lines(rust / "runs.csv")
    assert (out / "summary.csv").read_bytes() == (rust / "summary.csv").read_bytes()
    # Each worker ran chunks in its own directory, from its own copy of fwmav, FMUs and spec.
    for worker in ("worker0", "worker1"):
        copies = list((root / worker).rglob("fwmav-*/bin/fwmav"))
        assert copies, f"{worker} ran nothing:\n{said}"
        assert (copies[0].parents[1] / "spec" / "tables" / "steps.csv").read_text() == STEPS


@pytest.fixture
def bounded():
    """A test in this process fails after TIMEOUT s instead of waiting on a cluster for ever."""
    def expire(signum, frame):
        raise TimeoutError(f"not done in {TIMEOUT} s")
    old = signal.signal(signal.SIGALRM, expire)
    signal.alarm(TIMEOUT)
    yield
    signal.alarm(0)
    signal.signal(signal.SIGALRM, old)


def test_an_interrupted_cluster_sweep_resumes(rust, spec_dir, cluster, capsys, bounded):
    """In this process (the task functions from the module `sweep`, not __main__)."""
    address, _ = cluster
    out = spec_dir / "dask_resume"
    args = [str(spec_dir / "spec.toml"), "--out", str(out), "--scheduler", address,
            "--dist", str(DIST), "--no-plots", "--chunk-size", "3"]
    assert sweep.main(args) == 0
    want = lines(rust / "runs.csv")
    assert lines(out / "runs.csv") == want
    # Cut the file inside its last run, as an interruption would: that run alone is done again.
    path = out / "runs.csv"
    text = path.read_text()
    path.write_text(text[:text.rindex("\n", 0, len(text) - 1) + 40])
    capsys.readouterr()
    assert sweep.main(args) == 0
    said = capsys.readouterr().out
    assert "8 runs in the spec, 7 already in" in said and "1 to do" in said, said
    assert lines(path) == want
    assert (out / "summary.csv").read_bytes() == (rust / "summary.csv").read_bytes()
    assert sweep.main(args) == 0
    assert "8 already in" in capsys.readouterr().out


def test_fmpy_engine_on_a_real_cluster_matches(rust, spec_dir, cluster, tmp_path):
    address, _ = cluster
    out = spec_dir / "dask_fmpy"
    proc = run_sweep(spec_dir / "spec.toml", "--out", out, "--scheduler", address,
                     "--engine", "fmpy", "--chunk-size", "2", cwd=tmp_path)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    worst = assert_same_runs(rust, out)
    print(f"largest relative difference to the Rust sweep: {worst:.3g}")
    rh, rrows = read_csv(rust / "summary.csv")
    oh, orows = read_csv(out / "summary.csv")
    assert oh == rh and [r[:5] for r in orows] == [r[:5] for r in rrows]
    for o, r in zip(orows, rrows):
        for a, b in zip(o[5:], r[5:]):
            assert math.isclose(float(a), float(b), rel_tol=REL), (o, r)


@pytest.mark.parametrize("engine", sweep.ENGINES)
def test_failures_fail_on_a_real_cluster(engine, cluster, tmp_path):
    address, _ = cluster
    (tmp_path / "some.toml").write_text(FAILING.format('"", "/nonexistent.json"'))
    (tmp_path / "all.toml").write_text(FAILING.format('"/nonexistent.json"'))

    proc = run_sweep(tmp_path / "some.toml", "--out", tmp_path / "some", "--scheduler", address,
                     "--engine", engine, "--chunk-size", "1", cwd=tmp_path)
    said = proc.stdout + proc.stderr
    assert proc.returncode != 0, said
    assert "2 of 4 runs failed" in said, said
    header, rows = read_csv(tmp_path / "some" / "runs.csv")
    status = header.index("status")
    failed = [r for r in rows if r[status] != "ok"]
    assert len(rows) == 4 and len(failed) == 2, rows
    for r in failed:  # the plant's own words, after the call that failed
        assert "FWMAVPlant (FWMAVPlant_0)" in r[status] and MISSING in r[status], r[status]
    assert (tmp_path / "some" / "summary.csv").exists()

    proc = run_sweep(tmp_path / "all.toml", "--out", tmp_path / "all", "--scheduler", address,
                     "--engine", engine, cwd=tmp_path)
    said = proc.stdout + proc.stderr
    assert proc.returncode != 0, said
    assert "all 2 runs failed" in said and "summary.csv not written" in said, said
    assert MISSING in said
    assert not (tmp_path / "all" / "summary.csv").exists()


def test_command_on_its_local_cluster_equals_rust(rust, spec_dir, tmp_path):
    out = spec_dir / "dask_local"
    proc = run_sweep(spec_dir / "spec.toml", "--out", out, "--workers", "2", cwd=tmp_path)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "8/8 runs" in proc.stdout, proc.stdout
    assert lines(out / "runs.csv") == lines(rust / "runs.csv")
    assert (out / "summary.csv").read_bytes() == (rust / "summary.csv").read_bytes()


@pytest.mark.parametrize("text, want", [
    ('[grid]\n"plant.mas" = [1.0]\n', "plant.mas"),
    ('[grid]\nreference = ["no-such-file.csv"]\n', "no-such-file.csv"),
])
def test_bad_specs_are_refused_before_dask_starts(text, want, tmp_path, spec_dir):
    (tmp_path / "spec.toml").write_text(text)
    proc = run_sweep(tmp_path / "spec.toml", "--out", tmp_path / "out", "--scheduler",
                     "tcp://127.0.0.1:9", cwd=tmp_path)  # nothing listens there
    assert proc.returncode == 2 and want in proc.stderr, proc.stderr


def test_a_chunk_whose_fwmav_fails_says_so(tmp_path, spec_dir, monkeypatch):
    """A worker whose fwmav gives no rows: the chunk reports what it said, not empty success."""
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))  # where unpack() writes, off a worker
    fake = tmp_path / "fwmav"
    fake.write_text("#!/bin/sh\necho 'fwmav: error: out of luck' >&2\nexit 3\n")
    shipped = sweep.payload("rust", fake, DIST, spec_dir / "spec.toml", ["tables/steps.csv"])
    got = sweep.rust_chunk(shipped, "0-1", 2)
    assert got["rows"] == [] and got["header"] is None
    assert "0 of 2 runs came back" in got["problem"] and "exited with 3" in got["problem"]
    assert "out of luck" in got["problem"]


def test_runs_lists_as_fwmav_reads_them():
    assert sweep.format_runs([0, 1, 2, 5, 7, 8]) == "0-2,5,7-8"
    assert sweep.format_runs([3]) == "3" and sweep.format_runs([]) == ""


def test_numbers_and_noise_as_in_rust():
    # SplitMix64 of seed 0 (the reference implementation's first outputs).
    rng = sweep_fmpy.SplitMix64(0)
    assert [rng.next_u64() for _ in range(2)] == [0xE220A8397B1DCDAF, 0x6E789E6AA1B965F4]
    # f64 Display: shortest round-trip digits, no exponent.
    cases = {1.0: "1", 0.04: "0.04", 2.7800000000000002: "2.7800000000000002", 1e-7: "0.0000001",
             1e21: "1000000000000000000000", -0.0: "-0", math.nan: "NaN", math.inf: "inf"}
    for x, want in cases.items():
        assert sweep_fmpy.fmt_f64(x) == want, x
    assert sweep_fmpy.rust_round(2.5) == 3 and sweep_fmpy.rust_round(0.5) == 1


def test_the_benchmark_spec_runs_on_the_cluster_as_it_does_locally(fwmav, cluster, tmp_path):
    """`fwmav benchmark` is a sweep spec underneath: scripts/sweep.py flies its scenarios on the
    cluster with the Rust engine and gets the benchmark's own runs.csv, row for row."""
    address, _ = cluster
    local = tmp_path / "benchmark"
    cmd = [str(fwmav), "benchmark", "--scenarios", "2", "--out", str(local), "--no-plots",
           "--no-steps", "--dist", str(DIST)]
    proc = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, timeout=TIMEOUT)
    assert proc.returncode == 0, f"{' '.join(cmd)} failed:\n{proc.stdout}\n{proc.stderr}"
    out = tmp_path / "dask"
    proc = run_sweep(local / "spec.toml", "--out", out, "--scheduler", address, cwd=tmp_path)
    # A run that diverges is a result of the benchmark, and fails the sweep command: both
    # engines must then record the same failure.
    assert proc.returncode in (0, 1), proc.stdout + proc.stderr
    assert (out / "runs.csv").is_file(), proc.stdout + proc.stderr
    assert lines(out / "runs.csv") == lines(local / "runs.csv")
