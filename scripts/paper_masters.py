#!/usr/bin/env python3
"""The paper's closed-loop experiment (`fwmav paper`) through three Python masters.

    .venv/bin/python scripts/paper_masters.py --reference 5 --law pid --plumbing shared --plant physics \
        --duration 20 --master all --out results/paper_masters

Every master runs dist/FWMAVPlant.fmu and dist/FWMAVController.fmu with the 10 same-named Real
output -> input pairs connected, a 0.01 s communication step, plant `model` and `amplitude_0` =
the controller's `hover_amplitude` start value, controller `law`, `plumbing` and `reference`.

fmpy    A loop over fmpy.fmi2.FMU2Slave that copies the Rust master (src/master.rs, src/paper.rs):
        Jacobi coupling, t_k = k h computed; at each t_k every connected output is read (at k = 0:
        the values after exitInitializationMode), all are set, then the plant and the controller
        step from t_k.
cosim   libcosim (libcosimpy) with its fixed-step algorithm: all slaves step from t_k, then every
        connection is transferred. Its initialize() ends with a transfer after
        exitInitializationMode, so the first step sees the initial outputs too: the same Jacobi
        coupling as the Rust master. Start values go in through `*_initial_value`, which libcosim
        applies in the instantiated state, before setupExperiment. Its times are integer
        nanoseconds: fmi2DoStep gets t_k = k*1e7/1e9 and h_k = t_{k+1} - t_k, which moves the last
        bits (altitude ~1e-14 m); run_fmpy(times="ns") reproduces libcosim's run exactly.
        libcosim ignores FMI 2.0 Enumeration variables, so it loads copies of the FMUs whose
        Enumerations are Integers (libcosim_copy) to set `law`, `plumbing`, `reference`, `model`.
ssp     fmpy.ssp.simulation.simulate_ssp on dist/AltitudeLoop.ssp: also Jacobi, but every connector
        starts at 0.0 (the first step of the plant runs with amp_1..4 = 0 and the controller's with
        altitude etc. = 0, the initial outputs are never read) and time is accumulated (t += h).
        (FMPy 0.3.32 wires an unconnected input to the previous connection's source, so the SSD
        declares only connected connectors.)
        run_fmpy(times="accumulated", zero_first_inputs=True) reproduces simulate_ssp exactly.

Each run gives rows t, reference, altitude, amp_1..4, roll, pitch as the Rust runs/*.csv do: the row
of t_k holds every output read at t_k, before the step from t_k (reference_value is r(t_k), the
reference at the end of the step that ended at t_k, as altitude is z(t_k)); RMSE is over
k = 0..N-1, N = round(duration / h).
"""

from __future__ import annotations

import argparse
import math
import re
import tempfile
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

REPO = Path(__file__).resolve().parents[1]
DIST = REPO / "dist"
STEP = 0.01
STEP_NS = 10_000_000  # libcosim counts time in integer nanoseconds
COLUMNS = ["t", "reference", "altitude", "amp_1", "amp_2", "amp_3", "amp_4", "roll", "pitch"]
# (component, variable) of the recorded columns after t: 0 = plant, 1 = controller (as in paper.rs)
PROBES = [(1, "reference_value"), (0, "altitude"), (1, "amp_1"), (1, "amp_2"), (1, "amp_3"),
          (1, "amp_4"), (0, "roll"), (0, "pitch")]
PLANTS = ["physics", "identified"]  # the items of the plant's `model`
LAWS = ["adaptive_fuzzy", "pid", "fixed_fuzzy", "adrc", "paper_fuzzy"]
PLUMBINGS = ["plain", "shared"]
MASTERS = ("fmpy", "cosim", "ssp")
INTEGERS = ("Integer", "Enumeration")  # the types set with fmi2SetInteger


def codes(variable) -> dict[str, int]:
    """The values an Enumeration variable accepts, by item name ({"plain": 0, "shared": 1})."""
    return {item.name: int(item.value) for item in variable.declaredType.items}


@dataclass
class Experiment:
    reference: int = 5  # the controller's `reference` (1..6 the paper's; 0 = altitude_ref input)
    law: str = "pid"  # one of LAWS
    plumbing: str = "shared"  # plain | shared
    plant: str = "physics"  # physics | identified
    duration: float = 40.0
    # Extra start values, e.g. {"ref_level": 3.0}; ints go in as Integer, floats as Real.
    controller_params: dict = field(default_factory=dict)
    plant_params: dict = field(default_factory=dict)
    dist: Path = DIST

    @property
    def steps(self) -> int:
        return round(self.duration / STEP)

    def name(self, master: str) -> str:
        return f"{master}_{self.plant}_ref{self.reference}_{self.plumbing}_{self.law}"


