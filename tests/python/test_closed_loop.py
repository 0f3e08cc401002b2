"""A closed loop with FWMAVPlant.fmu in FMPy holds 3 m with every law on every plumbing.

The FMPy loop of scripts/paper_masters.py (the Rust master's protocol) runs the plant and the
controller for 30 s from rest at 0 m in hover trim, controller reference 1 (constant) with
ref_level = 3 m. Measured on the FMUs of 2026-12-13 01:30:

plant       algorithm        max |z - 3 m| (last 10 s)   peak     max |roll|, |pitch| (whole run)
physics     adaptive fuzzy   0.0016 m                    3.16 m   0 (the physics plant stays level)
physics     PID              0.0002 m                    3.05 m   0
physics     fixed fuzzy      < 1e-4 m                    3.09 m   0
identified  adaptive fuzzy   0.0016 m                    3.12 m   4.4e-5, 1.4e-4 rad
identified  PID              0.0008 m                    3.06 m   4.2e-5, 9.9e-5 rad
identified  fixed fuzzy      < 1e-4 m                    3.31 m   3.9e-5, 9.9e-5 rad

The identified model is fitted at rest at the physics hover trim (`fwmav identify`,
model.rest_at_trim), so every law holds it as it holds the physics plant.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from fmuutil import LogCapture

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "scripts"))
import paper_masters as pm  # noqa: E402

LEVEL, DURATION, HOLD = 3.0, 30.0, 10.0  # m, s, s: the last HOLD seconds must stay near LEVEL
ALTITUDE_TOL = 0.2  # m
ATTITUDE_TOL = 0.01  # rad, |roll| and |pitch| over the whole run


@pytest.mark.parametrize("plumbing", pm.PLUMBINGS)
@pytest.mark.parametrize("law", pm.LAWS)
@pytest.mark.parametrize("plant", ["physics", "identified"])
def test_holds_3_m(plant, law, plumbing):
    algorithm = f"{law}/{plumbing}"
    exp = pm.Experiment(reference=1, law=law, plumbing=plumbing, plant=plant, duration=DURATION,
                        controller_params={"ref_level": LEVEL})
    logs = [LogCapture(), LogCapture()]
    rows = pm.run_fmpy(exp, callbacks=[log.callbacks for log in logs])
    for log in logs:
        assert not log.errors(), log.text()
    assert np.all(np.isfinite(rows)), "the closed loop produced non-finite values"
    t, ref, z = rows[:, 0], rows[:, 1], rows[:, 2]
    assert np.all(ref == LEVEL), f"reference_value is not ref_level = {LEVEL}: {np.unique(ref)[:5]}"

    last = t >= DURATION - HOLD - 1e-9
    err = np.abs(z[last] - LEVEL)
    k = int(np.argmax(err))
    assert err[k] <= ALTITUDE_TOL, (
        f"{plant} plant, {algorithm}: altitude {z[last][k]:.3f} m at t = {t[last][k]:.2f} s, "
        f"more than {ALTITUDE_TOL} m from {LEVEL} m in the last {HOLD} s")
    for name, j in (("roll", 7), ("pitch", 8)):
        worst = float(np.max(np.abs(rows[:, j])))
        assert worst <= ATTITUDE_TOL, f"{plant} plant, {algorithm}: |{name}| reaches {worst:.3g} rad"
