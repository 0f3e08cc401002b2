"""The project's own C99 master (tests/c_master) on both FMUs, as a C tool on each platform uses them.

Built with `cc` it loads the linux64 binaries through dlopen; built with mingw-w64 it loads the
win64 DLLs through LoadLibrary, run here under Wine. Both fly the closed loop (Jacobi coupling,
0.01 s, the square reference, 20 s) to an RFC 4180 CSV file, and run the hostile checks. The
FMUs are unpacked into a folder whose name holds a space and a percent sign, so every
fmuResourceLocation must be percent-encoded and decoded right.

Wine 8 lacks bcryptprimitives.dll (Windows 10 and later have it): the test builds a shim of
its own (tests/c_master/bcryptprimitives.c) beside the test master. It is never in an FMU
(test_platforms.py checks the archives).
"""

from __future__ import annotations

import csv
import math
import os
import shutil
import subprocess
import zipfile
from pathlib import Path

import pytest
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave

REPO = Path(__file__).resolve().parents[2]
SOURCES = REPO / "tests" / "c_master"
MASTER_SOURCES = sorted(p for p in SOURCES.glob("*.c") if p.name != "bcryptprimitives.c")
CFLAGS = ["-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic", "-D__USE_MINGW_ANSI_STDIO=1"]
MINGW = "x86_64-w64-mingw32-gcc"
TOOLCHAIN_HINT = "run scripts/toolchains, then `cargo run --release -- dist`"
TIMEOUT = 300  # s for one master run; a hang fails the test instead of stalling CI

STEP = 0.01
STOP = 20.0
SQUARE = 3  # the controller's built-in `reference` code of the square wave
# Linux (glibc) and Wine (its own msvcrt maths) round some libm functions differently in the
# last bit: the flights part after about 80-120 steps, by at most 1.2e-12 in 20 s (measured on
# this machine, docs/platforms.md). The bound:
WINE_TOLERANCE = 1e-9

LINUX_URI_FORMS = {"standard", "one slash", "localhost", "unencoded"}
WINDOWS_URI_FORMS = LINUX_URI_FORMS | {"lower-case drive", "encoded colon", "backslashes"}
COMMON_CHECKS = {"null_callbacks", "null_logger", "wrong_guid", "nan_step_size", "nan_time", "state_round_trip"}


def tool(name: str) -> str:
    path = shutil.which(name)
    assert path, f"{name} not found: {TOOLCHAIN_HINT}"
    return path


@pytest.fixture(scope="module")
def unpacked(tmp_path_factory) -> dict[str, Path]:
    root = tmp_path_factory.mktemp("c_master") / "fmu dir 100%"
    folders = {}
    for name in ("FWMAVPlant", "FWMAVController"):
        fmu = REPO / "dist" / f"{name}.fmu"
        assert fmu.is_file(), f"{fmu} missing: {TOOLCHAIN_HINT}"
        with zipfile.ZipFile(fmu) as z:
            z.extractall(root / name)
        folders[name] = root / name
    return folders


