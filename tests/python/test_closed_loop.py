"""A closed loop with FWMAVPlant.fmu in FMPy holds 3 m with every law on every plumbing.

The FMPy loop of scripts/paper_masters.py (the Rust master's protocol) runs the plant and the
controller for 30 s from rest at 0 m in hover trim, controller reference 1 (constant) with
ref_level = 3 m. Each law may be up to 3x as far from 3 m over the last 10 s as it was when
measured (MEASURED: physics at commit 1fef7a3, identified on the model of
examples/identify/products.toml, shipped since 2026-12-24), and no less than 1 um where its hold
is exact to rounding. The physics plant stays exactly level (equal amplitudes on a symmetric
vehicle); the identified model's roll and pitch may be up to 3x what they were (at most 4.12e-4
and 6.36e-4 rad: its attitude is modelled, and its fitted rate models leak a little).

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
# max |z - 3 m| over the last 10 s, m
MEASURED = {
    ("physics", "adaptive_fuzzy", "plain"): 5.05e-3,
    ("physics", "adaptive_fuzzy", "shared"): 1.51e-4,
    ("physics", "pid", "plain"): 1.25e-3,
    ("physics", "pid", "shared"): 2.19e-7,
    ("physics", "fixed_fuzzy", "plain"): 1.95e-13,
    ("physics", "fixed_fuzzy", "shared"): 9.28e-5,
    ("physics", "adrc", "plain"): 1.13e-11,
    ("physics", "adrc", "shared"): 8.28e-6,
    ("physics", "paper_fuzzy", "plain"): 1.53e-2,  # it hunts (docs/results.md)
    ("physics", "paper_fuzzy", "shared"): 3.15e-3,
    ("identified", "adaptive_fuzzy", "plain"): 8.64e-4,
    ("identified", "adaptive_fuzzy", "shared"): 9.88e-5,
    ("identified", "pid", "plain"): 1.31e-3,
    ("identified", "pid", "shared"): 2.27e-7,
    ("identified", "fixed_fuzzy", "plain"): 4.0e-14,
    ("identified", "fixed_fuzzy", "shared"): 6.56e-5,
    ("identified", "adrc", "plain"): 2.37e-11,
    ("identified", "adrc", "shared"): 7.69e-6,
    ("identified", "paper_fuzzy", "plain"): 1.53e-2,
    ("identified", "paper_fuzzy", "shared"): 3.04e-3,
}
GROWTH, FLOOR = 3.0, 1e-6  # the tolerance: GROWTH x MEASURED, at least FLOOR m
# max |roll|, |pitch| over the whole run on the identified model, rad: 3x the worst law's
ATTITUDE_TOL = {"physics": (0.0, 0.0), "identified": (3 * 4.12e-4, 3 * 6.36e-4)}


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
    tolerance = max(GROWTH * MEASURED[(plant, law, plumbing)], FLOOR)
    assert err[k] <= tolerance, (
        f"{plant} plant, {algorithm}: altitude {z[last][k]:.6f} m at t = {t[last][k]:.2f} s, "
        f"more than {tolerance:.3g} m from {LEVEL} m in the last {HOLD} s")
    for (name, j), limit in zip((("roll", 7), ("pitch", 8)), ATTITUDE_TOL[plant]):
        worst = float(np.max(np.abs(rows[:, j])))
        assert worst <= limit, f"{plant} plant, {algorithm}: |{name}| reaches {worst:.3g} rad"
