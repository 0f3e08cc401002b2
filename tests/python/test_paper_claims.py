"""What the paper table claims, asserted as properties of a fresh `fwmav paper` run.

test_readme.py keeps the README's copy of the table equal to what the command prints, and
FWMAV_BLESS=1 rewrites that copy. Nothing here is blessed: the claims are written below, as
README.md ("Quick start") and docs/results.md ("The paper's table") state them, and each is
checked on the run of the `paper` fixture (conftest.py), so a change that loses one fails
whatever the README says.

- Who wins where: for each comparison the command summarises, the references on which one
  law is below or above the other by more than the larger seed spread, counted here from
  rmse.csv. The command's own summary lines must say the same.
- The metric: each rmse.csv figure is the RMS of reference - altitude over its runs/*.csv.
- Doing nothing: every reference is the paper's, as defined here from its Table 2, so hovering
  at 0 m scores RMS(r): exactly 1/sqrt(2) m on the 1 m, 1 Hz sine. Every law beats that on
  the other five references.
- A climb-limited bang-bang bound: the plant flown open loop from the same trim with all four
  wings at +90 deg (full up) and at -90 deg (full down) brackets every altitude a law can
  reach at each instant. Every run's altitude stays in that band, so its RMSE is at least the
  RMS distance of the reference from the band.
- "Four of the six references are decided by the climb": on them every law is within a few
  per cent of the bang-bang bound of a vehicle that starts each step at rest where it is.
"""

from __future__ import annotations

import csv
import math
import re
from pathlib import Path

import numpy as np
import pytest

from fmuutil import STEP, close, load_fmu, new_slave

REPO = Path(__file__).resolve().parents[2]
DIST = REPO / "dist"
DURATION = 40.0  # s, `fwmav paper`'s default run length
PLANTS = {"physics": 0, "identified": 1}  # the plant FMU's `model`
LABELS = {"pid": "PID", "adaptive_fuzzy": "adaptive fuzzy", "fixed_fuzzy": "fixed fuzzy",
          "adrc": "ADRC", "paper_fuzzy": "paper fuzzy"}


def step(t, time, before, after):
    return np.where(t < time, before, after)


# The paper's Table 2 references by the names the command prints, from their definitions (not
# from the controller's reference generator, which the runs are checked against).
REFERENCES = {
    "constant 10 m": lambda t: np.full_like(t, 10.0),
    "sine 1 m, 1 Hz": lambda t: np.sin(2 * np.pi * t),
    "square 1 m, 0.1 Hz": lambda t: np.where((0.1 * t) % 1.0 < 0.5, 1.0, -1.0),
    "step 10u(t-20)": lambda t: step(t, 20.0, 0.0, 10.0),
    "step 5u(t)+5u(t-20)": lambda t: step(t, 20.0, 5.0, 10.0),
    "step -5u(t)+10u(t-20)": lambda t: step(t, 20.0, -5.0, 5.0),
}
SINE, STEP6 = "sine 1 m, 1 Hz", "step -5u(t)+10u(t-20)"
# The references decided by the climb (docs/results.md: "every law climbs a 10 m step at full
# amplitude"), and how far above the bang-bang bound each may be: its excess over the bound,
# worst law of both plants (measured at commit 1fef7a3), times about 3.
CLIMB_DECIDED = {
    "constant 10 m": 0.02,  # measured 0.73 % (paper fuzzy on the identified plant)
    "step 10u(t-20)": 0.02,  # 0.72 % (paper fuzzy, identified)
    "step 5u(t)+5u(t-20)": 0.06,  # 1.96 % (paper fuzzy, identified)
    "step -5u(t)+10u(t-20)": 0.14,  # 4.62 % (paper fuzzy, identified; 3.62 % on physics)
}
# Every law is above the bound: measured at least 0.41 % above it (PID and fixed fuzzy, physics).

# (plumbing, law, against, plant): (references where `law` is below `against` by more than the
# seed spread, references where it is above); tied on the rest. README "Quick start" and
# docs/results.md, the same on both plants: shared, adaptive fuzzy below PID on 1/6 (the sine),
# below fixed fuzzy on 0/6, below ADRC on 1/6 (the sine), above none of them; plain, the
# paper's law below plain PID on 0/6, above on 2 (the sine and the last step).
CLAIMS = {
    ("shared", "adaptive_fuzzy", "pid", "identified"): ({SINE}, set()),
    ("shared", "adaptive_fuzzy", "pid", "physics"): ({SINE}, set()),
    ("shared", "adaptive_fuzzy", "fixed_fuzzy", "identified"): (set(), set()),
    ("shared", "adaptive_fuzzy", "fixed_fuzzy", "physics"): (set(), set()),
    ("shared", "adaptive_fuzzy", "adrc", "identified"): ({SINE}, set()),
    ("shared", "adaptive_fuzzy", "adrc", "physics"): ({SINE}, set()),
    ("plain", "paper_fuzzy", "pid", "identified"): (set(), {SINE, STEP6}),
    ("plain", "paper_fuzzy", "pid", "physics"): (set(), {SINE, STEP6}),
}
SUMMARY = re.compile(r"^(\w+) plumbing, (\w+) plant: (.+) below (.+) on (\d+)/(\d+) by more than "
                     r"the seed spread, tied on (\d+), above on (\d+)$")