class Models:
    """The two modelDescription.xml files: value references, start values and the connections."""

    def __init__(self, dist: Path):
        self.paths = [dist / "FWMAVPlant.fmu", dist / "FWMAVController.fmu"]
        self.md = [read_model_description(str(p)) for p in self.paths]
        self.vars = [{v.name: v for v in md.modelVariables} for md in self.md]
        # (source, source vr, target vr): same-named Real output -> input pairs, both ways
        self.links = []
        for src, dst in ((0, 1), (1, 0)):
            for name, v in sorted(self.vars[src].items()):
                w = self.vars[dst].get(name)
                if v.type == "Real" and v.causality == "output" and w is not None \
                        and w.type == "Real" and w.causality == "input":
                    self.links.append((src, v.valueReference, w.valueReference))

    def vr(self, fmu: int, name: str) -> int:
        return self.vars[fmu][name].valueReference

    def starts(self, exp: Experiment) -> list[list[tuple[str, str, int, object]]]:
        """Per FMU: (name, type, vr, value) to set during initialization, as paper.rs sets them."""
        hover = float(self.vars[1]["hover_amplitude"].start)
        wanted = [
            {"model": codes(self.vars[0]["model"])[exp.plant], "amplitude_0": hover,
             **exp.plant_params},
            {"law": codes(self.vars[1]["law"])[exp.law],
             "plumbing": codes(self.vars[1]["plumbing"])[exp.plumbing],
             "reference": exp.reference, **exp.controller_params},
        ]
        out = []
        for fmu, values in enumerate(wanted):
            rows = []
            for name, value in values.items():
                kind = self.vars[fmu][name].type
                value = int(value) if kind in INTEGERS else float(value)
                rows.append((name, kind, self.vr(fmu, name), value))
            out.append(rows)
        return out


def align(raw: np.ndarray, steps: int, reference=None) -> np.ndarray:
    """raw[k] = PROBES at t_k (raw[0] after initialization) -> rows of COLUMNS for k = 0..N-1.

    Every probe read at t_k refers to t_k: reference_value is the reference at the end of the
    step that ended there, as altitude is. A reference the master feeds to altitude_ref
    (`reference`, a function of t) is the master's own, as src/closed_loop.rs takes it: the
    controller's reference_value only repeats the input it held over the step before.
    """
    rows = np.empty((steps, len(COLUMNS)))
    rows[:, 0] = np.arange(steps) * STEP
    rows[:, 1:] = raw[:steps]
    if reference is not None:
        rows[:, 1] = [reference(t) for t in rows[:, 0]]
    return rows


def rmse(rows: np.ndarray) -> float:
    return math.sqrt(np.mean((rows[:, 1] - rows[:, 2]) ** 2))


# --- (a) FMPy: the Rust master's loop --------------------------------------------------------

def time_grid(n: int, kind: str = "computed") -> list[tuple[float, float]]:
    """(t_k, h_k) for k = 0..n-1 as a master sends them to fmi2DoStep.

    computed: t_k = k h (the Rust master); ns: libcosim's integer nanoseconds converted to
    seconds, h_k = t_{k+1} - t_k; accumulated: t += h (simulate_ssp).
    """
    if kind == "computed":
        return [(k * STEP, STEP) for k in range(n)]
    if kind == "ns":
        return [(k * STEP_NS / 1e9, (k + 1) * STEP_NS / 1e9 - k * STEP_NS / 1e9) for k in range(n)]
    grid, t = [], 0.0
    for _ in range(n):
        grid.append((t, STEP))
        t += STEP
    return grid


