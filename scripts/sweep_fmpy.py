"""The FMPy reference engine of scripts/sweep.py (`--engine fmpy`): one run of a sweep through
FMPy, independent of the Rust master, to check the Rust engine against.

It copies src/sweep/mod.rs `simulate` (and src/paper.rs `closed_loop`, src/master.rs `run_with`):
the FMPy loop of scripts/paper_masters.py (the Rust master's Jacobi coupling at h = 0.01 s,
t_k = k h) plus what the master drives: a payload step, a 1-cosine gust, a reference from a `t,z`
CSV file on `altitude_ref`, and Gaussian noise (SplitMix64::normal, bit for bit as in Rust) on the
altitude the controller sees; the measures as src/sweep/metrics.rs sums them, written as Rust
writes an f64. It knows the keys below (KNOWN, and plant./controller. parameters): a spec with
others runs on the Rust engine only. The runs themselves (their settings, ids and axis fields)
come from `fwmav sweep --plan`, so the spec is expanded and checked by the Rust code alone.

This file and paper_masters.py are shipped to the Dask workers as source by scripts/sweep.py.
"""

from __future__ import annotations

import bisect
import math
import threading
from decimal import Decimal
from pathlib import Path

import paper_masters as pm

FMU_FILES = ("FWMAVPlant.fmu", "FWMAVController.fmu")  # index 0 = plant, 1 = controller
AMPLITUDE_LIMIT = 90.0
KNOWN = {"law", "plumbing", "scenario", "reference", "disturbance.payload", "disturbance.payload_time",
         "disturbance.gust", "disturbance.gust_axis", "disturbance.gust_time",
         "disturbance.gust_duration", "noise.altitude", "noise.seed"}
MASK64 = (1 << 64) - 1


def unknown_keys(settings: dict) -> list:
    """The keys of a run this engine cannot apply."""
    return [k for k in settings
            if k not in KNOWN and k.split(".", 1)[0] not in ("plant", "controller")]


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


# --- reference tables (src/paper.rs ReferenceSource::from_csv) ----------------------------------

def read_reference(path: Path) -> list:
    """The `t,z` samples of a reference file (`fwmav sweep --plan` has checked it as
    src/paper.rs reads it): comment, blank and header lines are skipped."""
    samples = []
    for line in path.read_text().splitlines():
        try:
            t, z = (float(f) for f in line.split(","))
        except ValueError:
            continue
        samples.append((t, z))
    return samples


