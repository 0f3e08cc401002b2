#!/usr/bin/env python3
"""`fwmav sweep SPEC --out DIR` on a Dask cluster (dask.distributed).

    .venv/bin/python scripts/sweep.py examples/robustness.toml --out results/sweep_dask
    .venv/bin/python scripts/sweep.py SPEC --out DIR --workers 2                   # a local cluster
    .venv/bin/python scripts/sweep.py SPEC --out DIR --scheduler tcp://host:8786   # a running one
    .venv/bin/python scripts/sweep.py SPEC --out DIR --engine fmpy                 # FMPy instead

The Rust sweep engine does the work. This script ships the `fwmav` binary, the packaged FMUs, the
spec and the files it names to the workers; each task runs `fwmav sweep SPEC --runs LIST --jobs 1`
on a chunk of the spec's runs, in the worker's own directory, and hands back its rows. The runs,
their ids, every check of the spec and every row are fwmav's: `fwmav sweep --plan` says what is to
do, the chunks' rows are appended to DIR/runs.csv as they come back, and `fwmav sweep --summarize`
writes summary.csv and the plots. So runs.csv (in the order the runs finish) and summary.csv are
what `fwmav sweep SPEC --out DIR` writes, for any spec fwmav takes.

`--engine fmpy` runs each run through FMPy instead: scripts/sweep_fmpy.py, an independent master to
check the Rust engine against (it knows the spec keys it names; the runs still come from the plan).

No task needs a module of this project on the scheduler or the workers: the task functions travel
by value (cloudpickle) and what they run travels as data. The scheduler needs `distributed`; the
workers the packages of scripts/requirements.txt and this machine's OS and CPU (for the binaries).

Failures fail: a failed run is recorded with its status (with the FMU's own message), the command
exits non-zero saying how many failed, and no summary is written of failures alone. The same
command again resumes: runs done are kept, failed or missing ones are done again.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import logging
import math
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

SCRIPTS = Path(__file__).resolve().parent
REPO = SCRIPTS.parent
DIST = REPO / "dist"
FWMAV = REPO / "target" / "release" / "fwmav"
FMU_FILES = ("FWMAVPlant.fmu", "FWMAVController.fmu")
FMPY_ENGINE = ("sweep_fmpy.py", "paper_masters.py")  # shipped as source for --engine fmpy
ENGINES = ("rust", "fmpy")
# A chunk's fwmav start (unpacking and loading both FMUs) costs about as much as 200 s of flight:
# CHUNKS_PER_THREAD chunks per worker thread (few, for that cost; not one, so that a slow worker
# holds up little), each flying at most MAX_FLIGHT s (so that a lost or late chunk costs little).
CHUNKS_PER_THREAD = 2
MAX_FLIGHT = 16000.0


class SweepError(Exception):
    """What stops a sweep before it runs, in fwmav's words where they are fwmav's."""


# --- the plan (`fwmav sweep --plan`) ------------------------------------------------------------

@dataclass
class Plan:
    runs: int  # runs in the spec
    done: int  # already in runs.csv
    redo: int  # failed runs dropped from runs.csv, to be done again
    header: str  # runs.csv's first line
    duration: float
    step: float
    files: list  # files the runs name, relative to the spec's directory
    todo: list  # (position in the spec, start of its runs.csv row, settings)


def fwmav_sweep(fwmav: Path, spec: Path, out: Path, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(fwmav), "sweep", str(spec), "--out", str(out), *args],
                          capture_output=True, text=True)


def plan(fwmav: Path, spec: Path, out: Path) -> Plan:
    """What is still to do in `out` (which fwmav prepares as a run would)."""
    proc = fwmav_sweep(fwmav, spec, out, "--plan")
    if proc.returncode != 0:
        said = proc.stderr.strip().removeprefix("fwmav: error: ")
        raise SweepError(said or f"`fwmav sweep --plan` exited with {proc.returncode}")
    lines = proc.stdout.splitlines()
    if not lines:
        raise SweepError(f"`fwmav sweep --plan` printed no plan: {proc.stderr.strip()}")
    head = json.loads(lines[0])
    todo = [(r["index"], r["prefix"], r["settings"]) for r in map(json.loads, lines[1:])]
    return Plan(head["runs"], head["done"], head["redo"], head["header"], head["duration"],
                head["step"], head["files"], todo)


def format_runs(positions: list) -> str:
    """`--runs` of fwmav: consecutive positions as ranges."""
    parts, i = [], 0
    while i < len(positions):
        j = i
        while j + 1 < len(positions) and positions[j + 1] == positions[j] + 1:
            j += 1
        parts.append(str(positions[i]) if i == j else f"{positions[i]}-{positions[j]}")
        i = j + 1
    return ",".join(parts)


# --- what the workers get ------------------------------------------------------------------------

def without_debug_info(binary: Path) -> bytes:
    """The binary without its debug info (`strip --strip-debug`, binutils): 6 MB of fwmav's 43,
    which every worker receives. As it is where there is no `strip`."""
    strip = shutil.which("strip")
    if strip:
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / binary.name
            if subprocess.run([strip, "--strip-debug", "-o", str(out), str(binary)],
                              capture_output=True).returncode == 0:
                return out.read_bytes()
    return binary.read_bytes()


def payload(engine: str, fwmav: Path, dist: Path, spec: Path, files: list) -> dict:
    """Everything a worker needs, as files (relative path -> bytes), and their digest, under which
    each worker keeps one copy. The spec's directory is `spec/` (deeper when the spec names files
    above it, so that they stay inside)."""
    ups = [Path(os.path.normpath(f)).parts.count("..") for f in files]
    spec_dir = "/".join(["spec"] + ["up"] * max(ups, default=0))
    blobs = {f"dist/{name}": (dist / name).read_bytes() for name in FMU_FILES}
    blobs[f"{spec_dir}/{spec.name}"] = spec.read_bytes()
    for f in files:
        blobs[os.path.normpath(f"{spec_dir}/{f}")] = (spec.parent / f).read_bytes()
    if engine == "rust":
        blobs["bin/fwmav"] = without_debug_info(fwmav)
    else:
        for module in FMPY_ENGINE:
            blobs[f"python/{module}"] = (SCRIPTS / module).read_bytes()
    digest = hashlib.sha256()
    for name in sorted(blobs):
        digest.update(name.encode() + b"\0" + hashlib.sha256(blobs[name]).digest())
    return {"digest": digest.hexdigest(), "blobs": blobs, "spec": f"{spec_dir}/{spec.name}",
            "spec_dir": spec_dir, "platform": [platform.system(), platform.machine()]}


# --- on a worker (these functions travel by value: they use nothing of this project's) ----------

def unpack(shipped: dict) -> Path:
    """The shipped files in this worker's own directory, written once per worker."""
    import os
    import platform
    import shutil
    import tempfile
    from pathlib import Path

    here = [platform.system(), platform.machine()]
    if here != list(shipped["platform"]):
        theirs = "/".join(shipped["platform"])
        raise RuntimeError(f"this worker runs {'/'.join(here)}, but the binaries shipped to it are "
                           f"for {theirs}: run the sweep from such a machine")
    try:
        from distributed import get_worker
        base = Path(get_worker().local_directory)
    except ValueError:  # not in a worker
        base = Path(tempfile.gettempdir())
    root = base / f"fwmav-{shipped['digest'][:16]}"
    if not root.is_dir():
        # Written aside and renamed into place: another task of this worker may be doing the same.
        tmp = Path(tempfile.mkdtemp(dir=base, prefix=".fwmav-"))
        for rel, data in shipped["blobs"].items():
            path = tmp / rel
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(data)
        if (tmp / "bin" / "fwmav").exists():
            os.chmod(tmp / "bin" / "fwmav", 0o755)
        try:
            os.rename(tmp, root)
        except OSError:
            shutil.rmtree(tmp, ignore_errors=True)
    return root


