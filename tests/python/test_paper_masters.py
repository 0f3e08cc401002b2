"""The paper's experiment (reference 5, 20 s, physics plant) through four masters, compared row by row.

The Rust built-in master (`target/release/fwmav paper`, which first rebuilds the FMU libraries and
repackages dist/ when they are stale) is the reference; scripts/paper_masters.py runs the same
experiment through FMPy, libcosim and FMPy's simulate_ssp. Measured at commit 1fef7a3 (max abs
difference to the Rust run over the 2000 rows, for the three controllers below), and asserted
at about 3x that, or exactly where it is 0:

fmpy   The Rust master's protocol: bit-identical, 0.0 on every column. Asserted exact.
cosim  The same Jacobi coupling, first step included (libcosim transfers the outputs after
       exitInitializationMode), but libcosim's times are integer nanoseconds converted to seconds:
       fmi2DoStep gets t_k = k*1e7/1e9 and h_k = t_{k+1} - t_k (0.009999999999999787, ...) instead
       of k*0.01 and 0.01. Altitude 1.4e-14 (PID), 8.0e-15 (adaptive fuzzy), 2.7e-15 (the paper's
       law), asserted to 5e-14; reference 0, asserted exact; and exactly the FMPy loop fed
       libcosim's times.
ssp    Jacobi too, but every connector starts at 0.0: the plant's first 0.01 s runs with
       amp_1..4 = 0 (the controller's with altitude etc. = 0, as they are anyway), and time is
       accumulated (t += h). The lost lift delays the climb: altitude 0.067..0.068 m off around
       t = 1.2..1.4 s for each controller, asserted within 0.1 m, decaying to 2.8e-4 m (the
       paper's law; 2e-8 PID) on the last row, asserted within 8e-4 m; RMSE 0.0059..0.0060 m
       higher (measured at the commit that moved reference_value to the end of the step: row 0
       holds the connectors' initial 0.0, the reference's too, as simulate_ssp never reads
       r(0)), asserted within 0.018 m; reference identical from row 1 on, asserted exact.
       Exactly the FMPy loop with zero first inputs and accumulated time.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from fmuutil import LogCapture

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "scripts"))
import paper_masters as pm  # noqa: E402

REFERENCE, PLANT, DURATION = 5, "physics", 20.0
# (law, plumbing): the shared plumbing's PID and adaptive fuzzy law, and the paper's law.
CONTROLLERS = [("pid", "shared"), ("adaptive_fuzzy", "shared"), ("paper_fuzzy", "plain")]


def experiment(controller: tuple[str, str]) -> pm.Experiment:
    law, plumbing = controller
    return pm.Experiment(reference=REFERENCE, law=law, plumbing=plumbing, plant=PLANT,
                         duration=DURATION)


@pytest.fixture(scope="module")
def rust_runs(fwmav, tmp_path_factory) -> dict[str, np.ndarray]:
    """The Rust master's runs/<plant>_ref5_<plumbing>_<law>.csv of the shipped gains (one call)."""
    out = tmp_path_factory.mktemp("rust_paper")
    cmd = [str(fwmav), "paper", "--reference", str(REFERENCE), "--plant", PLANT,
           "--duration", str(DURATION), "--seeds", "1", "--no-plots", "--out", str(out),
           "--dist", str(pm.DIST)]
    proc = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, f"{' '.join(cmd)} failed:\n{proc.stdout}\n{proc.stderr}"
    runs = {}
    for c in CONTROLLERS:
        law, plumbing = c
        rows = np.loadtxt(out / "runs" / f"{PLANT}_ref{REFERENCE}_{plumbing}_{law}.csv",
                          delimiter=",", skiprows=1)
        assert rows.shape == (experiment(c).steps, len(pm.COLUMNS)), rows.shape
        runs[c] = rows
    return runs


