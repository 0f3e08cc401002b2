"""Helpers shared by the Python FMU tests: load an FMU, drive an FMU2Slave, capture its log.

Everything here is generic: it reads the FMU's modelDescription.xml, so the tests follow the
interfaces as they change.
"""

from __future__ import annotations

import itertools
import math
from ctypes import byref
from dataclasses import dataclass, field
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.fmi1 import calloc, free
from fmpy.logging import addLoggerProxy

STEP = 0.01  # communication step used throughout, in seconds


@dataclass
class Fmu:
    """One FMU under test: its archive, its parsed description and where it is unpacked."""

    path: Path
    unzipdir: str
    md: object  # fmpy ModelDescription
    real_inputs: list = field(default_factory=list)
    real_outputs: list = field(default_factory=list)

    @property
    def name(self) -> str:
        return self.path.stem

    @property
    def cs(self):
        return self.md.coSimulation

    def var(self, name: str):
        for v in self.md.modelVariables:
            if v.name == name:
                return v
        raise KeyError(f"{self.name}: no variable named {name!r}")

    @property
    def output_vrs(self) -> list[int]:
        return [v.valueReference for v in self.real_outputs]

    @property
    def input_vrs(self) -> list[int]:
        return [v.valueReference for v in self.real_inputs]


def load_fmu(path: Path, unzipdir: Path) -> Fmu:
    md = read_model_description(str(path))
    assert md.fmiVersion == "2.0", f"{path.name}: fmiVersion {md.fmiVersion}, expected 2.0"
    assert md.coSimulation is not None, f"{path.name}: no CoSimulation element"
    fmu = Fmu(path=path, unzipdir=extract(str(path), str(unzipdir)), md=md)
    fmu.real_inputs = [v for v in md.modelVariables if v.type == "Real" and v.causality == "input"]
    fmu.real_outputs = [v for v in md.modelVariables if v.type == "Real" and v.causality == "output"]
    return fmu


# fmpy's native logger proxy (it formats the printf-style message before it reaches Python)
# keeps ONE Python logger for the whole process, so every instance shares this dispatcher and
# it routes each message by the componentEnvironment pointer the FMU hands back.
_captures: dict[int, "LogCapture"] = {}


def _dispatch(env, instance, status, category, message):
    capture = _captures.get(env or 0)
    text = (message or b"").decode("utf-8", "replace")
    if capture is None:  # an instance made elsewhere (e.g. by simulate_fmu)
        print(f"[{status}] {(instance or b'').decode('utf-8', 'replace')}: {text}")
    else:
        capture.records.append((status, (category or b"").decode("utf-8", "replace"), text))


_DISPATCH = fmi2CallbackLoggerTYPE(_dispatch)
_keys = itertools.count(1)


class LogCapture:
    """One instance's logger callback: keeps every (status, category, message) it was sent."""

    def __init__(self):
        self.records: list[tuple[int, str, str]] = []
        self.key = next(_keys)  # non-zero: NULL means "not ours"
        _captures[self.key] = self
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = _DISPATCH
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        self.callbacks.componentEnvironment = self.key
        addLoggerProxy(byref(self.callbacks))

    def clear(self):
        self.records.clear()

    def errors(self) -> list[str]:
        """Messages logged with status fmi2Error (3) or fmi2Fatal (4)."""
        return [m for s, _c, m in self.records if s >= 3]

    def text(self) -> str:
        return "\n".join(f"[{s}] {c}: {m}" for s, c, m in self.records)


def new_slave(fmu: Fmu, name: str = "instance", guid: str | None = None) -> tuple[FMU2Slave, LogCapture]:
    """An instantiated FMU2Slave with a capturing logger.

    Debug logging stays off, as masters leave it by default: errors must be logged all the same.
    """
    log = LogCapture()
    slave = FMU2Slave(
        guid=fmu.md.guid if guid is None else guid,
        unzipDirectory=fmu.unzipdir,
        modelIdentifier=fmu.cs.modelIdentifier,
        instanceName=name,
    )
    slave.instantiate(callbacks=log.callbacks, loggingOn=False)
    slave._test_log = log  # the callbacks struct must outlive the instance
    return slave, log


def initialise(slave: FMU2Slave, start_time: float = 0.0):
    slave.setupExperiment(startTime=start_time)
    slave.enterInitializationMode()
    slave.exitInitializationMode()


def input_values(fmu: Fmu, k: int) -> list[float]:
    """Deterministic, gently varying Real inputs for step k, inside each input's min/max.

    Starts from the XML start value so the values stay plausible for any interface, and
    varies them so that a test comparing two runs compares something that moves.
    """
    values = []
    for i, v in enumerate(fmu.real_inputs):
        start = float(v.start) if v.start is not None else 0.0
        # A phase per input, so that inputs differ (e.g. a controller's reference and measurement).
        wave = 0.5 * (1.0 + math.sin(0.1 * k + i))  # in [0, 1]
        lo = float(v.min) if v.min is not None else None
        hi = float(v.max) if v.max is not None else None
        if start != 0.0:
            x = start * (1.0 + 0.05 * wave)
        elif lo is not None and hi is not None:
            x = lo + (hi - lo) * (0.5 + 0.2 * wave)  # e.g. amplitudes in [-90, 90] deg: 0..36 deg
        else:
            x = 0.01 * wave
        if lo is not None:
            x = max(x, lo)
        if hi is not None:
            x = min(x, hi)
        values.append(x)
    return values


def run_steps(slave: FMU2Slave, fmu: Fmu, steps: int, t0: float = 0.0, k0: int = 0) -> list[list[float]]:
    """setReal(inputs) + doStep + getReal(outputs) for `steps` steps; returns the outputs of each step.

    Time is computed as t0 + k*STEP (not accumulated), as masters do, so a restored state and
    the original run send the same communication points.
    """
    rows = []
    for k in range(k0, k0 + steps):
        if fmu.real_inputs:
            slave.setReal(fmu.input_vrs, input_values(fmu, k))
        slave.doStep(t0 + k * STEP, STEP)
        rows.append(slave.getReal(fmu.output_vrs))
    return rows


def close(slave: FMU2Slave):
    """Terminate (best effort: the instance may be in an error state) and free the instance."""
    try:
        slave.terminate()
    except Exception:
        pass
    slave.freeInstance()
