"""Every CSV file `fwmav` writes is RFC 4180: Python's `csv` module reads each back with as many
fields on every row as its header has, and a field holding a comma or a quote (the paper's
`sine 1 m, 1 Hz`, a reference file named with both, an error status) comes back whole.

The files: `paper` (rmse.csv, runs/*.csv), `identify` (metrics.csv, trim.csv), `sweep`
(runs.csv, summary.csv, also after a resume that rewrites runs.csv) and `benchmark`
(scenarios.csv, runs.csv, summary.csv, pairs.csv, steps.csv, steps/<plant>/runs.csv).
"""

from __future__ import annotations

import csv
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
BINARY = REPO / "target" / "release" / "fwmav"
DIST = REPO / "dist"
# A reference file whose name (the reference's name in rmse.csv, a sweep axis value and part of
# a run id) holds a comma and quotes.
AWKWARD = 'up, "then" down'


def fwmav(*args: str, cwd: Path = REPO, ok: bool = True) -> subprocess.CompletedProcess:
    assert BINARY.is_file(), f"{BINARY.relative_to(REPO)} is missing: scripts/test builds it"
    proc = subprocess.run([str(BINARY), *args], cwd=cwd, capture_output=True, text=True,
                          timeout=900)
    if ok:
        assert proc.returncode == 0, f"fwmav {' '.join(args)} failed:\n{proc.stdout}\n{proc.stderr}"
    return proc


def read(path: Path) -> tuple[list[str], list[list[str]]]:
    """The header and rows of `path`, each row checked to have the header's field count."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f, strict=True))
    assert rows, f"{path} is empty"
    header, body = rows[0], rows[1:]
    assert header and len(set(header)) == len(header), f"{path}: header {header}"
    bad = [(i + 2, len(r)) for i, r in enumerate(body) if len(r) != len(header)]
    assert not bad, f"{path}: (line, fields) {bad[:5]} against {len(header)} in the header"
    assert body, f"{path} has no rows"
    return header, body


def column(path: Path, name: str) -> list[str]:
    header, body = read(path)
    return [r[header.index(name)] for r in body]


def every_csv(root: Path, expected: list[str]) -> list[Path]:
    found = sorted(root.rglob("*.csv"))
    names = {p.relative_to(root).as_posix() for p in found}
    missing = [e for e in expected if e not in names]
    assert not missing, f"{root}: no {missing} among {sorted(names)}"
    for p in found:
        read(p)
    return found


@pytest.fixture(scope="module")
def reference_file(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("reference") / f"{AWKWARD}.csv"
    path.write_text("t,z\n0,0\n1,1\n2,0\n")
    return path


def test_paper(tmp_path, reference_file):
    out = tmp_path / "paper"
    common = ["--out", str(out), "--seeds", "1", "--no-plots", "--dist", str(DIST)]
    fwmav("paper", "--duration", "0.5", *common)
    every_csv(out, ["rmse.csv", "runs/physics_ref2_shared_pid.csv"])
    assert "sine 1 m, 1 Hz" in column(out / "rmse.csv", "reference")
    fwmav("paper", "--duration", "1", "--reference-csv", str(reference_file), "--plant",
          "physics", "--law", "pid", *common)
    assert column(out / "rmse.csv", "reference") == [AWKWARD] * 2


def test_identify(tmp_path):
    out = tmp_path / "identify"
    config = tmp_path / "identify.toml"
    config.write_text("duration = 10.0\n")
    fwmav("identify", "--config", str(config), "--out", str(out), "--no-plots")
    every_csv(out, ["metrics.csv", "trim.csv"])
    assert set(column(out / "trim.csv", "model")) == {"physics", "ts", "arx"}


def test_sweep_with_awkward_values_and_failed_runs(tmp_path, reference_file):
    (tmp_path / reference_file.name).write_text(reference_file.read_text())
    spec = tmp_path / "spec.toml"
    # Half the runs fail: the identified model refuses a step that is not a multiple of 0.01 s.
    spec.write_text('duration = 1.0\n[fixed]\n"plant.model" = 1\n[grid]\n'
                    '"master.step" = [0.01, 0.005]\n'
                    f"reference = ['{reference_file.name}', 2]\n")
    out = tmp_path / "out"
    args = ["sweep", str(spec), "--out", str(out), "--no-plots", "--no-build", "--dist", str(DIST)]
    for attempt in range(2):  # the second resumes: it keeps the finished runs, redoes the others
        proc = fwmav(*args, cwd=tmp_path, ok=False)
        assert proc.returncode == 1 and "2 of 4 runs failed" in proc.stderr, proc.stderr
        if attempt:
            assert "2 already in" in proc.stdout, proc.stdout
        every_csv(out, ["runs.csv", "summary.csv"])
        header, rows = read(out / "runs.csv")
        by_status = sorted(r[header.index("status")][:6] for r in rows)
        assert by_status == ["error:", "error:", "ok", "ok"], rows
        assert sorted(column(out / "runs.csv", "reference")) == ["2", "2", reference_file.name,
                                                                 reference_file.name]
    assert reference_file.name in column(out / "summary.csv", "value")


def test_benchmark(tmp_path):
    out = tmp_path / "benchmark"
    fwmav("benchmark", "--scenarios", "2", "--out", str(out), "--no-plots", "--dist", str(DIST))
    every_csv(out, ["scenarios.csv", "runs.csv", "summary.csv", "pairs.csv", "steps.csv",
                    "steps/identified/runs.csv", "steps/physics/runs.csv"])