def where() -> str:
    try:
        from distributed import get_worker
        return f"worker {get_worker().address}"
    except ValueError:
        return "this process"


def rust_chunk(shipped: dict, runs: str, count: int) -> dict:
    """`fwmav sweep --runs RUNS` here: its runs.csv header and rows, and what went wrong when not
    all `count` runs came back."""
    import errno
    import shutil
    import subprocess
    import tempfile
    import time
    from pathlib import Path

    root = unpack(shipped)
    out = Path(tempfile.mkdtemp(dir=root, prefix="chunk-"))
    cmd = [str(root / "bin" / "fwmav"), "sweep", str(root / shipped["spec"]), "--out", str(out),
           "--runs", runs, "--jobs", "1", "--no-plots", "--no-build", "--dist", str(root / "dist")]
    try:
        for attempt in range(10):
            try:
                proc = subprocess.run(cmd, cwd=root / shipped["spec_dir"], capture_output=True,
                                      text=True)
                break
            except OSError as e:
                # Another thread's child may still hold the freshly written binary open.
                if e.errno != errno.ETXTBSY or attempt == 9:
                    raise
                time.sleep(0.05 * (attempt + 1))
        path = out / "runs.csv"
        lines = path.read_text().splitlines() if path.exists() else []
    finally:
        shutil.rmtree(out, ignore_errors=True)
    rows = lines[1:]
    problem = None
    if len(rows) != count:
        said = " | ".join(proc.stderr.strip().splitlines()[-3:])
        problem = (f"{len(rows)} of {count} runs came back from {where()}: fwmav exited with "
                   f"{proc.returncode}: {said}")
    return {"header": lines[0] if lines else None, "rows": rows, "problem": problem}


