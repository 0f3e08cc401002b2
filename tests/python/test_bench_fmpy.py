"""scripts/bench_fmpy.py: it times every FMU it is given and refuses settings it cannot apply."""

import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
SCRIPT = REPO / "scripts" / "bench_fmpy.py"
PLANT = REPO / "dist" / "FWMAVPlant.fmu"


def bench(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True, text=True, timeout=120)


def test_every_default_fmu_gets_a_row_with_a_ratio_to_the_trivial_fmu():
    r = bench("--steps", "50", "--repeats", "2")
    assert r.returncode == 0, r.stderr
    rows = {line.rsplit(None, 3)[0]: line.split()[-3:] for line in r.stdout.splitlines()[2:]}
    assert set(rows) == {"FWMAVTrivial", "FWMAVPlant", "FWMAVPlant model=1", "FWMAVController"}
    for best, median, ratio in rows.values():
        assert 0 < float(best) <= float(median)
        assert float(ratio) > 0
    assert rows["FWMAVTrivial"][2] == "1.00"


def test_a_setting_the_fmu_cannot_take_is_refused_with_its_name():
    for spec, says in ((f"{PLANT}:mdl=1", "no Integer variable 'mdl'"), (f"{PLANT}:model=x", "integer value")):
        r = bench("--steps", "5", spec)
        assert r.returncode != 0 and says in r.stderr, (spec, r.stderr)
