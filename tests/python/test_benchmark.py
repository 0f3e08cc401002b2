"""`fwmav benchmark` on a few scenarios: its files have the columns the docs promise, parse as
RFC 4180 CSV, and its statistics are what scipy and numpy compute from its own runs.csv.

- pairs.csv: wins, losses and ties per scenario (a difference within the larger seed spread is
  a tie, a failed run loses), and the paired two-sided Wilcoxon p-value, equal to
  scipy.stats.wilcoxon on the same pairs (exact for at most 50 untied non-zero differences,
  asymptotic otherwise, as `fwmav` chooses; a failure's cost is +inf).
- summary.csv: the mean cost and its 95 % percentile bootstrap interval, equal to the same
  resampling redone here with the generator `fwmav` uses (SplitMix64), and close to
  scipy.stats.bootstrap's interval (a different random stream: within 15 % of its width).
- The pairs docs/results.md reports over the full 200 scenarios bound those of the first few:
  `--scenarios N` flies the first N of them (each scenario is drawn from its own seed,
  scenarios::generate), so no pair has more wins here than there, a pair documented with no
  win has none here, and no run fails (none of the 16 000 did).
"""

from __future__ import annotations

import csv
import math
import re
import subprocess
from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

REPO = Path(__file__).resolve().parents[2]
SCENARIOS = 6

SUMMARY_COLUMNS = ["plant", "plumbing", "law", "scenarios", "mean_cost", "ci95_low", "ci95_high",
                   "failures", "mean_overshoot", "median_settling_time", "median_command_tv"]
PAIR_COLUMNS = ["plant", "plumbing", "law_a", "law_b", "wins_a", "wins_b", "ties", "wilcoxon_p"]
LAWS = ["adaptive_fuzzy", "pid", "fixed_fuzzy", "adrc", "paper_fuzzy"]
PLUMBINGS = ["plain", "shared"]
PLANTS = {"1": "identified", "0": "physics"}
# docs/results.md, "The pairs that decide the targets" (200 scenarios per plant, seed 2026):
# (plant, plumbing, law_a, law_b) -> (wins_a, wins_b, ties).
DOCUMENTED_PAIRS = {
    ("identified", "shared", "adaptive_fuzzy", "pid"): (0, 2, 198),
    ("identified", "shared", "adaptive_fuzzy", "fixed_fuzzy"): (4, 0, 196),
    ("identified", "shared", "adaptive_fuzzy", "adrc"): (17, 0, 183),
    ("identified", "shared", "adaptive_fuzzy", "paper_fuzzy"): (117, 0, 83),
    ("physics", "shared", "adaptive_fuzzy", "pid"): (0, 9, 191),
    ("physics", "shared", "adaptive_fuzzy", "fixed_fuzzy"): (0, 2, 198),
    ("physics", "shared", "adaptive_fuzzy", "adrc"): (21, 7, 172),
    ("physics", "shared", "adaptive_fuzzy", "paper_fuzzy"): (112, 0, 88),
    ("identified", "plain", "paper_fuzzy", "pid"): (21, 0, 179),
    ("physics", "plain", "paper_fuzzy", "pid"): (24, 3, 173),
    ("identified", "plain", "adaptive_fuzzy", "pid"): (12, 12, 176),
    ("physics", "plain", "adaptive_fuzzy", "pid"): (13, 15, 172),
}
DOCUMENTED_SCENARIOS = 200
PAIR_ROW = re.compile(r"^\| (identified|physics) \| (plain|shared) \| (\w+) vs (\w+) \| (\d+) \| (\d+) \| "
                      r"(\d+) \| [^|]+ \|$", re.M)
BOOTSTRAP_RESAMPLES = 4000
EXACT_MAX = 50
MASK = (1 << 64) - 1


class SplitMix64:
    """fuzzy::SplitMix64, bit for bit."""

    def __init__(self, seed: int):
        self.state = seed & MASK

    def next_u64(self) -> int:
        self.state = (self.state + 0x9E3779B97F4A7C15) & MASK
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
        return z ^ (z >> 31)

    def below(self, n: int) -> int:
        return self.next_u64() % n


def read(path: Path) -> tuple[list[str], list[dict[str, str]]]:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    assert all(len(r) == len(header) for r in body), f"{path.name}: ragged rows"
    return header, [dict(zip(header, r)) for r in body]


