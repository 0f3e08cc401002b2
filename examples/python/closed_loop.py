#!/usr/bin/env python3
"""The two FMUs in a closed loop in FMPy: the altitude controller flies the plant.

Loads dist/FWMAVPlant.fmu and dist/FWMAVController.fmu (`cargo run --release -- dist` writes
them), connects the plant's altitude, attitude and body rates to the controller and the
controller's four wing amplitudes to the plant, and steps both at h = 0.01 s, the communication
step the controller was tuned at, for one of the controller's built-in references. Both FMUs
start from rest at 0 m with the wings at the controller's hover trim, as `fwmav paper` starts
them, and the loop couples them as its master does (read every output, set every input, step
both), so the RMSE it prints equals `fwmav paper`'s for the same run.

Prints `rmse,<m>` (over t = 0, h, ..., T - h) and writes the run as a CSV (t, reference,
altitude, amp_1) and as an SVG plot of reference and altitude against time.

    .venv/bin/python examples/python/closed_loop.py [--reference 3] [--law 0] [--plumbing 1]
        [--model 0] [--duration 40] [--plot PATH.svg] [--csv PATH.csv]
"""

from __future__ import annotations

import argparse
import math
import tempfile
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

DIST = Path(__file__).resolve().parents[2] / "dist"
H = 0.01  # s: the communication step the controller was tuned at
SENSORS = ["altitude", "roll", "pitch", "w_bx", "w_by", "w_bz"]  # plant -> controller
AMPS = ["amp_1", "amp_2", "amp_3", "amp_4"]  # controller -> plant


def load(path: Path, unpack_to: str, **starts: float | int) -> tuple[FMU2Slave, dict]:
    """An initialized instance of the FMU with the given start values, and its value references."""
    md = read_model_description(str(path))
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(path), unpack_to),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName=path.stem)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    for name, value in starts.items():
        (fmu.setInteger if isinstance(value, int) else fmu.setReal)([vr[name]], [value])
    fmu.exitInitializationMode()
    return fmu, vr


def hover_amplitude(controller: Path) -> float:
    """The controller's hover trim (deg), the plant's amplitude at rest."""
    md = read_model_description(str(controller))
    return float(next(v.start for v in md.modelVariables if v.name == "hover_amplitude"))


def fly(args, unpack: str) -> list[tuple[float, float, float, float]]:
    """Rows (t_k, r(t_k), z(t_k), amp_1(t_k)) for k = 0..N-1."""
    plant_fmu, controller_fmu = DIST / "FWMAVPlant.fmu", DIST / "FWMAVController.fmu"
    plant, pv = load(plant_fmu, f"{unpack}/plant", model=args.model,
                     amplitude_0=hover_amplitude(controller_fmu))
    ctl, cv = load(controller_fmu, f"{unpack}/controller", law=args.law,
                   plumbing=args.plumbing, reference=args.reference)
    rows = []
    for k in range(round(args.duration / H)):
        # Every output refers to t_k: the plant's altitude z(t_k) and the controller's
        # reference_value r(t_k), the reference at the end of the step that ended at t_k.
        y = plant.getReal([pv[n] for n in SENSORS])
        u = ctl.getReal([cv[n] for n in AMPS])
        [r] = ctl.getReal([cv["reference_value"]])
        rows.append((k * H, r, y[0], u[0]))
        ctl.setReal([cv[n] for n in SENSORS], y)
        plant.setReal([pv[n] for n in AMPS], u)
        ctl.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
        plant.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
    for fmu in (ctl, plant):
        fmu.terminate()
        fmu.freeInstance()
    return rows


def svg(rows, title: str) -> str:
    """Reference and altitude against time, as a self-contained SVG."""
    w, h, pad = 800, 400, 50
    t_end = rows[-1][0] or 1.0
    lo = min(min(r[1], r[2]) for r in rows)
    hi = max(max(r[1], r[2]) for r in rows)
    lo, hi = (lo - 0.5, hi + 0.5) if hi - lo < 1e-9 else (lo, hi)

    def line(col: int, colour: str) -> str:
        pts = " ".join(f"{pad + (w - 2 * pad) * r[0] / t_end:.1f},"
                       f"{h - pad - (h - 2 * pad) * (r[col] - lo) / (hi - lo):.1f}" for r in rows)
        return f'<polyline fill="none" stroke="{colour}" stroke-width="1.5" points="{pts}"/>'

    return "\n".join([
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}">',
        f'<rect width="{w}" height="{h}" fill="white"/>',
        f'<rect x="{pad}" y="{pad}" width="{w - 2 * pad}" height="{h - 2 * pad}" fill="none" '
        'stroke="black"/>',
        f'<text x="{w / 2}" y="30" text-anchor="middle" font-family="sans-serif">{title}</text>',
        f'<text x="{pad}" y="{h - 20}" font-family="sans-serif">0 s</text>',
        f'<text x="{w - pad}" y="{h - 20}" text-anchor="end" font-family="sans-serif">'
        f'{t_end + H:g} s</text>',
        f'<text x="5" y="{pad + 5}" font-family="sans-serif">{hi:.2f} m</text>',
        f'<text x="5" y="{h - pad}" font-family="sans-serif">{lo:.2f} m</text>',
        line(1, "grey"), line(2, "blue"),
        f'<text x="{w - pad}" y="{pad - 8}" text-anchor="end" font-family="sans-serif">'
        '<tspan fill="grey">reference</tspan> <tspan fill="blue">altitude</tspan></text>',
        "</svg>", ""])


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--reference", type=int, default=3,
                   help="the controller's built-in reference, 1..6 (default 3, the square wave)")
    p.add_argument("--law", type=int, default=0, help="0 adaptive fuzzy (default) ... 4")
    p.add_argument("--plumbing", type=int, default=1, help="0 plain, 1 shared (default)")
    p.add_argument("--model", type=int, default=0, help="plant: 0 physics (default), 1 identified")
    p.add_argument("--duration", type=float, default=40.0, help="s (default 40)")
    p.add_argument("--plot", type=Path, help="SVG to write (default: a temporary directory)")
    p.add_argument("--csv", type=Path, help="CSV of the run to write (default: beside the plot)")
    args = p.parse_args(argv)
    if not 1 <= args.reference <= 6:
        p.error("--reference must be 1..6 (0, the altitude_ref input, needs a master to set it)")
    with tempfile.TemporaryDirectory(prefix="closed_loop_") as unpack:
        rows = fly(args, unpack)
    rmse = math.sqrt(sum((r - z) ** 2 for _, r, z, _ in rows) / len(rows))
    plot = args.plot or Path(tempfile.mkdtemp(prefix="fwmav_closed_loop_")) / "closed_loop.svg"
    csv = args.csv or plot.with_suffix(".csv")
    plot.write_text(svg(rows, f"reference {args.reference}, law {args.law}, model {args.model}: "
                              f"RMSE {rmse:.4f} m"))
    csv.write_text("t,reference,altitude,amp_1\n"
                   + "".join(f"{t:.2f},{r!r},{z!r},{a!r}\n" for t, r, z, a in rows))
    print(f"rmse,{rmse!r}")
    print(f"wrote {plot} and {csv}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