def run_fmpy(exp: Experiment, times: str = "computed", zero_first_inputs: bool = False,
             callbacks: list | None = None) -> np.ndarray:
    """The Rust master's loop; `times` and `zero_first_inputs` (the first step sees 0.0 on every
    connected input instead of the initial outputs) reproduce the other masters' choices.

    `callbacks`: an fmi2CallbackFunctions per FMU (plant, controller), e.g. to capture the log;
    by default fmpy's, which route through its one process-wide logger proxy, whichever Python
    logger was installed last.
    """
    m = Models(exp.dist)
    starts = m.starts(exp)
    n = exp.steps
    with tempfile.TemporaryDirectory(prefix="paper_masters_") as tmp:
        slaves = []
        try:
            for i, (path, md) in enumerate(zip(m.paths, m.md)):
                s = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(path), f"{tmp}/{i}"),
                              modelIdentifier=md.coSimulation.modelIdentifier,
                              instanceName=f"{md.coSimulation.modelIdentifier}_{i}")
                s.instantiate(callbacks=None if callbacks is None else callbacks[i])
                slaves.append(s)
                s.setupExperiment(startTime=0.0, stopTime=exp.duration)
                s.enterInitializationMode()
                for _name, kind, vr, value in starts[i]:
                    (s.setInteger if kind in INTEGERS else s.setReal)([vr], [value])
                s.exitInitializationMode()

            out_vrs = [[vr for src, vr, _ in m.links if src == i] for i in (0, 1)]
            in_vrs = [[vr for src, _, vr in m.links if src != i] for i in (0, 1)]
            probe_vrs = [[m.vr(f, name) for f, name in PROBES if f == i] for i in (0, 1)]
            order = [f for f, _ in PROBES]

            def record():
                got = [iter(slaves[i].getReal(probe_vrs[i])) for i in (0, 1)]
                return [next(got[f]) for f in order]

            raw = [record()]
            for k, (t, h) in enumerate(time_grid(n, times)):
                outs = [slaves[i].getReal(out_vrs[i]) for i in (0, 1)]  # read all, then set all
                if k == 0 and zero_first_inputs:
                    outs = [[0.0] * len(o) for o in outs]
                for i in (0, 1):
                    slaves[i].setReal(in_vrs[i], outs[1 - i])
                for s in slaves:
                    s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
                raw.append(record())
        finally:
            for s in slaves:
                try:
                    s.terminate()
                except Exception:  # an instance in an error state may refuse: free it all the same
                    pass
                s.freeInstance()
    return align(np.array(raw), n)


# --- (b) libcosim -----------------------------------------------------------------------------

def libcosim_copy(fmu: Path, folder: Path) -> Path:
    """A copy of `fmu` in `folder` whose Enumeration variables are Integers with the items'
    range, the same binary and GUID.

    libcosim (libcosimpy 0.0.6) ignores FMI 2.0 Enumeration variables ("Enumeration variable
    type not supported, variable with name law will be ignored"), so it could not set `law`,
    `plumbing`, `reference` or `model`; as Integers it sets them with fmi2SetInteger like any
    other master, and the FMU still refuses a value that is not an item.
    """
    import xml.etree.ElementTree as ET

    with zipfile.ZipFile(fmu) as z:
        files = {name: z.read(name) for name in z.namelist()}
    text = files["modelDescription.xml"].decode("utf-8")
    ranges = {}
    for t in ET.fromstring(text).iter("SimpleType"):
        values = [int(i.get("value")) for i in t.iter("Item")]
        if values:
            ranges[t.get("name")] = (min(values), max(values))

    def integer(m: re.Match) -> str:
        lo, hi = ranges[m.group(1)]
        return f'<Integer min="{lo}" max="{hi}"'

    files["modelDescription.xml"] = re.sub(r'<Enumeration declaredType="([^"]+)"', integer,
                                           text).encode("utf-8")
    copy = folder / fmu.name
    with zipfile.ZipFile(copy, "w", zipfile.ZIP_DEFLATED) as z:
        for name, data in files.items():
            z.writestr(name, data)
    return copy


def run_cosim(exp: Experiment) -> np.ndarray:
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.WARNING)
    m = Models(exp.dist)
    n = exp.steps
    execution = CosimExecution.from_step_size(step_size=STEP_NS)
    copies = tempfile.TemporaryDirectory(prefix="paper_masters_cosim_")
    paths = [libcosim_copy(p, Path(copies.name)) for p in m.paths]
    idx = [execution.add_local_slave(CosimLocalSlave(fmu_path=str(p), instance_name=name))
           for p, name in zip(paths, ("plant", "controller"))]
    assert min(idx) >= 0, "libcosim could not load the FMUs"
    for src, out_vr, in_vr in m.links:
        status = execution.connect_real_variables(idx[src], out_vr, idx[1 - src], in_vr)
        assert status == 0, f"libcosim refused the connection of vr {out_vr} to vr {in_vr}"
    for i, values in enumerate(m.starts(exp)):
        for _name, kind, vr, value in values:
            setter = execution.integer_initial_value if kind in INTEGERS else execution.real_initial_value
            assert setter(idx[i], vr, value), f"libcosim refused the start value vr {vr} = {value}"

    observer = CosimObserver.create_time_series(buffer_size=n + 1)
    assert execution.add_observer(observer)
    vrs = [(idx[f], m.vr(f, name)) for f, name in PROBES]
    for i, vr in vrs:
        assert observer.start_time_series(i, vr, CosimVariableType.REAL)
    assert execution.step(n), "libcosim failed to step"
    assert execution.status().current_time == n * STEP_NS

    raw = np.empty((n + 1, len(PROBES)))
    for j, (i, vr) in enumerate(vrs):
        # libcosimpy drops samples whose step number is 0 from the end of what it returns,
        # so read the initial sample (step 0) and steps 1..n separately.
        _t, step0, x0 = observer.time_series_real_samples(i, vr, from_step=0, sample_count=2)
        _t, steps, xs = observer.time_series_real_samples(i, vr, from_step=1, sample_count=n)
        assert list(step0) == [0] and list(steps) == list(range(1, n + 1)), \
            f"libcosim time series of vr {vr}: unexpected steps {step0[:3]} {steps[:3]}..."
        raw[0, j] = x0[0]
        raw[1:, j] = xs
    copies.cleanup()
    return align(raw, n)


