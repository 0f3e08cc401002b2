#!/usr/bin/env python3
"""`fwmav sweep SPEC --out DIR` through FMPy on Dask (dask.distributed).

    .venv/bin/python scripts/sweep.py examples/robustness.toml --out results/sweep_dask
    .venv/bin/python scripts/sweep.py SPEC --out DIR --workers 2          # local cluster, 2 workers
    .venv/bin/python scripts/sweep.py SPEC --out DIR --scheduler tcp://host:8786   # a running cluster

The same TOML spec as the Rust sweep (src/sweep/spec.rs): `duration`, `step`, `[fixed]`, `[grid]`
(every combination, keys in sorted order), `[zip]` (equally long lists varied together, crossed
with the grid), checked against the FMUs' modelDescription.xml before any run; the runs are
expanded in the same order with the same run ids, and `DIR/runs.csv` and `DIR/summary.csv` have the
Rust sweep's columns, numbers written as Rust writes an f64. No plots.

Each run is one Dask task: the FMPy loop of scripts/paper_masters.py (the Rust master's Jacobi
coupling at h = 0.01 s, t_k = k h) plus what src/sweep/mod.rs drives from the master: a payload
step, a 1-cosine gust, a reference from a `t,z` CSV file on `altitude_ref`, and Gaussian noise
(SplitMix64::normal, bit for bit as in Rust) on the altitude the controller sees. The FMU
files go to the workers as one scattered object; each worker process writes and unpacks them once.
This file and paper_masters.py are uploaded to the workers (`UploadFile`), so a remote cluster
needs only the Python packages of scripts/requirements.txt.

runs.csv is appended as tasks finish; a sweep that stopped resumes: runs already in runs.csv are
not run again. A run that fails is recorded with status `error: ...` and the sweep goes on.
"""

from __future__ import annotations

import argparse
import bisect
import hashlib
import logging
import math
import os
import re
import sys
import threading
import time
import tomllib
from dataclasses import dataclass
from decimal import Decimal
from pathlib import Path

SCRIPTS = Path(__file__).resolve().parent
if str(SCRIPTS) not in sys.path:
    sys.path.insert(0, str(SCRIPTS))
import paper_masters as pm  # noqa: E402  (the FMPy loop's pieces: Models, PROBES, align)

REPO = SCRIPTS.parent
DIST = REPO / "dist"
FMU_FILES = ("FWMAVPlant.fmu", "FWMAVController.fmu")  # index 0 = plant, 1 = controller
MEASURES = ["rmse", "iae", "max_error", "overshoot", "settling_time", "saturation_fraction",
            "status"]
SUMMARY_HEADER = "axis,value,algorithm,runs,failed,mean_rmse,mean_iae,mean_max_error,mean_overshoot"
MAX_RUNS = 1_000_000
AMPLITUDE_LIMIT = 90.0
SPECIAL = ["disturbance.gust_axis", "algorithm", "reference", "disturbance.payload",
           "disturbance.payload_time", "disturbance.gust", "disturbance.gust_time",
           "disturbance.gust_duration", "noise.altitude", "noise.seed"]
TOP_LEVEL = ("duration", "step", "fixed", "grid", "zip")
MASK64 = (1 << 64) - 1


class SpecError(Exception):
    pass


# --- numbers as Rust writes them ---------------------------------------------------------------

def fmt_f64(x: float) -> str:
    """Rust's `{}` of an f64: the shortest digits that round-trip, never an exponent."""
    x = float(x)
    if math.isnan(x):
        return "NaN"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    s = repr(x)
    if "e" in s or "E" in s:
        s = format(Decimal(s), "f")
    if "." in s:
        s = s.rstrip("0").rstrip(".")
    return s


def fmt_value(v) -> str:
    return v if isinstance(v, str) else fmt_f64(v)


def rust_round(x: float) -> int:
    """f64::round: half away from zero."""
    r = math.floor(abs(x))
    if abs(x) - r >= 0.5:
        r += 1
    return int(r if x >= 0 else -r)


def as_i32(x: float) -> int:
    """`x as i32`: toward zero, saturating (NaN -> 0)."""
    if math.isnan(x):
        return 0
    return int(max(-2**31, min(2**31 - 1, math.trunc(x) if math.isfinite(x) else x)))


