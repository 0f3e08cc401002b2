"""The shipped FMUs carry binaries for linux64, win64 and darwin64, and nothing else under binaries/.

`fmpy validate` runs on them in test_validation.py; the binaries themselves are checked by
`fwmav dist` and tests/platforms.rs (exports and linked libraries of every architecture), and
here once more by LLVM's tools, an independent reader of the macOS universal binary.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import fmpy
import pytest

REPO = Path(__file__).resolve().parents[2]
SHIPPED = ("FWMAVPlant", "FWMAVController")
PLATFORMS = {"linux64": "so", "win64": "dll", "darwin64": "dylib"}
HINT = "run scripts/toolchains, then `cargo run --release -- dist`"


def shipped(name: str) -> Path:
    path = REPO / "dist" / f"{name}.fmu"
    assert path.is_file(), f"{path} missing: {HINT}"
    return path


@pytest.mark.parametrize("name", SHIPPED)
def test_fmpy_info_lists_all_three_platforms(name):
    path = shipped(name)
    assert set(fmpy.supported_platforms(str(path))) >= set(PLATFORMS), HINT
    fmpy_cli = Path(sys.executable).parent / "fmpy"
    r = subprocess.run([str(fmpy_cli), "info", str(path)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    line = next((l for l in r.stdout.splitlines() if l.strip().startswith("Platforms")), None)
    assert line is not None, r.stdout
    assert set(re.split(r"[,\s]+", line.split(None, 1)[1].strip())) == set(PLATFORMS), line


@pytest.mark.parametrize("name", SHIPPED)
def test_one_binary_per_platform_and_no_test_shim(name):
    with zipfile.ZipFile(shipped(name)) as z:
        binaries = {n for n in z.namelist() if n.startswith("binaries/") and not n.endswith("/")}
    assert binaries == {f"binaries/{p}/{name}.{ext}" for p, ext in PLATFORMS.items()}, binaries
    # The Wine-only bcryptprimitives shim of tests/c_master never ships.
    assert not any("bcryptprimitives" in n.lower() for n in binaries)


def llvm(tool: str) -> str:
    for candidate in (tool, f"{tool}-14"):
        if shutil.which(candidate):
            return shutil.which(candidate)
    pytest.fail(f"{tool} not found: {HINT}")


@pytest.mark.parametrize("name", SHIPPED)
def test_llvm_reads_both_macos_architectures(name, tmp_path):
    with zipfile.ZipFile(shipped(name)) as z:
        dylib = tmp_path / f"{name}.dylib"
        dylib.write_bytes(z.read(f"binaries/darwin64/{name}.dylib"))
    info = subprocess.run([llvm("llvm-lipo"), "-info", str(dylib)], capture_output=True, text=True, timeout=60)
    assert info.returncode == 0, info.stderr
    assert set(info.stdout.split(":")[-1].split()) == {"x86_64", "arm64"}, info.stdout
    functions = set()
    for arch in ("x86_64", "arm64"):
        nm = subprocess.run(
            [llvm("llvm-nm"), f"--arch={arch}", "--extern-only", "--defined-only", str(dylib)],
            capture_output=True, text=True, timeout=60,
        )
        assert nm.returncode == 0, nm.stderr
        exported = {line.split()[-1].removeprefix("_") for line in nm.stdout.splitlines() if line.strip()}
        fmi2 = {s for s in exported if s.startswith("fmi2")}
        assert len(fmi2) == 34, f"{arch}: {len(fmi2)} fmi2 functions: {sorted(fmi2)}"
        functions.add(frozenset(fmi2))
        def objdump(option: str) -> list[str]:
            r = subprocess.run(
                [llvm("llvm-objdump"), "--macho", f"--arch={arch}", option, str(dylib)],
                capture_output=True, text=True, timeout=60,
            )
            assert r.returncode == 0, r.stderr
            return [line.split(" (")[0].strip() for line in r.stdout.splitlines()[1:] if line.strip()]

        # --dylibs-used lists the dylib's own install name too: a name, not a path in target/.
        [own] = objdump("--dylib-id")
        assert own == f"@rpath/lib{name}.dylib", own
        used = [u for u in objdump("--dylibs-used") if u != own]
        assert used and all(u.startswith(("/usr/lib/", "/System/Library/")) for u in used), f"{arch}: {used}"
        # The oldest macOS it loads on: 11, the first with arm64 (zig alone would say 15).
        minos = [line.split()[1] for line in objdump("--private-headers") if line.startswith("minos ")]
        assert minos == ["11.0"], f"{arch}: minos {minos}"
    assert len(functions) == 1, "the two architectures export different FMI functions"