def read_rmse(out: Path) -> dict[tuple[str, str, str, str], tuple[float, float]]:
    """(plant, plumbing, law, reference) -> (RMSE of the shipped gains, seed spread)."""
    with open(out / "rmse.csv", newline="") as f:
        return {(r["plant"], r["plumbing"], r["law"], r["reference"]):
                (float(r["rmse"]), float(r["seed_spread"])) for r in csv.DictReader(f)}


def runs(out: Path):
    """(plant, plumbing, law, reference name, rows) of every runs/*.csv of the shipped gains."""
    names = list(REFERENCES)
    for path in sorted((out / "runs").glob("*.csv")):
        plant, ref, plumbing, law = re.fullmatch(r"(\w+?)_ref(\d)_(plain|shared)_(\w+)",
                                                 path.stem).groups()
        rows = np.loadtxt(path, delimiter=",", skiprows=1)
        yield plant, plumbing, law, names[int(ref) - 1], rows


def verdicts(cells, plumbing, law, against, plant):
    below, above = set(), set()
    for ref in REFERENCES:
        (a, sa), (b, sb) = cells[(plant, plumbing, law, ref)], cells[(plant, plumbing, against, ref)]
        if abs(a - b) > max(sa, sb):
            (below if a < b else above).add(ref)
    return below, above


def test_who_wins_where_is_what_the_readme_and_the_docs_claim(paper):
    stdout, out = paper
    cells = read_rmse(out)
    for (plumbing, law, against, plant), claim in CLAIMS.items():
        got = verdicts(cells, plumbing, law, against, plant)
        assert got == claim, (
            f"{plumbing} plumbing, {plant} plant, {law} against {against}: below on "
            f"{sorted(got[0])}, above on {sorted(got[1])}; README.md and docs/results.md claim "
            f"below on {sorted(claim[0])}, above on {sorted(claim[1])}")
    # The command's summary counts the same way.
    printed = {}
    for line in stdout.splitlines():
        m = SUMMARY.match(line)
        if m:
            plumbing, plant, law, against, below, n, tied, above = m.groups()
            printed[(plumbing, law, against, plant)] = (int(below), int(tied), int(above), int(n))
    by_label = {v: k for k, v in LABELS.items()}
    printed = {(p, by_label[a], by_label[b], plant): v for (p, a, b, plant), v in printed.items()}
    assert set(printed) == set(CLAIMS), sorted(printed)
    for key, (below, above) in CLAIMS.items():
        n = len(REFERENCES)
        assert printed[key] == (len(below), n - len(below) - len(above), len(above), n), key


def test_each_rmse_is_the_rms_error_of_its_run_against_the_papers_reference(paper):
    _, out = paper
    cells = read_rmse(out)
    seen = 0
    for plant, plumbing, law, ref, rows in runs(out):
        t, r, z = rows[:, 0], rows[:, 1], rows[:, 2]
        assert len(t) == round(DURATION / STEP) and np.array_equal(t, np.arange(len(t)) * STEP)
        # The controller's reference is the paper's (measured: equal to the last bit).
        np.testing.assert_allclose(r, REFERENCES[ref](t), rtol=0, atol=1e-12, err_msg=ref)
        rmse = math.sqrt(np.mean((r - z) ** 2))
        assert cells[(plant, plumbing, law, ref)][0] == pytest.approx(rmse, rel=1e-12)
        seen += 1
    assert seen == len(PLANTS) * len(REFERENCES) * 6, seen  # six columns


def test_every_law_beats_doing_nothing_except_on_the_sine(paper):
    _, out = paper
    t = np.arange(round(DURATION / STEP)) * STEP
    nothing = {ref: math.sqrt(np.mean(f(t) ** 2)) for ref, f in REFERENCES.items()}
    # 40 whole periods sampled evenly: the mean of sin^2 is 1/2 exactly.
    assert nothing[SINE] == pytest.approx(1 / math.sqrt(2), abs=1e-12)
    assert nothing["step 5u(t)+5u(t-20)"] == pytest.approx(math.sqrt((25 + 100) / 2), abs=1e-12)
    worst_elsewhere, best_on_sine = 0.0, math.inf
    for (plant, plumbing, law, ref), (rmse, _) in read_rmse(out).items():
        if ref == SINE:
            best_on_sine = min(best_on_sine, rmse / nothing[ref])
        else:
            worst_elsewhere = max(worst_elsewhere, rmse / nothing[ref])
            assert rmse < nothing[ref], (plant, plumbing, law, ref, rmse)
    # Measured: at worst 0.562 of doing nothing (paper fuzzy, square, identified).
    assert worst_elsewhere < 0.75, worst_elsewhere
    # A PIN of a limitation (docs/results.md: the 1 Hz sine asks for about 4 g, which the
    # vehicle does not have): every law scores worse than hovering at 0 m, measured 1.12x
    # (adaptive fuzzy, identified) to 2.10x (ADRC, identified) the 0.707 m checked above. A law
    # that does better shows here; update docs/results.md with it.
    assert best_on_sine > 1.0, best_on_sine


