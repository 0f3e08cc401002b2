#!/usr/bin/env python3
"""Runs per second per worker core of scripts/sweep.py on a Dask cluster, beside `fwmav sweep
--jobs 1` on this machine, on the same spec.

    .venv/bin/python scripts/bench_sweep.py                      # 1 worker of 1 thread
    .venv/bin/python scripts/bench_sweep.py --workers 2 --rounds 5
    .venv/bin/python scripts/bench_sweep.py --scheduler tcp://host:8786   # a running cluster
    .venv/bin/python scripts/bench_sweep.py --fmpy               # and the FMPy engine once

The cluster is real (scripts/dask_processes.py: a `dask scheduler` and `dask worker` processes in
their own directories) unless --scheduler names one. The spec: 40 s runs of the three controllers
on the six paper references with altitude noise, crossed with --seeds noise seeds (216 runs by
default). Each round runs the local sweep and the cluster sweep in turn (the order alternates, so
that load from elsewhere falls on both alike), each into a new directory, and reads the rate each
prints for its runs (`N runs in S s`: from the first run to the last result, without the process
start, the spec check and the summary; for the cluster also without shipping the binary, the FMUs
and the spec to the workers, a one-off cost per sweep shown beside it), and times the whole
command too. Per worker core is the cluster's rate over the workers' threads; the ratio is that
over the rate of `fwmav sweep --jobs 1`, and the target is at least 0.8. With more than one
worker thread on this machine, `fwmav sweep --jobs N` on as many threads runs too: on a shared
2-core machine the cores themselves are what N threads share, cluster or not.
"""

from __future__ import annotations

import argparse
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

SCRIPTS = Path(__file__).resolve().parent
sys.path.insert(0, str(SCRIPTS))
import dask_processes  # noqa: E402
import sweep  # noqa: E402

RATE = re.compile(r"^(\d+) runs in ([0-9.]+) s", re.MULTILINE)
SHIPPED = re.compile(r"^shipped [0-9.]+ MB to \d+ worker\(s\) in ([0-9.]+) s", re.MULTILINE)
TARGET = 0.8


def spec_text(seeds: int) -> str:
    return ("duration = 40.0\n[fixed]\n\"noise.altitude\" = 0.01\n[grid]\n"
            "law = [\"pid\", \"adaptive_fuzzy\", \"fixed_fuzzy\"]\nreference = [1, 2, 3, 4, 5, 6]\n"
            f"\"noise.seed\" = [{', '.join(str(s) for s in range(seeds))}]\n")


@dataclass
class Timing:
    runs: float  # runs/s of the runs, as the command prints it
    shipped: float  # the same with the shipping of the files to the workers (sweep.py)
    command: float  # runs/s of the whole command
    cpu: float | None  # runs per CPU second of the cores that did the runs


def timed(cmd: list, runs: int, cpu_seconds) -> Timing:
    """Run `cmd`, which does `runs` runs; `cpu_seconds()` reads the CPU time of what does them."""
    cpu, start = cpu_seconds(), time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True)
    wall, cpu = time.perf_counter() - start, cpu_seconds() - cpu
    if proc.returncode != 0:
        sys.exit(f"{' '.join(map(str, cmd))} failed:\n{proc.stdout}\n{proc.stderr}")
    got = RATE.search(proc.stdout)
    if got is None or int(got[1]) != runs:
        sys.exit(f"{' '.join(map(str, cmd))} did not do {runs} runs:\n{proc.stdout}")
    shipped = SHIPPED.search(proc.stdout)
    seconds = float(got[2])
    shipping = float(shipped[1]) if shipped else 0.0
    return Timing(runs / seconds, runs / (seconds + shipping), runs / wall,
                  runs / cpu if cpu > 0 else None)