def as_u64(x: float) -> int:
    if math.isnan(x) or x <= 0:
        return 0
    return MASK64 if x >= 2.0**64 else int(x)


# --- the project's generator (fuzzy/src/rng.rs), which also draws the sweep's sensor noise -----

class SplitMix64:
    def __init__(self, seed: int):
        self.state = seed & MASK64

    def next_u64(self) -> int:
        self.state = (self.state + 0x9E3779B97F4A7C15) & MASK64
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK64
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK64
        return z ^ (z >> 31)

    def uniform(self) -> float:
        """Uniform in [0, 1)."""
        return (self.next_u64() >> 11) * (1.0 / float(1 << 53))

    def normal(self) -> float:
        """Standard normal (Box-Muller, one value per call), as SplitMix64::normal."""
        u1 = 1.0 - self.uniform()
        u2 = self.uniform()
        return math.sqrt(-2.0 * math.log(u1)) * math.cos(math.tau * u2)


# --- the spec (src/sweep/spec.rs) --------------------------------------------------------------

@dataclass
class Spec:
    duration: float
    step: float
    axes: list  # grid keys, then zip keys (each sorted)
    runs: list  # one dict per run, keys sorted: key -> float | str
    base: Path  # where relative reference files are taken from
    references: dict  # reference file (as written in the spec) -> [(t, z), ...]


class Description:
    """What the spec checks need of one modelDescription.xml."""

    def __init__(self, fmu: Path):
        from fmpy import read_model_description
        md = read_model_description(str(fmu))
        self.id = md.coSimulation.modelIdentifier
        self.vars = {v.name: v for v in md.modelVariables}


