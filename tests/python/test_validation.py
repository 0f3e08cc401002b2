"""Static checks of each FMU archive by two independent validators: FMPy and fmu-manipulation-toolbox."""

import re
import subprocess
import sys
import uuid
import zipfile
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


def test_the_guid_is_the_uuid5_of_the_description_without_it(fmu):
    """The layer's GUID rule recomputed with Python's uuid module: any change to the
    interface a master sees changes the GUID (tests/model_description.rs edits one), so a
    binary refuses an XML of another build."""
    with zipfile.ZipFile(fmu.path) as z:
        xml = z.read("modelDescription.xml").decode("utf-8")
    signed = f'guid="{fmu.md.guid}"'
    assert xml.count(signed) == 1, fmu.md.guid
    unsigned = xml.replace(signed, 'guid=""')
    assert fmu.md.guid == "{%s}" % uuid.uuid5(uuid.NAMESPACE_OID, unsigned)
