#!/usr/bin/env python3
"""Benchmark the `fuzzy` crate's FCM against scikit-fuzzy 0.5.0 `cmeans` on the same problem.

Both start from the same membership matrix U0 and stop on the same rule (Frobenius norm of the
change of U below `--error`), so they walk the same iterates: the objectives must agree to
1e-6 relative and the iteration counts should be equal.

The data are paper-shaped product-space data (10,000 x 10): four sinusoidal flapping
amplitudes in [-90, 90] deg and six smooth outputs (first-order responses of nonlinear
combinations of the amplitudes), every column z-scored. `--data FILE.csv` uses your own
(one sample per row) instead.

Four configurations are timed: scikit-fuzzy with BLAS pinned to one thread (the anchor) and
with the default BLAS threads, each in its own process (BLAS reads its thread count at load
time); and the Rust FCM single-threaded (FWMAV_FCM_THREADS=1) and with its automatic thread
count (all cores, for a problem this size). Each configuration counts its fastest of
--repeat runs; --rounds repeats the whole comparison, and the best round per configuration is
reported (the machine may be shared), with every round's figures alongside.

Needs numpy and scikit-fuzzy 0.5.0, which imports scipy, packaging and networkx without
declaring them; scripts/requirements-bench.txt pins them all:

    python3 -m venv .venv && .venv/bin/pip install -r scripts/requirements-bench.txt

The Rust side is `fuzzy/examples/fcm_bench.rs`: pass its binary with --rust-bin, or the script
builds it with cargo (release).

    .venv/bin/python scripts/bench_fcm.py [--rust-bin PATH] [--seed 1] [--repeat 5] [--rounds 3]
        [--json-out FILE]
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

# Children get the environment as it was, plus their own BLAS setting.
_ORIG_ENV = dict(os.environ)
_BLAS_VARS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")
# The anchor is single-threaded scikit-fuzzy (like the Rust side run with one thread);
# --blas-threads overrides. Must be set before numpy loads.
if "--blas-threads" in sys.argv:
    _threads = sys.argv[sys.argv.index("--blas-threads") + 1]
else:
    _threads = "1"
if _threads != "default":
    for _var in _BLAS_VARS:
        os.environ[_var] = _threads

import numpy as np  # noqa: E402

REPO = Path(__file__).resolve().parent.parent


def paper_shaped_data(n=10_000, dt=0.01, seed=1, case="phased"):
    """case "phased": one 0.05 Hz sweep on all four actuators (as in the paper) with phase
    offsets so they are not identical; FCM finds structure. case "independent": four sweeps
    of unrelated periods; in 10-D with m = 2 FCM collapses to the trivial partition."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) * dt
    if case == "phased":
        freqs = np.full(4, 0.05)
        phases = np.array([0.0, 0.5, 1.0, 1.5])
    else:
        freqs = np.array([0.05, 0.07, 0.11, 0.13]) * (1 + 0.1 * rng.random(4))
        phases = 2 * np.pi * rng.random(4)
    amp = 90.0 * np.sin(2 * np.pi * freqs[None, :] * t[:, None] + phases[None, :])
    a = np.deg2rad(amp)
    lift = a**2  # lift grows with the square of the amplitude
    drives = np.column_stack(
        [
            lift.sum(axis=1) - 2.0,  # heave
            (lift[:, 0] + lift[:, 1]) - (lift[:, 2] + lift[:, 3]),  # roll
            (lift[:, 0] + lift[:, 2]) - (lift[:, 1] + lift[:, 3]),  # pitch
            a[:, 0] * a[:, 3] - a[:, 1] * a[:, 2],  # yaw
            np.sin(a[:, 0] - a[:, 2]),
            np.tanh(a.sum(axis=1)),
        ]
    )
    taus = np.array([0.5, 0.3, 0.3, 0.8, 0.4, 0.6])
    y = np.zeros_like(drives)
    alpha = dt / (taus + dt)
    for k in range(1, n):
        y[k] = y[k - 1] + alpha * (drives[k] - y[k - 1])
    z = np.column_stack([amp, y])
    return (z - z.mean(axis=0)) / z.std(axis=0)


def read_csv(path):
    return np.loadtxt(path, delimiter=",", ndmin=2)


def build_rust():
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    subprocess.run(
        ["cargo", "build", "--release", "--example", "fcm_bench", "-p", "fuzzy"],
        cwd=REPO,
        check=True,
    )
    return target / "release" / "examples" / "fcm_bench"