def children_cpu_seconds() -> float:
    """CPU time of this process's children that have ended (a local fwmav)."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--workers", type=int, default=1, help="worker processes to start (default 1)")
    ap.add_argument("--threads", type=int, default=1, help="threads per worker (default 1)")
    ap.add_argument("--scheduler", help="a running cluster instead (its threads count as cores)")
    ap.add_argument("--seeds", type=int, default=12, help="noise seeds: 18 runs each (default 12)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--chunk-size", type=int, default=None, help="passed to scripts/sweep.py")
    ap.add_argument("--fmpy", action="store_true",
                    help="also the FMPy engine, once, on 2 seeds (36 runs)")
    ap.add_argument("--fwmav", type=Path, default=sweep.FWMAV)
    ap.add_argument("--dist", type=Path, default=sweep.DIST)
    args = ap.parse_args(argv)
    for name in ("workers", "threads", "seeds", "rounds"):
        if getattr(args, name) < 1:
            ap.error(f"--{name} must be at least 1")
    if not args.fwmav.is_file():
        ap.error(f"{args.fwmav} is missing: build it with `cargo build --release`")

    tmp = Path(tempfile.mkdtemp(prefix="bench_sweep_"))
    spec = tmp / "bench.toml"
    spec.write_text(spec_text(args.seeds))
    runs = 18 * args.seeds
    def local_cmd(out, jobs):
        return [args.fwmav, "sweep", spec, "--out", out, "--jobs", str(jobs), "--no-plots",
                "--no-build", "--dist", args.dist]

    def dask_cmd(out, address, engine="rust", spec=spec):
        extra = ["--chunk-size", str(args.chunk_size)] if args.chunk_size else []
        return [sys.executable, SCRIPTS / "sweep.py", spec, "--out", out, "--scheduler", address,
                "--engine", engine, "--no-plots", "--dist", args.dist, "--fwmav", args.fwmav,
                *extra]

    def bench(address: str, cores: int, worker_cpu_seconds=None):
        """`worker_cpu_seconds`: of the cluster's workers, when they run on this machine."""
        # (name, command for an output directory, cores it runs on, its CPU time so far)
        cluster_cpu = worker_cpu_seconds or (lambda: 0.0)
        contenders = [("fwmav --jobs 1", lambda out: local_cmd(out, 1), 1, children_cpu_seconds),
                      ("cluster", lambda out: dask_cmd(out, address), cores, cluster_cpu)]
        if worker_cpu_seconds and cores > 1:  # the local engine on as many threads
            contenders.append((f"fwmav --jobs {cores}", lambda out: local_cmd(out, cores), cores,
                               children_cpu_seconds))
        print(f"{runs} runs of 40 s; cluster {address} with {cores} worker thread(s); "
              f"{args.rounds} rounds. Per core: runs/s of the runs (for the cluster also with "
              "the shipping), of the whole command, and runs per CPU second", flush=True)
        wall, cpu = [], []
        got: dict = {}
        for k in range(args.rounds):
            # In turn, the order turned each round, so that load from elsewhere falls on all.
            for name, cmd, n, cpu_seconds in (contenders if k % 2 == 0 else contenders[::-1]):
                t = timed(cmd(tmp / f"{k}-{n}-{name[0]}"), runs, cpu_seconds)
                got[name] = t
                shipped = f" (with the shipping {t.shipped / n:.1f})" if name == "cluster" else ""
                per_cpu = "n/a" if t.cpu is None else f"{t.cpu:.1f}"
                print(f"  round {k + 1} {name:<15} {t.runs / n:5.1f} runs/s{shipped:<24} "
                      f"command {t.command / n:5.1f}   per CPU s {per_cpu}", flush=True)
            wall.append(got["cluster"].runs / cores / got["fwmav --jobs 1"].runs)
            if worker_cpu_seconds:
                cpu.append(got["cluster"].cpu / got["fwmav --jobs 1"].cpu)
        def spread(xs):
            return f"median {statistics.median(xs):.2f} ({min(xs):.2f}-{max(xs):.2f})"
        line = f"ratio cluster per core / fwmav --jobs 1: runs/s {spread(wall)}"
        if cpu:
            line += f", runs per CPU s {spread(cpu)}"
        print(f"{line}; target >= {TARGET}", flush=True)
        if args.fmpy:
            small = tmp / "fmpy.toml"
            small.write_text(spec_text(2))
            t = timed(dask_cmd(tmp / "fmpy", address, "fmpy", small), 36, cluster_cpu)
            per_cpu = "" if t.cpu is None or not worker_cpu_seconds else f", {t.cpu:.1f} per CPU s"
            print(f"FMPy engine, 36 runs: {t.runs / cores:.1f} runs/s per worker core "
                  f"({t.command / cores:.1f} for the whole command){per_cpu}", flush=True)

    if args.scheduler:
        from distributed import Client
        with Client(args.scheduler, timeout="60s") as client:
            workers = client.scheduler_info(n_workers=-1)["workers"].values()
            cores = sum(w["nthreads"] for w in workers)
        bench(args.scheduler, cores)
    else:
        with dask_processes.cluster(tmp / "cluster", args.workers, args.threads) as c:
            bench(c.address, args.workers * args.threads, c.worker_cpu_seconds)
    return 0


if __name__ == "__main__":
    sys.exit(main())
