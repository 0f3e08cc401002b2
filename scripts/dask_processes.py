"""A Dask cluster of separate processes on this machine, started as a user starts one by hand:
one `dask scheduler` and `dask worker` processes, each in its own working directory, with no
PYTHONPATH, so that none of them can import this project's modules. For the tests and the
benchmark of scripts/sweep.py:

    with dask_processes.cluster(Path("/tmp/c"), workers=2) as c:
        ...  # scripts/sweep.py SPEC --out DIR --scheduler c.address

Every process is stopped when the block ends, also when it ends with an error: SIGTERM to each
process started here (dask closes its workers), then SIGKILL to what is left of it and of its
children, by their ids. They stay in the caller's process group, so that a `timeout` around the
caller stops them too. Each one's output is in ROOT/<name>.log.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

DASK = Path(sys.executable).parent / "dask"


class ClusterError(Exception):
    pass


def _tail(path: Path, lines: int = 15) -> str:
    try:
        return "\n".join(path.read_text(errors="replace").splitlines()[-lines:])
    except OSError:
        return "(no output)"


def _stop(proc: subprocess.Popen, grace: float):
    import psutil  # a dependency of distributed
    try:
        top = psutil.Process(proc.pid)
        tree = [top, *top.children(recursive=True)]  # a worker's nanny starts the worker
    except psutil.NoSuchProcess:
        tree = []
    proc.terminate()
    _, alive = psutil.wait_procs(tree, timeout=grace)
    for p in alive:
        try:
            p.kill()
        except psutil.NoSuchProcess:
            pass
    psutil.wait_procs(alive, timeout=10.0)
    try:
        proc.wait(timeout=10.0)
    except subprocess.TimeoutExpired:
        pass


@dataclass
class Cluster:
    address: str  # the scheduler's
    workers: list  # the `dask worker` processes (subprocess.Popen)

    def worker_cpu_seconds(self) -> float:
        """CPU time the workers have used so far: each `dask worker`, the worker process its
        nanny started, and what they ran and waited for (the tasks' fwmav processes)."""
        import psutil  # a dependency of distributed
        total = 0.0
        for proc in self.workers:
            try:
                top = psutil.Process(proc.pid)
                for p in [top, *top.children(recursive=True)]:
                    t = p.cpu_times()
                    total += t.user + t.system + t.children_user + t.children_system
            except psutil.NoSuchProcess:
                pass
        return total


@contextmanager
def cluster(root: Path, workers: int = 2, threads: int = 1, timeout: float = 120.0):
    """Start the scheduler on 127.0.0.1 (a free port) and `workers` worker processes of `threads`
    threads; yield the Cluster once every worker has joined (within `timeout` s)."""
    root.mkdir(parents=True, exist_ok=True)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    procs: list[tuple[str, subprocess.Popen]] = []

    def start(name: str, args: list) -> subprocess.Popen:
        cwd = root / name
        cwd.mkdir(exist_ok=True)
        with open(root / f"{name}.log", "wb") as log:
            proc = subprocess.Popen([str(DASK), *args], cwd=cwd, env=env, stdin=subprocess.DEVNULL,
                                    stdout=log, stderr=subprocess.STDOUT)
        procs.append((name, proc))
        return proc

    def fail(what: str) -> ClusterError:
        logs = "\n".join(f"--- {name}.log:\n{_tail(root / f'{name}.log')}" for name, _ in procs)
        return ClusterError(f"{what}\n{logs}")

    deadline = time.monotonic() + timeout
    try:
        scheduler_file = root / "scheduler.json"
        scheduler_file.unlink(missing_ok=True)
        scheduler = start("scheduler", ["scheduler", "--host", "127.0.0.1", "--port", "0",
                                        "--no-dashboard", "--scheduler-file", str(scheduler_file)])
        while not scheduler_file.exists():
            if scheduler.poll() is not None or time.monotonic() > deadline:
                raise fail(f"the scheduler did not start (exit code {scheduler.poll()})")
            time.sleep(0.1)
        address = None
        while address is None:
            try:
                address = json.loads(scheduler_file.read_text())["address"]
            except (ValueError, KeyError):  # being written
                time.sleep(0.1)
        started = [start(f"worker{i}", ["worker", address, "--nworkers", "1", "--nthreads",
                                        str(threads), "--local-directory", str(root / f"worker{i}"),
                                        "--no-dashboard"])
                   for i in range(workers)]
        from distributed import Client
        with Client(address, timeout=max(deadline - time.monotonic(), 1.0)) as client:
            try:
                client.wait_for_workers(workers, timeout=max(deadline - time.monotonic(), 1.0))
            except TimeoutError:
                raise fail(f"{workers} workers did not join in {timeout:.0f} s") from None
        yield Cluster(address, started)
    finally:
        for _, proc in reversed(procs):
            _stop(proc, grace=20.0)