def compile_master(compiler: str, out: Path, extra: list[str] = ()) -> Path:
    r = subprocess.run(
        [compiler, *CFLAGS, "-o", str(out), *map(str, MASTER_SOURCES), *extra],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, f"{compiler} failed:\n{r.stderr}"
    return out


class Linux:
    name = "linux64"
    uri_forms = LINUX_URI_FORMS

    def __init__(self, build: Path):
        cc = os.environ.get("CC", "cc")
        self.exe = compile_master(tool(cc), build / "master", ["-ldl", "-lm"])

    def path(self, p: Path) -> str:
        return str(p)

    def run(self, *args: str) -> subprocess.CompletedProcess:
        return subprocess.run([str(self.exe), *args], capture_output=True, text=True, timeout=TIMEOUT)


class Wine:
    name = "win64"
    uri_forms = WINDOWS_URI_FORMS

    def __init__(self, build: Path):
        self.exe = compile_master(tool(MINGW), build / "master.exe")
        shim = subprocess.run(
            [tool(MINGW), *CFLAGS, "-shared", "-o", str(build / "bcryptprimitives.dll"),
             str(SOURCES / "bcryptprimitives.c"), "-ladvapi32"],
            capture_output=True,
            text=True,
            timeout=120,
        )
        assert shim.returncode == 0, f"building the Wine shim failed:\n{shim.stderr}"
        self.wine = tool("wine")
        self.env = dict(
            os.environ,
            WINEPREFIX=str(build / "wineprefix"),
            WINEDEBUG="-all",
            # No Mono or Gecko installer prompts when the prefix is made.
            WINEDLLOVERRIDES="mscoree,mshtml=",
        )
        self.env.pop("DISPLAY", None)

    def path(self, p: Path) -> str:
        # Wine maps drive Z: to the Unix root.
        return "Z:" + str(p).replace("/", "\\")

    def run(self, *args: str) -> subprocess.CompletedProcess:
        return subprocess.run(
            [self.wine, str(self.exe), *args], capture_output=True, text=True, timeout=TIMEOUT, env=self.env
        )

    def stop(self):
        server = shutil.which("wineserver")
        if server:
            subprocess.run([server, "-k"], env=self.env, timeout=60, capture_output=True)


@pytest.fixture(scope="module")
def linux(tmp_path_factory):
    return Linux(tmp_path_factory.mktemp("linux_master"))


@pytest.fixture(scope="module")
def wine(tmp_path_factory):
    w = Wine(tmp_path_factory.mktemp("wine_master"))
    yield w
    w.stop()


@pytest.fixture(scope="module", params=["linux", "wine"])
def master(request):
    return request.getfixturevalue(request.param)


def read_csv(path: Path) -> tuple[list[str], list[list[float]]]:
    raw = path.read_bytes()
    assert b"\r\n" in raw and raw.count(b"\n") == raw.count(b"\r\n"), f"{path}: lines must end in CRLF (RFC 4180)"
    with open(path, newline="") as f:
        rows = list(csv.reader(f, strict=True))
    header, body = rows[0], rows[1:]
    assert all(len(r) == len(header) for r in body), f"{path}: rows of unequal length"
    return header, [[float(x) for x in r] for r in body]


def fly(master, unpacked, model: int, out: Path) -> tuple[list[str], list[list[float]]]:
    r = master.run(
        "fly", master.path(unpacked["FWMAVPlant"]), master.path(unpacked["FWMAVController"]), str(model),
        master.path(out),
    )
    assert r.returncode == 0, f"{master.name} master fly failed ({r.returncode}):\n{r.stdout}{r.stderr}"
    assert "flew 2000 steps" in r.stdout, r.stdout
    return read_csv(out)


_flights: dict[tuple[str, int], tuple[list[str], list[list[float]]]] = {}


def flight(master, unpacked, tmp_path_factory, model: int):
    key = (master.name, model)
    if key not in _flights:
        out = tmp_path_factory.mktemp(f"flight_{master.name}_{model}") / "flight.csv"
        _flights[key] = fly(master, unpacked, model, out)
    return _flights[key]


def column(header, rows, name):
    i = header.index(name)
    return [r[i] for r in rows]


@pytest.mark.parametrize("model", [0, 1], ids=["physics", "identified"])
def test_flight_is_a_closed_loop_on_the_square_reference(master, unpacked, tmp_path_factory, model):
    header, rows = flight(master, unpacked, tmp_path_factory, model)
    assert header[0] == "time"
    assert len(rows) == round(STOP / STEP) + 1
    assert all(r[0] == k * STEP for k, r in enumerate(rows)), "time must be k * 0.01"
    assert all(math.isfinite(x) for r in rows for x in r)
    altitude = column(header, rows, "plant.altitude")
    # The square wave moves the vehicle; an open loop at the hover trim would sit near 0.
    assert max(altitude) - min(altitude) > 0.5, (min(altitude), max(altitude))
    assert max(abs(a) for a in altitude) < 10


def fmpy_flight(unpacked, model: int) -> tuple[list[str], list[list[float]]]:
    """The same loop through FMPy on the Linux binaries: an independent master."""
    slaves, mds = [], []
    for name, instance in (("FWMAVPlant", "plant"), ("FWMAVController", "controller")):
        md = read_model_description(str(unpacked[name] / "modelDescription.xml"))
        s = FMU2Slave(guid=md.guid, unzipDirectory=str(unpacked[name]),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=instance)
        s.instantiate()
        s.setupExperiment(startTime=0.0, stopTime=STOP)
        s.enterInitializationMode()
        slaves.append(s)
        mds.append(md)
    vr = [{v.name: v.valueReference for v in md.modelVariables} for md in mds]
    plant, controller = slaves
    [hover] = controller.getReal([vr[1]["hover_amplitude"]])
    controller.setInteger([vr[1]["reference"]], [SQUARE])
    plant.setInteger([vr[0]["model"]], [model])
    plant.setReal([vr[0]["amplitude_0"]], [hover])
    for s in slaves:
        s.exitInitializationMode()
    reals = [[v for v in md.modelVariables if v.type == "Real"] for md in mds]
    outputs = [[v for v in r if v.causality == "output"] for r in reals]
    links = []
    for src in (0, 1):
        inputs = {v.name: v.valueReference for v in reals[1 - src] if v.causality == "input"}
        links += [(src, v.valueReference, inputs[v.name]) for v in outputs[src] if v.name in inputs]
    header = ["time"] + [f"{p}.{v.name}" for p, o in zip(("plant", "controller"), outputs) for v in o]
    rows = []
    for k in range(round(STOP / STEP) + 1):
        t = k * STEP
        rows.append([t] + [x for s, o in zip(slaves, outputs) for x in s.getReal([v.valueReference for v in o])])
        if k == round(STOP / STEP):
            break
        values = [slaves[src].getReal([a])[0] for src, a, _ in links]
        for (src, _, b), x in zip(links, values):
            slaves[1 - src].setReal([b], [x])
        for s in slaves:
            s.doStep(currentCommunicationPoint=t, communicationStepSize=STEP)
    for s in slaves:
        s.terminate()
        s.freeInstance()
    return header, rows


@pytest.mark.parametrize("model", [0, 1], ids=["physics", "identified"])
def test_linux_flight_equals_fmpy_bit_for_bit(linux, unpacked, tmp_path_factory, model):
    assert flight(linux, unpacked, tmp_path_factory, model) == fmpy_flight(unpacked, model)


@pytest.mark.parametrize("model", [0, 1], ids=["physics", "identified"])
def test_wine_flight_equals_linux(linux, wine, unpacked, tmp_path_factory, model):
    lin_header, lin = flight(linux, unpacked, tmp_path_factory, model)
    win_header, win = flight(wine, unpacked, tmp_path_factory, model)
    assert win_header == lin_header
    assert len(win) == len(lin)
    worst = max(
        ((abs(a - b), name, k) for k, (ra, rb) in enumerate(zip(lin, win)) for name, a, b in zip(lin_header, ra, rb)),
        key=lambda w: w[0],
    )
    assert worst[0] <= WINE_TOLERANCE, f"largest Linux/Wine difference {worst[0]:.3g} in {worst[1]} at step {worst[2]}"


def test_hostile_checks(master, unpacked):
    r = master.run("hostile", master.path(unpacked["FWMAVPlant"]), master.path(unpacked["FWMAVController"]))
    lines = r.stdout.splitlines()
    failed = [line for line in lines if line.startswith("FAIL")]
    assert r.returncode == 0 and not failed, f"{master.name}:\n{r.stdout}{r.stderr}"
    passed = {tuple(line.split(" ", 2)[1:]) for line in lines if line.startswith("ok ")}
    expected = {(fmu, check) for fmu in ("FWMAVPlant", "FWMAVController") for check in COMMON_CHECKS}
    expected |= {("FWMAVPlant", f"resource_uri({form})") for form in master.uri_forms | {"missing folder"}}
    assert expected <= passed, f"{master.name}: checks that did not run: {sorted(expected - passed)}\n{r.stdout}"