# --- (c) FMPy's simulate_ssp ------------------------------------------------------------------

@dataclass
class Parameter:
    name: str  # e.g. "controller.law"
    value: object


@dataclass
class ParameterSet:
    parameters: list


def run_ssp(exp: Experiment) -> np.ndarray:
    from fmpy.ssp import simulation

    m = Models(exp.dist)
    n = exp.steps
    params = [Parameter(f"{component}.{name}", value)
              for component, values in zip(("plant", "controller"), m.starts(exp))
              for name, _kind, _vr, value in values]
    result = simulation.simulate_ssp(str(exp.dist / "AltitudeLoop.ssp"), stop_time=exp.duration,
                                     step_size=STEP, parameter_set=ParameterSet(params))
    assert len(result) >= n, f"simulate_ssp returned {len(result)} rows, expected {n}"
    # Row k of the result: time t_k and the connectors after the step from t_k, i.e. the outputs at
    # t_{k+1}. The value at t_0 is the connectors' initial 0.0 (simulate_ssp reads no outputs
    # before the first step; the plant's altitude_0, roll and pitch are 0 there too).
    names = [("plant" if f == 0 else "controller") + "." + name for f, name in PROBES]
    raw = np.zeros((n + 1, len(PROBES)))
    for j, name in enumerate(names):
        raw[1:, j] = result[name][:n]
    return align(raw, n)


RUNNERS = {"fmpy": run_fmpy, "cosim": run_cosim, "ssp": run_ssp}


def write_csv(path: Path, rows: np.ndarray):
    with open(path, "w") as f:
        f.write(",".join(COLUMNS) + "\n")
        for r in rows:
            f.write(",".join(repr(float(x)) for x in r) + "\n")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--reference", type=int, default=5, choices=range(1, 7))
    ap.add_argument("--law", choices=LAWS, default="pid")
    ap.add_argument("--plumbing", choices=PLUMBINGS, default="shared")
    ap.add_argument("--plant", choices=PLANTS, default="physics")
    ap.add_argument("--duration", type=float, default=40.0)
    ap.add_argument("--master", choices=[*MASTERS, "all"], default="all")
    ap.add_argument("--out", type=Path, default=REPO / "results" / "paper_masters")
    ap.add_argument("--dist", type=Path, default=DIST)
    args = ap.parse_args(argv)

    exp = Experiment(reference=args.reference, law=args.law, plumbing=args.plumbing,
                     plant=args.plant, duration=args.duration, dist=args.dist)
    args.out.mkdir(parents=True, exist_ok=True)
    masters = MASTERS if args.master == "all" else (args.master,)
    print(f"{'master':<7} {'plant':<11} {'ref':>3} {'controller':<22} {'RMSE':>9} "
          f"{'max |dz| vs ' + masters[0]:>18}")
    first = None
    for master in masters:
        rows = RUNNERS[master](exp)
        first = rows if first is None else first
        write_csv(args.out / f"{exp.name(master)}.csv", rows)
        print(f"{master:<7} {exp.plant:<11} {exp.reference:>3} {exp.law + '/' + exp.plumbing:<22} "
              f"{rmse(rows):>9.4f} {np.max(np.abs(rows[:, 2] - first[:, 2])):>18.3g}")
    print(f"wrote {args.out}/<master>_{exp.plant}_ref{exp.reference}_{exp.plumbing}_{exp.law}.csv")


if __name__ == "__main__":
    main()