def blas_env(threads):
    env = dict(_ORIG_ENV)
    if threads != "default":
        for var in _BLAS_VARS:
            env[var] = threads
    return env


def skfuzzy_worker(workdir):
    """Child process: times skfuzzy.cluster.cmeans on the problem in `workdir`, prints JSON."""
    import skfuzzy

    w = Path(workdir)
    p = json.loads((w / "params.json").read_text())
    data = np.load(w / "data.npy")
    u0 = np.load(w / "u0.npy")
    best = np.inf
    for _ in range(p["repeat"]):
        t0 = time.perf_counter()
        cntr, _, _, _, jm, it, fpc = skfuzzy.cluster.cmeans(
            data.T, c=p["c"], m=p["m"], error=p["error"], maxiter=p["maxiter"], init=u0.T.copy()
        )
        best = min(best, time.perf_counter() - t0)
    print(json.dumps({
        "objective": float(jm[-1]),
        "iterations": int(it),
        "fpc": float(fpc),
        "total_s": best,
        "ms_per_iter": best * 1e3 / it,
        "centres": cntr.tolist(),
    }))


def run_skfuzzy(workdir, blas_threads):
    cmd = [sys.executable, __file__, "--skfuzzy-worker", str(workdir), "--blas-threads", blas_threads]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True, env=blas_env(blas_threads)).stdout
    r = json.loads(out)
    r["blas_threads"] = blas_threads
    return r


def run_rust(rust_bin, dpath, upath, n, d, args, threads):
    """threads: "1" forces the single-threaded sweep; None leaves the crate's automatic choice."""
    env = dict(_ORIG_ENV)
    env.pop("FWMAV_FCM_THREADS", None)
    if threads is not None:
        env["FWMAV_FCM_THREADS"] = threads
    cmd = [
        str(rust_bin), "--data", str(dpath), "--u0", str(upath),
        "--rows", str(n), "--cols", str(d), "--clusters", str(args.clusters),
        "--m", repr(args.m), "--tol", repr(args.error), "--max-iter", str(args.maxiter),
        "--stop", "membership", "--repeat", str(max(1, args.repeat)),
    ]
    r = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True, env=env).stdout)
    keep = ("objective", "iterations", "fpc", "total_s", "ms_per_iter", "converged", "centres")
    r = {k: r[k] for k in keep}
    r["threads"] = threads or f"automatic ({os.cpu_count()} cpus)"
    return r