def max_abs(a: np.ndarray, b: np.ndarray, column: str) -> tuple[float, float]:
    """Largest |a - b| in a column and the time at which it occurs."""
    j = pm.COLUMNS.index(column)
    d = np.abs(a[:, j] - b[:, j])
    k = int(np.argmax(d))
    return float(d[k]), float(a[k, 0])


def assert_close(ours, rust, column, tol, master):
    err, t = max_abs(ours, rust, column)
    assert err <= tol, f"{master}: {column} differs from the Rust master by {err:.3g} at t = {t} (> {tol})"


@pytest.mark.parametrize("controller", CONTROLLERS, ids=lambda c: "/".join(c))
def test_fmpy_loop_matches_rust(rust_runs, controller):
    logs = [LogCapture(), LogCapture()]
    ours = pm.run_fmpy(experiment(controller), callbacks=[log.callbacks for log in logs])
    assert ours.shape == rust_runs[controller].shape
    for column in pm.COLUMNS:
        assert_close(ours, rust_runs[controller], column, 0.0, "FMPy loop")
    for log in logs:
        assert not log.errors(), log.text()


@pytest.mark.parametrize("controller", CONTROLLERS, ids=lambda c: "/".join(c))
def test_libcosim_matches_rust(rust_runs, controller):
    ours = pm.run_cosim(experiment(controller))
    rust = rust_runs[controller]
    assert ours.shape == rust.shape
    assert_close(ours, rust, "altitude", 5e-14, "libcosim")
    assert_close(ours, rust, "reference", 0.0, "libcosim")
    # The whole difference is libcosim's nanosecond times: the FMPy loop fed them is the same run.
    same = pm.run_fmpy(experiment(controller), times="ns")
    for column in pm.COLUMNS:
        assert_close(ours, same, column, 0.0, "libcosim vs the FMPy loop on libcosim's times")


@pytest.mark.parametrize("controller", CONTROLLERS, ids=lambda c: "/".join(c))
def test_simulate_ssp_close_to_rust(rust_runs, controller):
    ours = pm.run_ssp(experiment(controller))
    rust = rust_runs[controller]
    assert ours.shape == rust.shape
    # Row 0 of simulate_ssp holds its connectors' initial 0.0: it never reads r(0).
    assert_close(ours[1:], rust[1:], "reference", 0.0, "simulate_ssp")
    assert_close(ours, rust, "altitude", 0.1, "simulate_ssp")
    assert abs(ours[-1, 2] - rust[-1, 2]) <= 8e-4, "simulate_ssp: the first-step difference did not decay"
    assert abs(pm.rmse(ours) - pm.rmse(rust)) <= 0.018, (pm.rmse(ours), pm.rmse(rust))
    # The difference is the first step's zero inputs (and accumulated time): the FMPy loop doing
    # the same is the same run from t = h on (row 0 of simulate_ssp holds its initial 0.0).
    same = pm.run_fmpy(experiment(controller), times="accumulated", zero_first_inputs=True)
    for column in pm.COLUMNS:
        assert_close(ours[1:], same[1:], column, 0.0, "simulate_ssp vs the FMPy loop doing the same")


def test_simulate_ssp_sees_exactly_the_declared_connections():
    """FMPy 0.3.32's get_connections wires an unconnected input to the source of the previous
    input's connection; AltitudeLoop.ssp declares only connected connectors, so what FMPy
    connects is what the SSD declares: the 10 same-named pairs."""
    from fmpy.ssp.simulation import add_path, get_connections
    from fmpy.ssp.ssd import read_ssd

    ssd = read_ssd(str(pm.DIST / "AltitudeLoop.ssp"))
    add_path(ssd.system)
    seen = {(a.path, b.path) for a, b in get_connections(ssd.system)}
    declared = {(f"{c.startElement}.{c.startConnector}", f"{c.endElement}.{c.endConnector}")
                for c in ssd.system.connections}
    assert len(declared) == 10, sorted(declared)
    assert seen == declared, sorted(seen ^ declared)
