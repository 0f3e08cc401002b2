"""Each FMU run by the masters users run: FMPy's simulate_fmu and the OSP's libcosim (libcosimpy)."""

import math

import numpy as np
import pytest
from fmpy import simulate_fmu

from fmuutil import STEP, close, initialise, new_slave


def test_fmpy_simulate(fmu):
    result = simulate_fmu(str(fmu.path), fmi_type="CoSimulation", stop_time=2.0, output_interval=STEP)
    assert len(result) == 201, f"expected 201 rows (0..2 s every 0.01 s), got {len(result)}"
    assert result["time"][-1] == pytest.approx(2.0)
    for name in result.dtype.names:
        column = np.asarray(result[name], dtype=float)
        bad = np.flatnonzero(~np.isfinite(column))
        assert bad.size == 0, f"{name} not finite at t={result['time'][bad[0]]}: {column[bad[0]]}"


def test_libcosim_steps(fmu):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    assert fmu.real_outputs, f"{fmu.name} has no Real output to observe"
    steps, step_ns = 5, 10_000_000  # libcosim counts time in nanoseconds
    execution = CosimExecution.from_step_size(step_size=step_ns)
    slave = CosimLocalSlave(fmu_path=str(fmu.path), instance_name="under_test")
    index = execution.add_local_slave(local_slave=slave)
    assert index >= 0, f"libcosim could not load {fmu.path.name}"
    observer = CosimObserver.create_last_value()
    assert execution.add_observer(observer=observer)

    assert execution.step(steps), f"libcosim failed to step {fmu.name}"
    assert execution.status().current_time == steps * step_ns
    values = observer.last_real_values(slave_index=index, variable_references=fmu.output_vrs)
    assert all(math.isfinite(v) for v in values), dict(zip([v.name for v in fmu.real_outputs], values))

    assert execution.step(steps)
    assert execution.status().current_time == 2 * steps * step_ns, "libcosim time did not advance"
    later = observer.last_real_values(slave_index=index, variable_references=fmu.output_vrs)

    # The same steps through FMPy, inputs left at their start values as libcosim leaves them,
    # must give the same outputs: both masters drive the same FMU.
    s, _log = new_slave(fmu)
    try:
        initialise(s)
        for k in range(2 * steps):
            s.doStep(k * STEP, STEP)
        ours = s.getReal(fmu.output_vrs)
    finally:
        close(s)
    # libcosim's times are integer nanoseconds, so its step sizes differ from 0.01 in the last
    # bits: measured (commit 1fef7a3) every output equal but the controller's error_rate, 3.8e-16
    # relative apart.
    for var, a, b in zip(fmu.real_outputs, later, ours):
        assert a == pytest.approx(b, rel=1.2e-15, abs=0.0), f"{var.name}: libcosim {a} vs FMPy {b}"
