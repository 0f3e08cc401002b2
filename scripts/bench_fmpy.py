#!/usr/bin/env python3
"""Time one co-simulation step of each FMU through FMPy's FMU2Slave.

Each step is what a master does: setReal(one input) + doStep(0.01) + getReal(all Real outputs).
The trivial FMU (y = u) measures the cost of the FMI layer and of FMPy itself; the ratios of
the other FMUs to it show what their models add. The FMUs are timed in turn, one repeat of each
per round, so that load from elsewhere on a shared machine falls on every row alike. Prints
figures only, no pass/fail.

    .venv/bin/python scripts/bench_fmpy.py [--steps N] [--repeats R] [FMU[:name=int] ...]

`FMU:name=int` sets an Integer parameter before initialisation, e.g.
`dist/FWMAVPlant.fmu:model=1` for the identified plant.
"""

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

REPO = Path(__file__).resolve().parents[1]
DIST = REPO / "dist"
DEFAULT = [
    f"{DIST / 'FWMAVTrivial.fmu'}",
    f"{DIST / 'FWMAVPlant.fmu'}",
    f"{DIST / 'FWMAVPlant.fmu'}:model=1",
    f"{DIST / 'FWMAVController.fmu'}",
]
H = 0.01


class Bench:
    """One instantiated FMU with one Integer parameter optionally set; `run` times one repeat."""

    def __init__(self, spec: str, tmp: str):
        path, _, setting = spec.partition(":")
        self.path = Path(path)
        self.label = self.path.stem + (f" {setting}" if setting else "")
        md = read_model_description(str(self.path))
        by_name = {v.name: v for v in md.modelVariables}
        self.integer = []
        if setting:
            name, _, value = setting.partition("=")
            if name not in by_name or by_name[name].type not in ("Integer", "Enumeration"):
                raise SystemExit(f"{self.path.name} has no Integer variable {name!r} (in {spec!r})")
            if not value.lstrip("-").isdigit():
                raise SystemExit(f"{name} needs an integer value, e.g. {name}=1 (in {spec!r})")
            self.integer = [(by_name[name].valueReference, int(value))]
        real = [v for v in md.modelVariables if v.type == "Real"]
        inputs = [v for v in real if v.causality == "input"]
        self.outputs = [v.valueReference for v in real if v.causality == "output"]
        self.input_vr = [inputs[0].valueReference] if inputs else []
        self.input_value = [float(inputs[0].start or 0.0)] if inputs else []
        self.slave = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(self.path), tmp),
                               modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bench")
        self.slave.instantiate()
        self.started = False
        self.per_step: list[float] = []

    def run(self, steps: int) -> None:
        slave = self.slave
        if self.started:
            slave.reset()
        self.started = True
        slave.setupExperiment(startTime=0.0)
        for vr, value in self.integer:
            slave.setInteger([vr], [value])
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        vr, value, outputs = self.input_vr, self.input_value, self.outputs
        set_real, do_step, get_real = slave.setReal, slave.doStep, slave.getReal
        t0 = time.perf_counter()
        for k in range(steps):
            if vr:
                set_real(vr, value)
            do_step(k * H, H)
            get_real(outputs)
        self.per_step.append((time.perf_counter() - t0) / steps * 1e6)

    def close(self) -> None:
        self.slave.terminate()
        self.slave.freeInstance()


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("fmus", nargs="*", default=DEFAULT)
    ap.add_argument("--steps", type=int, default=20_000)
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()

    missing = sorted({p for p in (s.partition(":")[0] for s in args.fmus) if not Path(p).is_file()})
    if missing:
        print(f"missing: {', '.join(missing)} (run `cargo run --release -- dist --trivial`)", file=sys.stderr)
        return 2

    with tempfile.TemporaryDirectory() as root:
        benches = []
        try:
            for i, spec in enumerate(args.fmus):
                benches.append(Bench(spec, tempfile.mkdtemp(dir=root, prefix=f"{i}-")))
            for _ in range(args.repeats):
                for b in benches:
                    b.run(args.steps)
        finally:
            for b in benches:
                b.close()

    base = next((min(b.per_step) for b in benches if b.path.stem == "FWMAVTrivial"), None)
    print(f"{args.steps} steps of setReal + doStep({H}) + getReal(outputs), best and median of "
          f"{args.repeats}, the FMUs taken in turn")
    print(f"{'FMU':<26}{'us/step best':>14}{'median':>10}{'x trivial':>11}")
    for b in benches:
        best = min(b.per_step)
        ratio = f"{best / base:.2f}" if base else "-"
        print(f"{b.label:<26}{best:>14.2f}{statistics.median(b.per_step):>10.2f}{ratio:>11}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
