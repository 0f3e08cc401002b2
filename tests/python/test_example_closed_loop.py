"""examples/python/closed_loop.py, the README's FMPy example, flies the packaged FMUs as the
built-in master does: its RMSE equals `fwmav paper`'s for the same run, and it writes the run
as a CSV and an SVG plot where it is told to. Its RMSE is scored on the two FMUs' outputs alone
(the controller's `reference_value` and the plant's `altitude`, both the value at t_k), so a
row of the README's table reproduces from them; before `reference_value` was the reference at
the end of the step, it was r(t_{k-1}) next to z(t_k), and it did not.
"""

from __future__ import annotations

import csv
import re
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
EXAMPLE = REPO / "examples" / "python" / "closed_loop.py"
# The square reference on the physics plant, for 20 s: short, and the controllers differ on it.
REFERENCE, DURATION = 3, 20.0


def example(tmp_path: Path, *args: str, reference: int = REFERENCE,
            duration: float = DURATION) -> tuple[float, Path, Path]:
    plot, table = tmp_path / "loop.svg", tmp_path / "loop.csv"
    proc = subprocess.run([sys.executable, str(EXAMPLE), "--reference", str(reference),
                           "--duration", str(duration), "--plot", str(plot), "--csv", str(table),
                           *args], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    line = next(x for x in proc.stdout.splitlines() if x.startswith("rmse,"))
    return float(line.split(",")[1]), plot, table


def paper_row(fwmav: Path, tmp_path: Path, law: str, plumbing: str,
              reference: int = REFERENCE, duration: float = DURATION) -> dict[str, str]:
    out = tmp_path / "paper"
    proc = subprocess.run([str(fwmav), "paper", "--reference", str(reference), "--plant",
                           "physics", "--law", law, "--plumbing", plumbing, "--seeds", "1",
                           "--duration", str(duration), "--no-plots", "--out", str(out)],
                          cwd=REPO, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stderr
    with open(out / "rmse.csv", newline="") as f:
        (row,) = list(csv.DictReader(f))
    return row


def readme_figure(label: str, plant: str, law: str) -> float:
    """The README's Quick start cell of a row of the shared-plumbing table."""
    text = (REPO / "README.md").read_text()
    shared = text[text.index("shared plumbing: RMSE"):text.index("plain plumbing: RMSE")]
    header = next(line for line in shared.splitlines() if line.startswith("reference "))
    line = next(line for line in shared.splitlines() if line.startswith(label) and plant in line)
    cells = re.findall(r"(\d+\.\d+) \(\d+\.\d+\)", line)
    laws = re.split(r"\s{2,}", header.split("plant", 1)[1].strip())
    return float(cells[laws.index(law)])


@pytest.mark.parametrize("law, plumbing, codes", [
    ("adaptive_fuzzy", "shared", []),  # the example's defaults
    ("pid", "plain", ["--law", "1", "--plumbing", "0"]),
])
def test_the_example_flies_the_run_fwmav_paper_flies(fwmav, tmp_path, law, plumbing, codes):
    rmse, plot, table = example(tmp_path, *codes)
    # The same run, summed in the same order: equal to the last bit (measured at commit 1fef7a3).
    assert rmse == float(paper_row(fwmav, tmp_path, law, plumbing)["rmse"])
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


def test_a_readme_row_reproduces_from_the_two_outputs(fwmav, tmp_path):
    # 5u(t)+5u(t-20) (the controller's reference 5) for the paper's 40 s, everything else at
    # the example's defaults (adaptive fuzzy, shared plumbing, the physics plant).
    rmse, _, _ = example(tmp_path, reference=5, duration=40.0)
    row = paper_row(fwmav, tmp_path, "adaptive_fuzzy", "shared", reference=5, duration=40.0)
    assert row["reference"] == "step 5u(t)+5u(t-20)"
    assert rmse == float(row["rmse"])
    assert round(rmse, 4) == readme_figure(row["reference"], "physics", "adaptive fuzzy")


def test_the_example_refuses_a_reference_it_cannot_fly(tmp_path):
    proc = subprocess.run([sys.executable, str(EXAMPLE), "--reference", "0"], cwd=tmp_path,
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2 and "--reference must be 1..6" in proc.stderr