@pytest.fixture(scope="module")
def bench(fwmav, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("benchmark")
    cmd = [str(fwmav), "benchmark", "--scenarios", str(SCENARIOS), "--out", str(out),
           "--no-plots", "--no-steps", "--dist", str(REPO / "dist")]
    proc = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, f"{' '.join(cmd)} failed:\n{proc.stdout}\n{proc.stderr}"
    return out


def costs(bench: Path):
    """(plant, plumbing, law) -> scenario -> {rank: rmse or inf}."""
    _, runs = read(bench / "runs.csv")
    out: dict = defaultdict(lambda: defaultdict(dict))
    for r in runs:
        key = (PLANTS[r["plant.model"].split(".")[0]], r["plumbing"], r["law"])
        ok = r["status"] == "ok" and math.isfinite(float(r["rmse"] or "nan"))
        out[key][int(float(r["scenario"]))][int(float(r["gains_rank"]))] = (
            float(r["rmse"]) if ok else math.inf)
    return out


def test_the_files_have_the_documented_columns(bench):
    header, summary = read(bench / "summary.csv")
    assert header == SUMMARY_COLUMNS
    assert len(summary) == len(PLANTS) * len(PLUMBINGS) * len(LAWS)
    for row in summary:
        assert row["law"] in LAWS and row["plumbing"] in PLUMBINGS
        assert row["plant"] in PLANTS.values()
        assert int(row["scenarios"]) == SCENARIOS
    header, pairs = read(bench / "pairs.csv")
    assert header == PAIR_COLUMNS
    assert len(pairs) == len(PLANTS) * len(PLUMBINGS) * len(LAWS) * (len(LAWS) - 1) // 2
    for row in pairs:
        assert int(row["wins_a"]) + int(row["wins_b"]) + int(row["ties"]) == SCENARIOS
    header, scenarios = read(bench / "scenarios.csv")
    assert len(scenarios) == SCENARIOS and header[0] == "scenario"


def test_pairs_are_scipys_wilcoxon_and_the_seed_spread_rule(bench):
    c = costs(bench)
    _, pairs = read(bench / "pairs.csv")
    checked = 0
    for row in pairs:
        a = c[(row["plant"], row["plumbing"], row["law_a"])]
        b = c[(row["plant"], row["plumbing"], row["law_b"])]
        scenarios = sorted(set(a) & set(b))
        wins = [0, 0, 0]
        for s in scenarios:
            (ca, cb) = (a[s][0], b[s][0])
            spread = max(
                *(max(v for v in x[s].values() if math.isfinite(v))
                  - min(v for v in x[s].values() if math.isfinite(v))
                  if sum(math.isfinite(v) for v in x[s].values()) > 1 else 0.0
                  for x in (a, b)))
            if not math.isfinite(ca) and not math.isfinite(cb):
                wins[2] += 1
            elif not math.isfinite(ca):
                wins[1] += 1
            elif not math.isfinite(cb):
                wins[0] += 1
            elif abs(ca - cb) <= spread:
                wins[2] += 1
            else:
                wins[0 if ca < cb else 1] += 1
        assert [int(row["wins_a"]), int(row["wins_b"]), int(row["ties"])] == wins, row
        x = np.array([a[s][0] for s in scenarios])
        y = np.array([b[s][0] for s in scenarios])
        both_failed = ~np.isfinite(x) & ~np.isfinite(y)
        x, y = x[~both_failed], y[~both_failed]
        d = x - y
        nonzero = d[d != 0]
        if len(nonzero) == 0:
            assert row["wilcoxon_p"] == "", row
            continue
        _, tie_counts = np.unique(np.abs(nonzero), return_counts=True)
        method = "exact" if len(nonzero) <= EXACT_MAX and np.all(tie_counts == 1) else "asymptotic"
        want = stats.wilcoxon(nonzero, method=method).pvalue
        assert float(row["wilcoxon_p"]) == pytest.approx(want, rel=1e-9, abs=1e-15), (row, method)
        checked += 1
    assert checked > 0


def bootstrap(x: list[float], seed: int) -> tuple[float, float]:
    rng = SplitMix64(seed)
    n = len(x)
    means = []
    for _ in range(BOOTSTRAP_RESAMPLES):
        total = 0.0
        for _ in range(n):
            total += x[rng.below(n)]
        means.append(total / n)
    means = np.array(means)
    return float(np.quantile(means, 0.025)), float(np.quantile(means, 0.975))


def test_summary_means_and_bootstrap_intervals(bench):
    c = costs(bench)
    _, summary = read(bench / "summary.csv")
    for i, row in enumerate(summary):
        per = c[(row["plant"], row["plumbing"], row["law"])]
        shipped = [per[s][0] for s in sorted(per)]
        ok = [v for v in shipped if math.isfinite(v)]
        assert int(row["failures"]) == len(shipped) - len(ok)
        if not ok:
            assert row["mean_cost"] == ""
            continue
        assert float(row["mean_cost"]) == pytest.approx(np.mean(ok), rel=1e-12)
        lo, hi = bootstrap(ok, 0xB007 + i)
        assert float(row["ci95_low"]) == pytest.approx(lo, rel=1e-12), row
        assert float(row["ci95_high"]) == pytest.approx(hi, rel=1e-12), row
        assert lo <= np.mean(ok) <= hi
        if len(set(ok)) > 1:
            ref = stats.bootstrap((np.array(ok),), np.mean, method="percentile",
                                  confidence_level=0.95, random_state=0).confidence_interval
            width = ref.high - ref.low
            assert abs(lo - ref.low) <= 0.15 * width and abs(hi - ref.high) <= 0.15 * width, (
                row, (lo, hi), ref)


def test_the_first_scenarios_respect_the_pairs_the_docs_report(bench):
    text = (REPO / "docs" / "results.md").read_text()
    shown = {(m[0], m[1], m[2], m[3]): (int(m[4]), int(m[5]), int(m[6]))
             for m in PAIR_ROW.findall(text)}
    assert shown == DOCUMENTED_PAIRS, "docs/results.md's pairs table is not the one tested here"
    for wins in DOCUMENTED_PAIRS.values():
        assert sum(wins) == DOCUMENTED_SCENARIOS
    _, pairs = read(bench / "pairs.csv")
    got = {}
    for r in pairs:  # either way round: the docs name the law of the claim first
        a, b = int(r["wins_a"]), int(r["wins_b"])
        got[(r["plant"], r["plumbing"], r["law_a"], r["law_b"])] = (a, b)
        got[(r["plant"], r["plumbing"], r["law_b"], r["law_a"])] = (b, a)
    for key, (wins_a, wins_b, _) in DOCUMENTED_PAIRS.items():
        a, b = got[key]
        assert a <= wins_a and b <= wins_b, (
            f"{key}: {a} wins to {b} on the first {SCENARIOS} scenarios, more than the {wins_a} to "
            f"{wins_b} docs/results.md reports on all {DOCUMENTED_SCENARIOS}")
    _, summary = read(bench / "summary.csv")
    assert all(int(r["failures"]) == 0 for r in summary), [r for r in summary if r["failures"] != "0"]
