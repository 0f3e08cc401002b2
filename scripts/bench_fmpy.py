#!/usr/bin/env python3
"""Time one co-simulation step of each FMU through FMPy's FMU2Slave.

Each step is what a master does: setReal(one input) + doStep(0.01) + getReal(all Real outputs).
The trivial FMU (y = u) measures the cost of the FMI layer and of FMPy itself; the ratios of
the other FMUs to it show what their models add. Prints figures only, no pass/fail.

    .venv/bin/python scripts/bench_fmpy.py [--steps N] [FMU ...]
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
DEFAULT = [REPO / "dist" / n for n in ("FWMAVTrivial.fmu", "FWMAVPlant.fmu", "FWMAVController.fmu")]
H = 0.01


def bench(path: Path, steps: int, repeats: int) -> tuple[float, float]:
    """(best, median) microseconds per step over `repeats` runs; the best is the least disturbed."""
    md = read_model_description(str(path))
    real = [v for v in md.modelVariables if v.type == "Real"]
    inputs = [v for v in real if v.causality == "input"]
    outputs = [v.valueReference for v in real if v.causality == "output"]
    with tempfile.TemporaryDirectory() as tmp:
        slave = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(path), tmp),
                          modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bench")
        slave.instantiate()
        per_step = []
        try:
            for r in range(repeats):
                if r:
                    slave.reset()
                slave.setupExperiment(startTime=0.0)
                slave.enterInitializationMode()
                slave.exitInitializationMode()
                vr = [inputs[0].valueReference] if inputs else []
                value = [float(inputs[0].start or 0.0)] if inputs else []
                set_real, do_step, get_real = slave.setReal, slave.doStep, slave.getReal
                t0 = time.perf_counter()
                for k in range(steps):
                    if vr:
                        set_real(vr, value)
                    do_step(k * H, H)
                    get_real(outputs)
                per_step.append((time.perf_counter() - t0) / steps * 1e6)
        finally:
            slave.terminate()
            slave.freeInstance()
    return min(per_step), statistics.median(per_step)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("fmus", nargs="*", type=Path, default=DEFAULT)
    ap.add_argument("--steps", type=int, default=20_000)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()

    missing = [str(p) for p in args.fmus if not p.is_file()]
    if missing:
        print(f"missing: {', '.join(missing)} (run `cargo run --release -- dist --trivial`)", file=sys.stderr)
        return 2

    results = [(p.stem, *bench(p, args.steps, args.repeats)) for p in args.fmus]
    base = next((best for name, best, _ in results if name == "FWMAVTrivial"), None)
    print(f"{args.steps} steps of setReal + doStep({H}) + getReal(outputs), best and median of {args.repeats}")
    print(f"{'FMU':<22}{'us/step best':>14}{'median':>10}{'x trivial':>11}")
    for name, best, median in results:
        ratio = f"{best / base:.2f}" if base else "-"
        print(f"{name:<22}{best:>14.2f}{median:>10.2f}{ratio:>11}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
