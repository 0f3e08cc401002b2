"""A row of the README's table from the two FMUs' outputs alone: an FMPy loop that reads the
controller's `reference_value` and the plant's `altitude` at the same communication points (each
the value at t_k: the reference at the end of the step, as the altitude) gets `fwmav paper`'s RMSE
for that row, and the README's figure.

Before `reference_value` was the reference at the end of the step, it was r(t_{k-1}) next to
z(t_k), and this RMSE did not reproduce the table.
"""

from __future__ import annotations

import csv
import math
import re
import subprocess
from pathlib import Path

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

REPO = Path(__file__).resolve().parents[2]
BINARY = REPO / "target" / "release" / "fwmav"
DIST = REPO / "dist"
H, DURATION = 0.01, 40.0
# The row: 5u(t)+5u(t-20) (the controller's reference 5) on the physics plant, the default law
# (adaptive fuzzy) on the default plumbing (shared): everything but the reference at its default.
REFERENCE, LABEL, PLANT, LAW, PLUMBING = 5, "step 5u(t)+5u(t-20)", "physics", "adaptive_fuzzy", "shared"


def load(path: Path, unpack: Path, **starts: int):
    md = read_model_description(str(path))
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(path), str(unpack)),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName=path.stem)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    for name, value in starts.items():
        fmu.setInteger([vr[name]], [value])
    fmu.exitInitializationMode()
    return fmu, vr


def outputs_rmse(tmp_path: Path) -> float:
    plant, pv = load(DIST / "FWMAVPlant.fmu", tmp_path / "plant")
    ctl, cv = load(DIST / "FWMAVController.fmu", tmp_path / "controller", reference=REFERENCE)
    sensors = ["altitude", "roll", "pitch", "w_bx", "w_by", "w_bz"]
    amps = ["amp_1", "amp_2", "amp_3", "amp_4"]
    squares = []
    for k in range(round(DURATION / H)):
        y, u = plant.getReal([pv[n] for n in sensors]), ctl.getReal([cv[n] for n in amps])
        [r] = ctl.getReal([cv["reference_value"]])
        squares.append((r - y[0]) ** 2)  # both at t_k
        ctl.setReal([cv[n] for n in sensors], y)
        plant.setReal([pv[n] for n in amps], u)
        ctl.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
        plant.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
    for fmu in (ctl, plant):
        fmu.terminate()
        fmu.freeInstance()
    return math.sqrt(sum(squares) / len(squares))  # summed in order, as src/closed_loop.rs sums


def paper_rmse(tmp_path: Path) -> float:
    if not BINARY.is_file():
        pytest.skip(f"{BINARY.relative_to(REPO)} is missing: run `cargo build --release` first")
    out = tmp_path / "paper"
    cmd = [str(BINARY), "paper", "--reference", str(REFERENCE), "--plant", PLANT, "--law", LAW,
           "--plumbing", PLUMBING, "--seeds", "1", "--no-plots", "--out", str(out)]
    proc = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stderr
    with open(out / "rmse.csv", newline="") as f:
        (row,) = list(csv.DictReader(f))
    assert (row["reference"], row["plant"], row["plumbing"], row["law"]) == (LABEL, PLANT, PLUMBING, LAW)
    return float(row["rmse"])


def readme_figure() -> float:
    """The README's Quick start cell of the row (the shared table's adaptive fuzzy column)."""
    text = (REPO / "README.md").read_text()
    shared = text[text.index("shared plumbing: RMSE"):text.index("plain plumbing: RMSE")]
    header = next(line for line in shared.splitlines() if line.startswith("reference "))
    line = next(line for line in shared.splitlines() if line.startswith(LABEL) and PLANT in line)
    cells = re.findall(r"(\d+\.\d+) \(\d+\.\d+\)", line)
    laws = re.split(r"\s{2,}", header.split("plant", 1)[1].strip())
    return float(cells[laws.index("adaptive fuzzy")])


def test_the_rmse_of_the_two_outputs_is_the_table_s(tmp_path):
    ours = outputs_rmse(tmp_path)
    assert ours == pytest.approx(paper_rmse(tmp_path), rel=1e-12)
    assert round(ours, 4) == readme_figure(), (ours, readme_figure())