def fmpy_chunk(shipped: dict, runs: list, duration: float, step: float) -> dict:
    """The runs (start of row, settings) through FMPy here (scripts/sweep_fmpy.py, as shipped)."""
    import importlib
    import sys

    root = unpack(shipped)
    python = str(root / "python")
    for name in ("sweep_fmpy", "paper_masters"):  # another sweep's copies, in a reused worker
        module = sys.modules.get(name)
        if module is not None and not str(module.__file__).startswith(python):
            del sys.modules[name]
    if python not in sys.path:
        sys.path.insert(0, python)
    engine = importlib.import_module("sweep_fmpy")
    spec_dir = root / shipped["spec_dir"]
    rows = [engine.row(root, spec_dir, prefix, settings, duration, step)
            for prefix, settings in runs]
    return {"header": None, "rows": rows, "problem": None}


class ByValue:
    """A task function pickled by value, so that the scheduler, which unpickles the task graph,
    and the workers need no module of this project (a function pickles by reference, as
    `module.name`, and the scheduler once failed with "No module named 'sweep'")."""

    def __init__(self, fn):
        self.fn = fn

    def __call__(self, *args):
        return self.fn(*args)

    def __reduce__(self):
        import cloudpickle
        module = sys.modules[self.fn.__module__]
        if module.__name__ != "__main__":  # cloudpickle sends __main__'s functions by value anyway
            cloudpickle.register_pickle_by_value(module)
        return cloudpickle.loads, (cloudpickle.dumps(self.fn),)


# --- the sweep ----------------------------------------------------------------------------------

