"""examples/python/closed_loop.py, the README's FMPy example, flies the packaged FMUs as the
built-in master does: its RMSE equals `fwmav paper`'s for the same run, and it writes the run
as a CSV and an SVG plot where it is told to.
"""

from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
EXAMPLE = REPO / "examples" / "python" / "closed_loop.py"
# The square reference on the physics plant, for 20 s: short, and the controllers differ on it.
REFERENCE, DURATION = 3, 20.0


def example(tmp_path: Path, *args: str) -> tuple[float, Path, Path]:
    plot, table = tmp_path / "loop.svg", tmp_path / "loop.csv"
    proc = subprocess.run([sys.executable, str(EXAMPLE), "--reference", str(REFERENCE),
                           "--duration", str(DURATION), "--plot", str(plot), "--csv", str(table),
                           *args], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    line = next(x for x in proc.stdout.splitlines() if x.startswith("rmse,"))
    return float(line.split(",")[1]), plot, table


def paper_rmse(fwmav: Path, tmp_path: Path, law: str, plumbing: str) -> float:
    out = tmp_path / "paper"
    proc = subprocess.run([str(fwmav), "paper", "--reference", str(REFERENCE), "--plant",
                           "physics", "--law", law, "--plumbing", plumbing, "--seeds", "1",
                           "--duration", str(DURATION), "--no-plots", "--out", str(out)],
                          cwd=REPO, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stderr
    with open(out / "rmse.csv", newline="") as f:
        (row,) = list(csv.DictReader(f))
    return float(row["rmse"])


@pytest.mark.parametrize("law, plumbing, codes", [
    ("adaptive_fuzzy", "shared", []),  # the example's defaults
    ("pid", "plain", ["--law", "1", "--plumbing", "0"]),
])
def test_the_example_flies_the_run_fwmav_paper_flies(fwmav, tmp_path, law, plumbing, codes):
    rmse, plot, table = example(tmp_path, *codes)
    # The same run, summed in the same order: equal to the last bit (measured at commit 1fef7a3).
    assert rmse == paper_rmse(fwmav, tmp_path, law, plumbing)
    with open(table, newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == round(DURATION / 0.01)
    assert [float(rows[k]["t"]) for k in (0, 1, -1)] == [0.0, 0.01, DURATION - 0.01]
    # The square reference steps between +1 m and -1 m every 5 s, and the loop follows it: it
    # ends 1.5 mm (adaptive fuzzy) and 3.2 mm (PID) off (measured at commit 1fef7a3).
    assert {float(r["reference"]) for r in rows} == {1.0, -1.0}
    assert abs(float(rows[-1]["altitude"]) - float(rows[-1]["reference"])) < 0.01
    svg = plot.read_text()
    assert svg.startswith("<svg") and svg.count("<polyline") == 2


def test_the_example_refuses_a_reference_it_cannot_fly(tmp_path):
    proc = subprocess.run([sys.executable, str(EXAMPLE), "--reference", "0"], cwd=tmp_path,
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2 and "--reference must be 1..6" in proc.stderr
