"""Finds the FMUs under test and hands each test one of them.

By default: every dist/*.fmu of the repository, of which FWMAVPlant.fmu and FWMAVController.fmu
must exist (they are written by `cargo run --release -- dist --trivial`, which also writes the
FWMAVTrivial.fmu test FMU), and must be built from this source: before any test, the Rust test
tests/dist_current.rs compares each one's GUID with the one the source generates (through cargo,
which first rebuilds what changed). FWMAV_FMUS=a.fmu:b.fmu tests other FMUs instead.

A missing prerequisite (target/release/fwmav, a tool) fails the tests that need it with the
reason; none skips. With FWMAV_NO_SKIPS=1 (scripts/test sets it) a skipped test fails the run.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))  # so the tests can `import fmuutil`
from fmuutil import load_fmu  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
DIST = REPO / "dist"
REQUIRED = ("FWMAVPlant.fmu", "FWMAVController.fmu")
BUILD_HINT = "run `cargo run --release -- dist --trivial` at the repository root first"
BINARY = REPO / "target" / "release" / "fwmav"


def fmu_paths() -> list[Path]:
    override = os.environ.get("FWMAV_FMUS")
    if override:
        paths = [Path(p).resolve() for p in override.split(":") if p]
        missing = [str(p) for p in paths if not p.is_file()]
        if missing:
            raise pytest.UsageError(f"FWMAV_FMUS names missing files: {', '.join(missing)}")
        return paths
    missing = [name for name in REQUIRED if not (DIST / name).is_file()]
    if missing:
        raise pytest.UsageError(f"missing {', '.join('dist/' + m for m in missing)}: {BUILD_HINT}")
    check_dist_is_current()
    return sorted(DIST.glob("*.fmu"))


def check_dist_is_current():
    """dist/ is stale when a GUID in it is not the one the source generates (the GUID changes
    with any change of an interface): tests/dist_current.rs says which."""
    cmd = ["cargo", "test", "--release", "--quiet", "--test", "dist_current"]
    try:
        proc = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, timeout=1800)
    except FileNotFoundError:
        raise pytest.UsageError("cargo not found: it checks that dist/ is built from this source")
    if proc.returncode != 0:
        said = proc.stdout + proc.stderr
        stale = [line for line in said.splitlines() if "dist/ is stale" in line]
        raise pytest.UsageError("\n".join(stale) if stale else f"{' '.join(cmd)} failed:\n{said}")


def fwmav_binary() -> Path:
    """target/release/fwmav, which scripts/test builds before pytest runs: when it is missing,
    the test that needs it fails saying so (it never skips)."""
    if not BINARY.is_file():
        pytest.fail(f"{BINARY.relative_to(REPO)} is missing: run `cargo build --release` first",
                    pytrace=False)
    return BINARY


@pytest.fixture(scope="session")
def fwmav() -> Path:
    return fwmav_binary()


def pytest_configure(config):
    config._fwmav_fmus = fmu_paths()
    config._fwmav_passed = 0
    config._fwmav_skipped = []


def pytest_generate_tests(metafunc):
    # `fmu`: every FMU under test; `trivial`: the trivial FMU alone, when it is there.
    paths = metafunc.config._fwmav_fmus
    if "fmu" in metafunc.fixturenames:
        metafunc.parametrize("fmu", paths, ids=[p.stem for p in paths], indirect=True)
    if "trivial" in metafunc.fixturenames:
        trivial = [p for p in paths if p.stem == "FWMAVTrivial"]
        metafunc.parametrize("trivial", trivial, ids=[p.stem for p in trivial], indirect=True)


_loaded: dict[Path, object] = {}


def _load(request, tmp_path_factory):
    # Unpack each FMU once per session: every test then makes its own instances from it.
    path = request.param
    if path not in _loaded:
        _loaded[path] = load_fmu(path, tmp_path_factory.mktemp(path.stem))
    return _loaded[path]


@pytest.fixture
def fmu(request, tmp_path_factory):
    return _load(request, tmp_path_factory)


@pytest.fixture
def trivial(request, tmp_path_factory):
    return _load(request, tmp_path_factory)


@pytest.fixture(scope="session")
def paper(fwmav, tmp_path_factory) -> tuple[str, Path]:
    """The stdout and output directory of one full `fwmav paper` run (the six references, both
    plants, every column with every seeded tune), shared by test_readme.py and
    test_paper_claims.py."""
    out = tmp_path_factory.mktemp("paper")
    proc = subprocess.run([str(fwmav), "paper", "--out", str(out)], cwd=REPO, capture_output=True,
                          text=True, timeout=900)
    assert proc.returncode == 0, proc.stderr
    return proc.stdout, out


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    rep = outcome.get_result()
    if rep.when == "call" and rep.passed:
        item.config._fwmav_passed += 1
    if rep.skipped:
        item.config._fwmav_skipped.append(item.nodeid)


def pytest_sessionfinish(session, exitstatus):
    # A run in which nothing passed (all skipped, or nothing collected) is a failure, not a success.
    if exitstatus == 0 and session.config._fwmav_passed == 0:
        print("\nERROR: no test passed (all skipped or none collected)", file=sys.stderr)
        session.exitstatus = 1
    skipped = session.config._fwmav_skipped
    if exitstatus == 0 and skipped and os.environ.get("FWMAV_NO_SKIPS") == "1":
        print(f"\nERROR: FWMAV_NO_SKIPS=1 and {len(skipped)} test(s) skipped: {', '.join(skipped)}",
              file=sys.stderr)
        session.exitstatus = 1