def sweep(p: Plan, spec: Path, out: Path, client, *, engine: str = "rust", fwmav: Path = FWMAV,
          dist: Path = DIST, chunk_size: int | None = None, plots: bool = True) -> int:
    """Run the runs of the plan `p` on the Dask `client` into out/runs.csv, then summarize with
    fwmav; returns the exit code (non-zero when a run failed or has no result)."""
    from distributed import as_completed

    runs_path = out / "runs.csv"
    workers = client.scheduler_info(n_workers=-1).get("workers", {})
    threads = sum(w.get("nthreads", 1) for w in workers.values()) or 1
    size = chunk_size or max(1, min(math.ceil(len(p.todo) / (CHUNKS_PER_THREAD * threads)),
                                    math.floor(MAX_FLIGHT / p.duration)))
    chunks = [p.todo[i:i + size] for i in range(0, len(p.todo), size)]
    redo = f" ({p.redo} failed runs dropped from it, to do again)" if p.redo else ""
    print(f"{p.runs} runs in the spec, {p.done} already in {runs_path}{redo}, {len(p.todo)} to do "
          f"on {len(workers)} worker(s) with {threads} thread(s), in {len(chunks)} chunk(s) of up "
          f"to {size}, engine {engine}", flush=True)
    failed = lost = finished = 0
    started = time.perf_counter()
    if chunks:
        files = payload(engine, fwmav, dist, spec, p.files)
        [shipped] = client.scatter([files], broadcast=True)
        started, shipping = time.perf_counter(), time.perf_counter() - started
        megabytes = sum(map(len, files["blobs"].values())) / 1e6
        print(f"shipped {megabytes:.1f} MB to {len(workers)} worker(s) in {shipping:.2f} s",
              flush=True)
        stamp = f"{time.time_ns()}"
        futures = {}
        for i, chunk in enumerate(chunks):
            key = f"fwmav-{engine}-{stamp}-{i}"
            if engine == "rust":
                fut = client.submit(ByValue(rust_chunk), shipped,
                                    format_runs([j for j, _, _ in chunk]), len(chunk),
                                    key=key, pure=False)
            else:
                fut = client.submit(ByValue(fmpy_chunk), shipped,
                                    [(prefix, s) for _, prefix, s in chunk], p.duration, p.step,
                                    key=key, pure=False)
            futures[fut] = chunk
        with open(runs_path, "a", newline="") as f:
            for fut in as_completed(list(futures)):
                chunk = futures[fut]
                try:
                    got = fut.result()
                except Exception as e:  # the task itself failed (a worker died, say)
                    got = {"header": None, "rows": [],
                           "problem": f"the task failed: {type(e).__name__}: {e}"}
                fut.release()
                if got["header"] not in (None, p.header):
                    raise SweepError(f"the workers' fwmav writes the columns {got['header']!r}, "
                                     f"this one {p.header!r}")
                for row in got["rows"]:
                    f.write(row + "\n")
                    failed += not row.endswith(",ok")
                f.flush()
                finished += len(got["rows"])
                if got["problem"]:
                    lost += len(chunk) - len(got["rows"])
                    print(f"  runs {format_runs([j for j, _, _ in chunk])}: {got['problem']}",
                          flush=True)
                now = time.perf_counter()
                rate = finished / max(now - started, 1e-9)
                left = (len(p.todo) - finished - lost) / rate if rate > 0 else math.inf
                print(f"  {finished}/{len(p.todo)} runs, {rate:.2f} runs/s, {left:.0f} s left",
                      flush=True)
    seconds = time.perf_counter() - started
    rate = finished / max(seconds, 1e-9)
    without = f", {lost} without a result" if lost else ""
    print(f"{finished} runs in {seconds:.2f} s after the shipping ({rate:.1f} runs/s, "
          f"{rate / threads:.1f} per worker thread), {failed} failed{without}; wrote {runs_path}",
          flush=True)
    proc = fwmav_sweep(fwmav, spec, out, "--summarize", *([] if plots else ["--no-plots"]))
    print(proc.stdout, end="", flush=True)
    print(proc.stderr, end="", file=sys.stderr, flush=True)
    return proc.returncode


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("spec", type=Path, help="the sweep spec (TOML, as for `fwmav sweep`)")
    ap.add_argument("--out", type=Path, required=True, help="directory for runs.csv and summary.csv")
    ap.add_argument("--scheduler", help="address of a running Dask scheduler (default: start a "
                    "local cluster)")
    ap.add_argument("--workers", type=int, default=None,
                    help="worker processes of the local cluster (default: all cores)")
    ap.add_argument("--engine", choices=ENGINES, default="rust",
                    help="rust: fwmav on chunks of runs (default); fmpy: the FMPy reference")
    ap.add_argument("--chunk-size", type=int, default=None,
                    help=f"runs per task (default: {CHUNKS_PER_THREAD} tasks per worker thread, "
                    f"each at most {MAX_FLIGHT:.0f} s of flight)")
    ap.add_argument("--no-plots", action="store_true", help="no PNG plots beside summary.csv")
    ap.add_argument("--dist", type=Path, default=DIST, help="directory of the packaged FMUs")
    ap.add_argument("--fwmav", type=Path, default=FWMAV, help="the fwmav binary (plans, runs on "
                    "the workers with --engine rust, summarizes)")
    args = ap.parse_args(argv)

    def refuse(message: str) -> int:
        print(f"error: {message}", file=sys.stderr)
        return 2

    if not args.fwmav.is_file():
        return refuse(f"{args.fwmav} is missing: build it with `cargo build --release`")
    missing = [str(args.dist / f) for f in FMU_FILES if not (args.dist / f).is_file()]
    if missing:
        return refuse(f"missing {', '.join(missing)}: run `cargo run --release -- dist` first")
    for name, value in (("--workers", args.workers), ("--chunk-size", args.chunk_size)):
        if value is not None and value < 1:
            return refuse(f"{name} must be at least 1")
    try:
        p = plan(args.fwmav, args.spec, args.out)  # a bad spec is refused before Dask starts
    except SweepError as e:
        return refuse(str(e))
    if args.engine == "fmpy":
        import sweep_fmpy
        unknown = sorted({k for _, _, s in p.todo for k in sweep_fmpy.unknown_keys(s)})
        if unknown:
            return refuse(f"the FMPy engine does not know {', '.join(unknown)}: use --engine rust")

    from distributed import Client, LocalCluster
    options = dict(engine=args.engine, fwmav=args.fwmav, dist=args.dist,
                   chunk_size=args.chunk_size, plots=not args.no_plots)
    try:
        if args.scheduler:
            try:
                client = Client(args.scheduler, timeout="60s")
            except OSError as e:  # TimeoutError too
                return refuse(f"cannot reach the Dask scheduler at {args.scheduler}: {e}")
            with client:
                return sweep(p, args.spec, args.out, client, **options)
        n = args.workers or os.cpu_count() or 1
        with LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                          dashboard_address=None, silence_logs=logging.ERROR) as cluster, \
                Client(cluster) as client:
            return sweep(p, args.spec, args.out, client, **options)
    except SweepError as e:
        return refuse(str(e))


if __name__ == "__main__":
    sys.exit(main())