def main():
    if "--skfuzzy-worker" in sys.argv:
        skfuzzy_worker(sys.argv[sys.argv.index("--skfuzzy-worker") + 1])
        return 0
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rust-bin", help="path of the built fcm_bench example (built if absent)")
    ap.add_argument("--data", help="CSV data file, one sample per row (default: generated)")
    ap.add_argument("--clusters", type=int, default=3)
    ap.add_argument("--m", type=float, default=2.0)
    ap.add_argument("--error", type=float, default=1e-5)
    ap.add_argument("--maxiter", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--repeat", type=int, default=5, help="timed runs per configuration and round; the fastest counts")
    ap.add_argument("--rounds", type=int, default=3, help="whole comparisons; the best round per configuration counts")
    ap.add_argument("--case", choices=["phased", "independent"], default="phased",
                    help="generated data set (see paper_shaped_data)")
    ap.add_argument("--blas-threads", default="1",
                    help="BLAS threads of the anchor scikit-fuzzy run (default 1; 'default' leaves the environment alone)")
    ap.add_argument("--json-out", help="write the figures here as JSON")
    args = ap.parse_args()

    data = read_csv(args.data) if args.data else paper_shaped_data(seed=args.seed, case=args.case)
    n, d = data.shape
    c = args.clusters
    rng = np.random.default_rng(args.seed + 1000)
    u0 = rng.random((n, c))
    u0 /= u0.sum(axis=1, keepdims=True)
    rust_bin = Path(args.rust_bin) if args.rust_bin else build_rust()

    configs = [("skfuzzy", f"scikit-fuzzy, BLAS threads {args.blas_threads}")]
    if args.blas_threads != "default":
        configs.append(("skfuzzy_default_blas", "scikit-fuzzy, default BLAS threads"))
    configs += [
        ("rust", "Rust fuzzy::fcm, 1 thread"),
        ("rust_all_threads", f"Rust fuzzy::fcm, automatic threads ({os.cpu_count()} cpus)"),
    ]
    rounds = []
    best = {}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        np.save(tmp / "data.npy", data)
        np.save(tmp / "u0.npy", u0)
        (tmp / "params.json").write_text(json.dumps(
            {"c": c, "m": args.m, "error": args.error, "maxiter": args.maxiter, "repeat": max(1, args.repeat)}))
        dpath = tmp / "data.f64"
        upath = tmp / "u0.f64"
        np.ascontiguousarray(data, dtype="<f8").tofile(dpath)
        np.ascontiguousarray(u0, dtype="<f8").tofile(upath)
        for _ in range(max(1, args.rounds)):
            got = {
                "skfuzzy": run_skfuzzy(tmp, args.blas_threads),
                "rust": run_rust(rust_bin, dpath, upath, n, d, args, "1"),
                "rust_all_threads": run_rust(rust_bin, dpath, upath, n, d, args, None),
            }
            if args.blas_threads != "default":
                got["skfuzzy_default_blas"] = run_skfuzzy(tmp, "default")
            rounds.append({k: v["ms_per_iter"] for k, v in got.items()})
            for k, v in got.items():
                if k not in best or v["total_s"] < best[k]["total_s"]:
                    best[k] = v

    anchor = best["skfuzzy"]
    cntr = np.array(anchor.pop("centres"))
    checks = {}
    for k in best:
        if k == "skfuzzy":
            continue
        r = best[k]
        checks[k] = {
            "objective_rel_diff": abs(r["objective"] - anchor["objective"]) / abs(anchor["objective"]),
            "iterations_equal": r["iterations"] == anchor["iterations"],
            "centre_max_abs_diff": float(np.max(np.abs(np.array(r.pop("centres")) - cntr))),
        }
    speedup = {}
    for rk in ("rust", "rust_all_threads"):
        for pk in [k for k, _ in configs if k.startswith("skfuzzy")]:
            speedup[f"{rk}_vs_{pk}"] = {
                "per_iter": best[pk]["ms_per_iter"] / best[rk]["ms_per_iter"],
                "total": best[pk]["total_s"] / best[rk]["total_s"],
            }
    result = {
        "data": {"rows": n, "cols": d, "source": args.data or f"generated paper-shaped ({args.case}), z-scored"},
        "settings": {"c": c, "m": args.m, "error": args.error, "maxiter": args.maxiter, "seed": args.seed,
                     "blas_threads": _threads, "repeat": max(1, args.repeat), "rounds": max(1, args.rounds)},
        **{k: best[k] for k, _ in configs},
        # Single-threaded against single-threaded; all figures below are the best round each.
        "objective_rel_diff": checks["rust"]["objective_rel_diff"],
        "centre_max_abs_diff": checks["rust"]["centre_max_abs_diff"],
        "speedup_total": speedup["rust_vs_skfuzzy"]["total"],
        "speedup_per_iter": speedup["rust_vs_skfuzzy"]["per_iter"],
        "speedup": speedup,
        "checks": checks,
        "rounds_ms_per_iter": rounds,
    }
    print(json.dumps(result, indent=2))
    if args.json_out:
        Path(args.json_out).write_text(json.dumps(result, indent=2) + "\n")

    err = sys.stderr
    print(f"\n{n} x {d}, c = {c}, m = {args.m}, best of {max(1, args.repeat)} runs x {max(1, args.rounds)} rounds",
          file=err)
    print(f"{'':48s} {'ms/iter':>9s} {'total ms':>9s} {'iters':>6s}  objective", file=err)
    for k, label in configs:
        r = best[k]
        print(f"{label:48s} {r['ms_per_iter']:9.4f} {r['total_s'] * 1e3:9.2f} {r['iterations']:6d}  {r['objective']:.12g}",
              file=err)
    for key, s_ in speedup.items():
        print(f"speed-up {key:42s} {s_['per_iter']:6.1f}x per iteration, {s_['total']:6.1f}x total", file=err)
    worst = max(ch["objective_rel_diff"] for ch in checks.values())
    print(f"largest relative objective difference to the anchor: {worst:.2e}", file=err)

    ok = all(ch["objective_rel_diff"] <= 1e-6 and ch["iterations_equal"] for ch in checks.values())
    if not ok:
        print("MISMATCH: objectives or iteration counts differ", file=sys.stderr)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