@pytest.fixture(scope="module")
def envelope(tmp_path_factory) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Per plant: the altitude at t_k = k h of the plant alone, from the paper's trim, with all
    four wings held at +90 deg and at -90 deg (the ends of their declared range)."""
    plant = load_fmu(DIST / "FWMAVPlant.fmu", tmp_path_factory.mktemp("plant"))
    controller = load_fmu(DIST / "FWMAVController.fmu", tmp_path_factory.mktemp("controller"))
    hover = float(controller.var("hover_amplitude").start)
    wings = [plant.var(f"amp_{i}").valueReference for i in range(1, 5)]
    assert {float(plant.var(f"amp_{i}").max) for i in range(1, 5)} == {90.0}
    altitude = plant.var("altitude").valueReference
    steps = round(DURATION / STEP)
    out = {}
    for name, model in PLANTS.items():
        bounds = []
        for amplitude in (90.0, -90.0):
            s, log = new_slave(plant, f"{name}_{amplitude}")
            try:
                s.setupExperiment(startTime=0.0)
                s.enterInitializationMode()
                s.setInteger([plant.var("model").valueReference], [model])
                s.setReal([plant.var("amplitude_0").valueReference], [hover])
                s.exitInitializationMode()
                z = []
                for k in range(steps):
                    z.append(s.getReal([altitude])[0])
                    s.setReal(wings, [amplitude] * 4)
                    s.doStep(k * STEP, STEP)
                assert not log.errors(), log.text()
            finally:
                close(s)
            bounds.append(np.array(z))
        out[name] = (bounds[0], bounds[1])
    return out


def test_every_run_stays_in_the_band_full_amplitude_can_reach(paper, envelope):
    """Rigorous for the vertical dynamics: more lift at every instant means higher at every
    instant (the comparison principle; for the identified model it is what it does)."""
    _, out = paper
    cells = read_rmse(out)
    for plant, plumbing, law, ref, rows in runs(out):
        up, down = envelope[plant]
        r, z = rows[:, 1], rows[:, 2]
        name = f"{plant}, {plumbing}/{law}, {ref}"
        # Measured: never outside (the band is touched only at t = 0).
        assert np.all(z <= up + 1e-9) and np.all(z >= down - 1e-9), name
        gap = np.maximum(0.0, np.maximum(r - up, down - r))
        bound = math.sqrt(np.mean(gap ** 2))
        assert cells[(plant, plumbing, law, ref)][0] >= bound, name


def test_four_references_are_decided_by_the_climb(paper, envelope):
    """The bang-bang bound of a vehicle at rest where it is when each step of the reference
    comes (at t = 0 and t = 20 s): after a step up no law is above that altitude plus the
    full-up climb, after a step down none below it plus the full-down fall."""
    _, out = paper
    worst = {}
    for plant, plumbing, law, ref, rows in runs(out):
        if ref not in CLIMB_DECIDED:
            continue
        up, down = envelope[plant]
        r, z = rows[:, 1], rows[:, 2]
        starts = [0] + [k for k in range(1, len(r)) if r[k] != r[k - 1]]
        gap = np.zeros_like(r)
        for i, k in enumerate(starts):
            end = starts[i + 1] if i + 1 < len(starts) else len(r)
            n = end - k
            if r[k] > z[k]:
                gap[k:end] = np.maximum(0.0, r[k:end] - (z[k] + up[:n] - up[0]))
            else:
                gap[k:end] = np.maximum(0.0, (z[k] + down[:n] - down[0]) - r[k:end])
        bound = math.sqrt(np.mean(gap ** 2))
        ratio = math.sqrt(np.mean((r - z) ** 2)) / bound
        name = f"{plant}, {plumbing}/{law}, {ref}"
        assert ratio >= 1.0, f"{name}: RMSE {ratio:.4f}x the bang-bang bound"
        worst[ref] = max(worst.get(ref, 0.0), ratio - 1.0)
    assert set(worst) == set(CLIMB_DECIDED)
    for ref, excess in worst.items():
        assert excess <= CLIMB_DECIDED[ref], f"{ref}: a law is {excess:.2%} above the climb's bound"
