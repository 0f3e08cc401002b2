"""Static checks of each FMU archive by two independent validators: FMPy and fmu-manipulation-toolbox."""

import re
import subprocess
import sys
from pathlib import Path

from fmpy.validation import validate_fmu


def venv_tool(name: str) -> str:
    # The console scripts sit next to the interpreter that runs pytest (.venv/bin).
    tool = Path(sys.executable).parent / name
    assert tool.is_file(), f"{tool} not found: install scripts/requirements.txt in this interpreter's venv"
    return str(tool)


def test_fmpy_validate_api(fmu):
    problems = validate_fmu(str(fmu.path))
    assert problems == [], "fmpy.validation.validate_fmu found problems:\n" + "\n".join(problems)


def test_fmpy_validate_cli(fmu):
    # `fmpy validate` exits with the number of problems.
    r = subprocess.run([venv_tool("fmpy"), "validate", str(fmu.path)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, f"fmpy validate exited {r.returncode}:\n{r.stdout}{r.stderr}"


ANSI = re.compile(r"\x1b\[[0-9;]*m")


def test_fmutool_check(fmu):
    # fmutool logs "LEVEL    | message" lines; -check exits 7 when a checker logged an error.
    r = subprocess.run(
        [venv_tool("fmutool"), "-input", str(fmu.path), "-check"], capture_output=True, text=True, timeout=120
    )
    out = ANSI.sub("", r.stdout + r.stderr)
    bad = [line for line in out.splitlines() if re.match(r"\s*(ERROR|CRITICAL|FATAL)\b", line)]
    assert r.returncode == 0, f"fmutool -check exited {r.returncode}:\n{out}"
    assert bad == [], "fmutool -check reported errors:\n" + "\n".join(bad)
    assert "compliant with FMI-2.0" in out, f"fmutool did not report FMI-2.0 compliance:\n{out}"
    assert "No semantic error" in out, f"fmutool did not report a clean semantic check:\n{out}"