# --- one run ------------------------------------------------------------------------------------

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
    (Integers, then Reals, then Booleans, then Strings), as src/sweep/mod.rs builds them."""
    hover = float(models.vars[1]["hover_amplitude"].start)
    starts = [{"Integer": [], "Real": [("amplitude_0", hover)], "Boolean": [], "String": []},
              {"Integer": [], "Real": [], "Boolean": [], "String": []}]
    description = models.vars[1]
    laws = pm.codes(description["law"])
    plumbings = pm.codes(description["plumbing"])
    starts[1]["Integer"].append(("law", laws[run.get("law", "adaptive_fuzzy")]))
    starts[1]["Integer"].append(("plumbing", plumbings[run.get("plumbing", "shared")]))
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
        if isinstance(value, bool):  # before the numbers: a Python bool is an int
            starts[i]["Boolean"].append((name, value))
            continue
        kind = "Integer" if v is not None and v.type in pm.INTEGERS else "Real"
        starts[i][kind] = [(n, x) for n, x in starts[i][kind] if n != name]
        starts[i][kind].append((name, as_i32(value) if kind == "Integer" else value))
    return [[(kind, n, x) for kind in ("Integer", "Real", "Boolean", "String") for n, x in s[kind]]
            for s in starts]


def _callbacks(said: list):
    """FMI callbacks whose logger appends (instance, message) to `said` (FMPy's native proxy
    formats the message's arguments first)."""
    from ctypes import byref

    from fmpy import calloc, free
    from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                           fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
    from fmpy.logging import addLoggerProxy

    def logger(_env, instance, _status, _category, message):
        said.append((instance.decode(errors="replace"), message.decode(errors="replace")))

    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(logger)
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    addLoggerProxy(byref(callbacks))
    return callbacks


def _failure(ident: str, instance: str, what: str, e: Exception, said: list) -> RuntimeError:
    """As src/master.rs words a failed call: with what the instance logged."""
    theirs = [m for who, m in said if who == instance]
    return RuntimeError(f"{ident} ({instance}): {what}: {str(e).rstrip('.')}"
                        + (": " + "; ".join(theirs) if theirs else ""))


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

    slaves, said = [], []
    callbacks = _callbacks(said)  # kept alive until the instances are freed
    idents = [md.coSimulation.modelIdentifier for md in models.md]
    try:
        for i, md in enumerate(models.md):
            ident = idents[i]
            try:
                s = FMU2Slave(guid=md.guid, unzipDirectory=unzipped[i], modelIdentifier=ident,
                              instanceName=f"{ident}_{i}")
                s.instantiate(callbacks=callbacks)
                slaves.append(s)
                s.setupExperiment(startTime=0.0, stopTime=duration)
                s.enterInitializationMode()
                for kind, name, value in starts[i]:
                    vr = models.vr(i, name)
                    if kind == "Integer":
                        s.setInteger([vr], [value])
                    elif kind == "Real":
                        s.setReal([vr], [value])
                    elif kind == "Boolean":
                        s.setBoolean([vr], [value])
                    else:
                        s.setString([vr], [value])
                s.exitInitializationMode()
            except Exception as e:
                raise _failure(ident, f"{ident}_{i}", "initialization", e, said) from e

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
                    raise _failure(idents[i], f"{idents[i]}_{i}", f"fmi2DoStep at t = {fmt_f64(t)}",
                                   e, said) from e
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
    fed = None if table is None else (lambda t: interpolate(table, t, times))
    rows = pm.align(np.array(raw), n, reference=fed).tolist()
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
    variation = 0.0
    for a, b in zip(rows, rows[1:]):
        total = 0.0
        for i in range(3, 7):
            total += abs(b[i] - a[i])
        variation += total / 4.0
    return {"rmse": rmse, "iae": ab * h, "max_error": max_error, "overshoot": overshoot,
            "settling_time": settling, "saturation_fraction": saturated / max(n, 1),
            "command_tv": variation / (max(n, 1) * h)}


def row(root: Path, spec_dir: Path, prefix: str, settings: dict, duration: float,
        step: float) -> str:
    """One run's runs.csv row as src/sweep/mod.rs writes it: `prefix` (its id and axis fields,
    from the plan), then the measures or the error. The FMUs are in `root`/dist, unpacked there
    once per process; reference files are relative to `spec_dir`."""
    try:
        models, unzipped = _unpacked(root)
        ref = settings.get("reference")
        table = read_reference(spec_dir / ref) if isinstance(ref, str) else None
        m = measure(simulate(models, unzipped, duration, settings, table), step)
    except Exception as e:  # recorded, the sweep goes on
        lines = (str(e) or type(e).__name__).splitlines()
        status = "error: " + " | ".join(lines)
        if any(c in status for c in ',"'):
            status = '"' + status.replace('"', '""') + '"'
        return prefix + ",,,,,,," + "," + status
    fields = [fmt_f64(m[k]) for k in ("rmse", "iae", "max_error", "overshoot")]
    fields.append("" if m["settling_time"] is None else fmt_f64(m["settling_time"]))
    fields += [fmt_f64(m["saturation_fraction"]), fmt_f64(m["command_tv"]), "ok"]
    return prefix + "," + ",".join(fields)


_UNPACKED: dict = {}  # root -> (Models, [unzip dir plant, controller])
_LOCK = threading.Lock()


def _unpacked(root: Path):
    with _LOCK:
        got = _UNPACKED.get(root)
        if got is None:
            from fmpy import extract
            models = pm.Models(root / "dist")
            unzipped = [extract(str(root / "dist" / name), str(root / f"unzipped_{i}"))
                        for i, name in enumerate(FMU_FILES)]
            got = _UNPACKED[root] = (models, unzipped)
        return got