def _dbg(s: str) -> str:
    """Rust's `{:?}` of a str (near enough)."""
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def _toml_repr(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    return repr(v)


def convert(key: str, v):
    if isinstance(v, bool) or not isinstance(v, (int, float, str)):
        raise SpecError(f"{key}: {_toml_repr(v)} is not a number or a string")
    if isinstance(v, int):
        return float(v)
    if isinstance(v, float) and not math.isfinite(v):
        raise SpecError(f"{key}: {v} is not a number or a string")
    return v


def _in_range(key, x, lo, hi):
    lo = None if lo is None else float(lo)
    hi = None if hi is None else float(hi)
    if (lo is not None and x < lo) or (hi is not None and x > hi):
        raise SpecError(f"{key} = {fmt_f64(x)} is outside [{fmt_f64(-math.inf if lo is None else lo)}, "
                        f"{fmt_f64(math.inf if hi is None else hi)}]")


def check(key: str, value, plant: Description, controller: Description):
    def num(v):
        if isinstance(v, str):
            raise SpecError(f"{key} = {_dbg(v)}: expected a number")
        return v

    if key == "algorithm":
        if value in ("pid", "fuzzy", "fixed") or (not isinstance(value, str) and value in (0.0, 1.0, 2.0)):
            return
        raise SpecError(f"algorithm = {fmt_value(value)}: use \"pid\", \"fuzzy\" or \"fixed\"")
    if key == "reference":
        if isinstance(value, str) or (1.0 <= value <= 6.0 and value == math.floor(value)):
            return
        raise SpecError(f"reference = {fmt_value(value)}: use 1..6 (the paper's) or a CSV file path")
    if key == "disturbance.gust_axis":
        if value in ("x", "y", "z"):
            return
        raise SpecError(f"disturbance.gust_axis = {fmt_value(value)}: use \"x\", \"y\" or \"z\" "
                        "(world NED axes)")
    if key == "noise.seed":
        x = num(value)
        if x >= 0.0 and x == math.floor(x):
            return
        raise SpecError(f"noise.seed = {fmt_f64(x)}: a non-negative integer")
    if key in SPECIAL:
        x = num(value)
        if x >= 0.0:
            return
        raise SpecError(f"{key} = {fmt_f64(x)} must be >= 0")
    if "." not in key:
        raise SpecError(f"unknown key {_dbg(key)}: use algorithm, reference, plant.NAME, "
                        "controller.NAME, disturbance.* or noise.*")
    fmu, name = key.split(".", 1)
    if fmu not in ("plant", "controller"):
        raise SpecError(f"unknown key {_dbg(key)}: the prefix must be plant., controller., "
                        "disturbance. or noise.")
    d = plant if fmu == "plant" else controller
    v = d.vars.get(name)
    if v is None or v.causality != "parameter":
        raise SpecError(f"unknown key {_dbg(key)}: {d.id} has no parameter {_dbg(name)}")
    if fmu == "controller" and name in ("algorithm", "reference"):
        raise SpecError(f"{key}: use the key {_dbg(name)} instead")
    if v.type == "String" and isinstance(value, str):
        return
    if v.type == "Real" and not isinstance(value, str):
        return _in_range(key, value, v.min, v.max)
    if v.type == "Integer" and not isinstance(value, str) and value == math.floor(value):
        return _in_range(key, value, v.min, v.max)
    raise SpecError(f"{key} = {fmt_value(value)}: expected a {v.type}")


def values_list(key: str, v) -> list:
    if not isinstance(v, list):
        raise SpecError(f"{key}: expected a list of values")
    if not v:
        raise SpecError(f"{key}: the list is empty")
    return [convert(key, x) for x in v]


_FLOAT = re.compile(r"[+-]?(inf|infinity|nan|(\d+\.?\d*([eE][+-]?\d+)?)|(\.\d+([eE][+-]?\d+)?))",
                    re.IGNORECASE)


def _parse_f64(s: str):
    return float(s) if _FLOAT.fullmatch(s) else None


def read_reference(path: Path) -> list:
    """`t,z` rows (a header line is allowed), times strictly increasing (paper.rs from_csv)."""
    try:
        text = path.read_text()
    except OSError as e:
        raise SpecError(f"cannot read reference file {path}: {e}") from None
    samples = []
    for i, line in enumerate(text.split("\n")):
        line = line.removesuffix("\r").strip()
        if not line or line.startswith("#"):
            continue
        fields = [f.strip() for f in line.split(",")]
        parsed = None
        if len(fields) == 2:
            t, z = _parse_f64(fields[0]), _parse_f64(fields[1])
            parsed = None if t is None or z is None else (t, z)
        if parsed is not None and math.isfinite(parsed[0]) and math.isfinite(parsed[1]):
            if samples and parsed[0] <= samples[-1][0]:
                raise SpecError(f"{path}:{i + 1}: times must increase strictly")
            samples.append(parsed)
        elif parsed is None and not samples and i == 0:
            continue  # header
        else:
            raise SpecError(f"{path}:{i + 1}: expected two numbers `t,z` (time in s, altitude in m), "
                            f"got {_dbg(line)}")
    if not samples:
        raise SpecError(f"{path} holds no `t,z` samples")
    return samples


def parse_spec(text: str, base: Path, plant: Description, controller: Description) -> Spec:
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise SpecError(str(e)) from None
    for k in raw:
        if k not in TOP_LEVEL:
            raise SpecError(f"unknown field `{k}`, expected one of "
                            + ", ".join(f"`{x}`" for x in TOP_LEVEL))

    def number(key, default):
        v = raw.get(key, default)
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise SpecError(f"{key}: invalid type: {_toml_repr(v)}, expected f64")
        return float(v)

    def table(key):
        v = raw.get(key, {})
        if not isinstance(v, dict):
            raise SpecError(f"{key}: invalid type: {_toml_repr(v)}, expected a table")
        return v

    duration, step = number("duration", 40.0), number("step", 0.01)
    if not (math.isfinite(duration) and duration > 0):
        raise SpecError(f"duration = {fmt_f64(duration)} must be > 0")
    if not (math.isfinite(step) and 0 < step <= duration):
        raise SpecError(f"step = {fmt_f64(step)} must be > 0 and at most the duration")
    fixed = {}
    for k, v in sorted(table("fixed").items()):
        value = convert(k, v)
        check(k, value, plant, controller)
        fixed[k] = value
    grid, zipped = [], []
    for k, v in sorted(table("grid").items()):
        values = values_list(f"grid.{k}", v)
        for value in values:
            check(k, value, plant, controller)
        grid.append((k, values))
    for k, v in sorted(table("zip").items()):
        values = values_list(f"zip.{k}", v)
        for value in values:
            check(k, value, plant, controller)
        if zipped and len(zipped[0][1]) != len(values):
            raise SpecError(f"zip.{k} has {len(values)} values but zip.{zipped[0][0]} has "
                            f"{len(zipped[0][1])}: zipped lists must be equally long")
        zipped.append((k, values))
    axes = []
    for k, _ in grid + zipped:
        if k in fixed or k in axes:
            raise SpecError(f"{k} is given more than once (in fixed, grid or zip)")
        axes.append(k)
    total = len(zipped[0][1]) if zipped else 1
    for _, values in grid:
        total *= len(values)
    if total > MAX_RUNS:
        raise SpecError(f"the grid asks for more than {MAX_RUNS} runs")
    runs = []
    for index in range(total):
        run = dict(fixed)
        rest = index
        for k, values in reversed(grid):
            run[k] = values[rest % len(values)]
            rest //= len(values)
        for k, values in zipped:
            run[k] = values[rest]
        runs.append(dict(sorted(run.items())))
    references = {}
    for run in runs:
        ref = run.get("reference")
        if isinstance(ref, str) and ref not in references:
            references[ref] = read_reference(base / ref)
    return Spec(duration, step, axes, runs, base, references)


def load_spec(path: Path, dist: Path) -> Spec:
    plant, controller = (Description(dist / f) for f in FMU_FILES)
    try:
        text = path.read_text()
    except OSError as e:
        raise SpecError(f"cannot read spec {path}: {e}") from None
    try:
        return parse_spec(text, path.parent, plant, controller)
    except SpecError as e:
        raise SpecError(f"spec {path}: {e}") from None


def run_id(run: dict) -> str:
    return ";".join(f"{k}={fmt_value(v)}" for k, v in sorted(run.items()))


# --- one run (src/sweep/mod.rs simulate, src/paper.rs closed_loop, src/master.rs run_with) -----

def interpolate(samples: list, t: float, times: list | None = None) -> float:
    """paper.rs interpolate: linear between samples, constant outside; `times`: the samples' t."""
    i = bisect.bisect_right(times if times is not None else [s[0] for s in samples], t)
    if 0 < i < len(samples):
        (t0, z0), (t1, z1) = samples[i - 1], samples[i]
        return z0 + (z1 - z0) * (t - t0) / (t1 - t0)
    if samples:
        return samples[i - 1][1] if i > 0 else samples[0][1]
    return 0.0


def _number(run, key, default):
    v = run.get(key)
    return v if isinstance(v, float) else default


def start_values(models: pm.Models, run: dict, table) -> list:
    """Per FMU (plant, controller): [(kind, name, value)] in the order the Rust master sets them
    (Integers, then Reals, then Strings), as src/sweep/mod.rs builds them."""
    hover = float(models.vars[1]["hover_amplitude"].start)
    starts = [{"Integer": [], "Real": [("amplitude_0", hover)], "String": []},
              {"Integer": [], "Real": [], "String": []}]
    alg = run.get("algorithm")
    algorithm = 1 if alg == "pid" else 2 if alg == "fixed" else as_i32(alg) if isinstance(alg, float) else 0
    starts[1]["Integer"].append(("algorithm", algorithm))
    starts[1]["Integer"].append(("reference", 0 if table is not None
                                 else as_i32(_number(run, "reference", 1.0))))
    for key, value in run.items():  # sorted keys
        if "." not in key:
            continue
        fmu, name = key.split(".", 1)
        if fmu not in ("plant", "controller"):
            continue
        i = 0 if fmu == "plant" else 1
        v = models.vars[i].get(name)
        if isinstance(value, str):
            starts[i]["String"].append((name, value))
            continue
        kind = "Integer" if v is not None and v.type == "Integer" else "Real"
        starts[i][kind] = [(n, x) for n, x in starts[i][kind] if n != name]
        starts[i][kind].append((name, as_i32(value) if kind == "Integer" else value))
    return [[(kind, n, x) for kind in ("Integer", "Real", "String") for n, x in s[kind]]
            for s in starts]


def simulate(models: pm.Models, unzipped: list, duration: float, run: dict, table) -> list:
    """One closed-loop run; rows t, reference, altitude, amp_1..4, roll, pitch (as paper.rs)."""
    from fmpy.fmi2 import FMU2Slave

    starts = start_values(models, run, table)
    # What the master drives: (fmu, vr, function of t), set after the connections (mod.rs).
    driven = []
    payload = _number(run, "disturbance.payload", 0.0)
    if payload > 0.0:
        at = _number(run, "disturbance.payload_time", 0.0)
        driven.append((0, models.vr(0, "payload"), lambda t: payload if t >= at else 0.0))
    gust = _number(run, "disturbance.gust", 0.0)
    if gust > 0.0:
        axis = run.get("disturbance.gust_axis")
        axis = axis if isinstance(axis, str) else "x"
        t0 = _number(run, "disturbance.gust_time", 10.0)
        length = max(_number(run, "disturbance.gust_duration", 2.0), 1e-3)

        def wind(t, peak=gust, t0=t0, length=length):
            phase = (t - t0) / length
            return 0.5 * peak * (1.0 - math.cos(math.tau * phase)) if 0.0 <= phase <= 1.0 else 0.0
        driven.append((0, models.vr(0, f"wind_{axis}"), wind))
    if table is not None:
        times = [ti for ti, _ in table]
        driven.append((1, models.vr(1, "altitude_ref"), lambda t: interpolate(table, t, times)))
    sigma = _number(run, "noise.altitude", 0.0)
    rng = SplitMix64(as_u64(_number(run, "noise.seed", 0.0))) if sigma > 0.0 else None

    n = rust_round(duration / pm.STEP)
    out_vrs = [[vr for src, vr, _ in models.links if src == i] for i in (0, 1)]
    in_vrs = [[vr for src, _, vr in models.links if src != i] for i in (0, 1)]
    altitude_vr = models.vr(0, "altitude")
    noisy = out_vrs[0].index(altitude_vr) if altitude_vr in out_vrs[0] else None
    probe_vrs = [[models.vr(f, name) for f, name in pm.PROBES if f == i] for i in (0, 1)]
    order = [f for f, _ in pm.PROBES]

    slaves = []
    try:
        for i, md in enumerate(models.md):
            ident = md.coSimulation.modelIdentifier
            try:
                s = FMU2Slave(guid=md.guid, unzipDirectory=unzipped[i], modelIdentifier=ident,
                              instanceName=f"{ident}_{i}")
                s.instantiate()
                slaves.append(s)
                s.setupExperiment(startTime=0.0, stopTime=duration)
                s.enterInitializationMode()
                for kind, name, value in starts[i]:
                    vr = models.vr(i, name)
                    if kind == "Integer":
                        s.setInteger([vr], [value])
                    elif kind == "Real":
                        s.setReal([vr], [value])
                    else:
                        s.setString([vr], [value])
                s.exitInitializationMode()
            except Exception as e:
                raise RuntimeError(f"{ident} ({ident}_{i}): {e}") from e

        def record():
            got = [iter(slaves[i].getReal(probe_vrs[i])) for i in (0, 1)]
            return [next(got[f]) for f in order]

        raw = [record()]
        for k in range(n):
            t = k * pm.STEP
            outs = [slaves[i].getReal(out_vrs[i]) for i in (0, 1)]  # all read, then all set
            if rng is not None and noisy is not None:
                outs[0][noisy] = outs[0][noisy] + sigma * rng.normal()
            for i in (0, 1):
                slaves[i].setReal(in_vrs[i], outs[1 - i])
            for fmu, vr, f in driven:
                slaves[fmu].setReal([vr], [f(t)])
            for i, s in enumerate(slaves):
                try:
                    s.doStep(currentCommunicationPoint=t, communicationStepSize=pm.STEP)
                except Exception as e:
                    ident = models.md[i].coSimulation.modelIdentifier
                    raise RuntimeError(f"{ident}: fmi2DoStep at t = {fmt_f64(t)}: {e}") from e
            raw.append(record())
    finally:
        for s in slaves:
            try:
                s.terminate()
            except Exception:
                pass
            try:
                s.freeInstance()
            except Exception:
                pass
    import numpy as np
    rows = pm.align(np.array(raw), n).tolist()
    if any(not math.isfinite(r[2]) for r in rows):
        raise RuntimeError("the closed loop diverged (non-finite altitude)")
    return rows


def measure(rows: list, h: float) -> dict:
    """src/sweep/metrics.rs: the same sums in the same order."""
    n = len(rows)
    sq = ab = 0.0
    max_error = 0.0
    saturated = 0
    for r in rows:
        e = r[1] - r[2]
        sq += e * e
        ab += abs(e)
        if abs(e) > max_error:
            max_error = abs(e)
        if any(abs(a) >= AMPLITUDE_LIMIT - 1e-9 for a in r[3:7]):
            saturated += 1
    rmse = math.sqrt(sq / max(n, 1))
    last_change = next((k for k in range(n - 1, 0, -1) if abs(rows[k][1] - rows[k - 1][1]) > 1e-9),
                       None)
    if last_change is not None:
        start, before = last_change, rows[last_change - 1][1]
    else:
        start, before = 0, rows[0][2] if rows else 0.0
    overshoot, settling = 0.0, None
    if rows and start + 1 < n:
        target = rows[-1][1]
        step = target - before
        sign = 1.0 if step >= 0.0 else -1.0
        for r in rows[start:]:
            x = sign * (r[2] - target)
            if x > overshoot:
                overshoot = x
        band = max(0.02 * abs(step), 0.05)
        settled_from = next((k + 1 for k in range(n - 1, start - 1, -1)
                             if abs(rows[k][1] - rows[k][2]) > band), start)
        settling = (settled_from - start) * h if settled_from < n else None
    return {"rmse": rmse, "iae": ab * h, "max_error": max_error, "overshoot": overshoot,
            "settling_time": settling, "saturation_fraction": saturated / max(n, 1)}


# --- on a worker --------------------------------------------------------------------------------

_UNPACKED: dict = {}  # FMU digest -> (Models, [unzip dir plant, controller]), once per process
_LOCK = threading.Lock()


def _unpacked(fmus: dict):
    with _LOCK:
        got = _UNPACKED.get(fmus["digest"])
        if got is None:
            import atexit
            import shutil
            import tempfile
            from fmpy import extract
            root = Path(tempfile.mkdtemp(prefix="fwmav_sweep_"))
            atexit.register(shutil.rmtree, root, True)
            for name in FMU_FILES:
                (root / name).write_bytes(fmus[name])
            models = pm.Models(root)
            unzipped = [extract(str(root / name), str(root / f"unzipped_{i}"))
                        for i, name in enumerate(FMU_FILES)]
            got = _UNPACKED[fmus["digest"]] = (models, unzipped)
        return got


def run_task(fmus: dict, duration: float, step: float, run: dict, table):
    """One Dask task: (run_id, measures) or (run_id, "error: ...")."""
    rid = run_id(run)
    try:
        models, unzipped = _unpacked(fmus)
        return rid, measure(simulate(models, unzipped, duration, run, table), step)
    except Exception as e:  # recorded, the sweep goes on
        msg = str(e) or type(e).__name__
        return rid, f"error: {msg}"


# --- runs.csv and summary.csv (src/sweep/mod.rs) -------------------------------------------------

def csv_field(s: str) -> str:
    if any(c in s for c in ',"\n'):
        return '"' + s.replace('"', '""') + '"'
    return s


def split_csv(line: str) -> list:
    fields, cur, quoted, i = [], [], False, 0
    while i < len(line):
        c = line[i]
        if c == '"' and quoted and i + 1 < len(line) and line[i + 1] == '"':
            cur.append('"')
            i += 1
        elif c == '"':
            quoted = not quoted
        elif c == "," and not quoted:
            fields.append("".join(cur))
            cur = []
        else:
            cur.append(c)
        i += 1
    fields.append("".join(cur))
    return fields


def header(spec: Spec) -> str:
    return ",".join(["run_id", *spec.axes, *MEASURES])


def row_text(spec: Spec, run: dict, result) -> str:
    fields = [csv_field(run_id(run))] + [csv_field(fmt_value(run[a])) for a in spec.axes]
    if isinstance(result, dict):
        fields += [fmt_f64(result[m]) for m in ("rmse", "iae", "max_error", "overshoot")]
        fields.append("" if result["settling_time"] is None else fmt_f64(result["settling_time"]))
        fields += [fmt_f64(result["saturation_fraction"]), "ok"]
    else:
        # One line per run (Rust would write an error's newlines into a quoted field).
        fields += [""] * 6 + [csv_field(" | ".join(result.splitlines()))]
    return ",".join(fields)


def _lines(text: str) -> list:
    """Rust's str::lines()."""
    out = text.split("\n")
    if out and out[-1] == "":
        out.pop()
    return [line.removesuffix("\r") for line in out]


def done(path: Path, spec: Spec) -> set:
    """Run ids already in runs.csv (a cut-off last line is dropped, so that run is done again)."""
    try:
        text = path.read_text()
    except OSError:
        return set()
    if text and not text.endswith("\n"):
        text = text[:text.rfind("\n") + 1] if "\n" in text else ""
        path.write_text(text)
    lines = _lines(text)
    if not lines:
        return set()
    if lines[0] != header(spec):
        raise SpecError(f"{path} holds runs of another sweep (its columns differ): "
                        "use another --out directory")
    return {split_csv(line)[0] for line in lines[1:] if line}


def _parse_measure(s: str):
    try:
        return float(s) if _FLOAT.fullmatch(s) else None
    except ValueError:
        return None


def summarize(spec: Spec, out: Path):
    text = (out / "runs.csv").read_text()
    rows = [split_csv(line) for line in _lines(text)[1:] if line]
    col = {a: 1 + i for i, a in enumerate(spec.axes)}
    mcol = {m: 1 + len(spec.axes) + i for i, m in enumerate(MEASURES)}

    def algorithm_of(r):
        if "algorithm" in col:
            return r[col["algorithm"]]
        first = spec.runs[0].get("algorithm") if spec.runs else None
        return "fuzzy" if first is None else fmt_value(first)

    csv = [SUMMARY_HEADER]
    table = []
    for axis in spec.axes:
        if axis == "algorithm":
            continue
        groups: dict = {}
        for r in rows:
            groups.setdefault((r[col[axis]], algorithm_of(r)), []).append(r)
        for (value, algorithm), group in sorted(groups.items()):
            ok = [r for r in group if r[mcol["status"]] == "ok"]

            def mean(m):
                xs = [x for x in (_parse_measure(r[mcol[m]]) for r in ok) if x is not None]
                if not xs:
                    return math.nan
                total = 0.0
                for x in xs:
                    total += x
                return total / len(xs)
            rmse = mean("rmse")
            csv.append(f"{axis},{csv_field(value)},{algorithm},{len(group)},{len(group) - len(ok)},"
                       f"{fmt_f64(rmse)},{fmt_f64(mean('iae'))},{fmt_f64(mean('max_error'))},"
                       f"{fmt_f64(mean('overshoot'))}")
            shown = "NaN" if math.isnan(rmse) else f"{rmse:.4f}"
            table.append(f"{axis:<28} {value:<16} {algorithm:<8} runs {len(group):>4}  "
                         f"mean RMSE {shown}")
    (out / "summary.csv").write_text("\n".join(csv) + "\n")
    for line in table:
        print(line)
    print(f"wrote {out / 'summary.csv'}")


# --- the sweep ----------------------------------------------------------------------------------

def _task():
    """run_task by reference to the module `sweep` (uploaded to the workers), also when this file
    runs as __main__."""
    if __name__ == "__main__":
        import importlib
        return importlib.import_module("sweep").run_task
    return run_task


def sweep(spec: Spec, out: Path, client, dist: Path = DIST, progress=print) -> int:
    """Run every run of `spec` not yet in out/runs.csv on the Dask `client`; returns the number of
    failed runs."""
    from distributed import as_completed
    from distributed.diagnostics.plugin import UploadFile

    out.mkdir(parents=True, exist_ok=True)
    runs_path = out / "runs.csv"
    finished = done(runs_path, spec)
    todo = [r for r in spec.runs if run_id(r) not in finished]
    by_id = {run_id(r): r for r in todo}
    nworkers = len(client.scheduler_info().get("workers", {}))
    print(f"{len(spec.runs)} runs in the spec, {len(finished)} already in {runs_path}, "
          f"{len(todo)} to do on {nworkers} worker(s)", flush=True)
    with open(runs_path, "a", newline="") as f:
        if not finished and f.tell() == 0:
            f.write(header(spec) + "\n")
            f.flush()
        failures = 0
        started = time.perf_counter()
        if todo:
            for module in (SCRIPTS / "paper_masters.py", SCRIPTS / "sweep.py"):
                client.register_plugin(UploadFile(str(module)), name=f"fwmav-upload-{module.name}")
            blobs = {name: (dist / name).read_bytes() for name in FMU_FILES}
            digest = hashlib.sha256(b"".join(blobs[n] for n in FMU_FILES)).hexdigest()
            [fmus] = client.scatter([{"digest": digest, **blobs}], broadcast=True)
            task = _task()
            futures = [client.submit(task, fmus, spec.duration, spec.step, run,
                                     spec.references.get(run.get("reference"))
                                     if isinstance(run.get("reference"), str) else None,
                                     key=f"fwmav-run-{digest[:8]}-{i}-{time.time_ns()}", pure=False)
                       for i, run in enumerate(todo)]
            keys = {fut.key: run for fut, run in zip(futures, todo)}
            last_print = 0.0
            for count, fut in enumerate(as_completed(futures), 1):
                try:
                    rid, result = fut.result()
                    run = by_id[rid]
                except Exception as e:  # the task itself failed (e.g. a worker died)
                    run, result = keys[fut.key], f"error: {type(e).__name__}: {e}"
                if not isinstance(result, dict):
                    failures += 1
                f.write(row_text(spec, run, result) + "\n")
                f.flush()
                fut.release()
                now = time.perf_counter()
                if progress and (now - last_print >= 1.0 or count == len(todo)):
                    last_print = now
                    rate = count / max(now - started, 1e-9)
                    left = (len(todo) - count) / rate if rate > 0 else math.inf
                    progress(f"  {count}/{len(todo)} runs, {rate:.2f} runs/s, {left:.0f} s left",
                             flush=True)
        seconds = time.perf_counter() - started
    print(f"{len(todo)} runs in {seconds:.2f} s ({len(todo) / max(seconds, 1e-9):.1f} runs/s), "
          f"{failures} failed; wrote {runs_path}", flush=True)
    summarize(spec, out)
    return failures


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("spec", type=Path, help="the sweep spec (TOML, as for `fwmav sweep`)")
    ap.add_argument("--out", type=Path, required=True, help="directory for runs.csv and summary.csv")
    ap.add_argument("--scheduler", help="address of a running Dask scheduler (default: start a "
                    "local cluster)")
    ap.add_argument("--workers", type=int, default=None,
                    help="worker processes of the local cluster (default: all cores)")
    ap.add_argument("--dist", type=Path, default=DIST, help="directory of the packaged FMUs")
    args = ap.parse_args(argv)
    missing = [str(args.dist / f) for f in FMU_FILES if not (args.dist / f).is_file()]
    if missing:
        print(f"error: missing {', '.join(missing)}: run `cargo run --release -- dist` first",
              file=sys.stderr)
        return 2
    if args.workers is not None and args.workers < 1:
        print("error: --workers must be at least 1", file=sys.stderr)
        return 2
    try:
        spec = load_spec(args.spec, args.dist)
        done(args.out / "runs.csv", spec)  # refuse another sweep's runs.csv before starting Dask
    except SpecError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2

    from distributed import Client, LocalCluster
    if args.scheduler:
        with Client(args.scheduler) as client:
            sweep(spec, args.out, client, args.dist)
    else:
        n = args.workers or os.cpu_count() or 1
        with LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                          dashboard_address=None, silence_logs=logging.ERROR) as cluster, \
                Client(cluster) as client:
            sweep(spec, args.out, client, args.dist)
    return 0


if __name__ == "__main__":
    sys.exit(main())
