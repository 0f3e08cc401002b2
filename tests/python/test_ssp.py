"""dist/AltitudeLoop.ssp in FMPy, as a user runs it: the parameter set the SSD binds, passed to
simulate_ssp (FMPy 0.3.32 reads an SSD's bindings but does not apply them), at the 0.01 s step.

Before the SSP bound anything and the plant started in trim, this flew reference 0 with the wings
at 0 deg: RMSE 3.05 m at FMPy's default step.
"""

from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
SSP = REPO / "dist" / "AltitudeLoop.ssp"
STEP, STOP = 0.01, 40.0


def protocol():
    """The parameter set the SSD binds, read as the docs show."""
    from fmpy.ssp.ssd import read_ssd, read_ssv

    [binding] = read_ssd(str(SSP)).system.parameterBindings
    return read_ssv(str(SSP), resource=binding.source)


def fly(parameter_set):
    from fmpy.ssp.simulation import simulate_ssp

    result = simulate_ssp(str(SSP), stop_time=STOP, step_size=STEP, parameter_set=parameter_set)
    assert len(result) == round(STOP / STEP), len(result)
    return result["controller.reference_value"], result["plant.altitude"]


def rmse(reference, altitude) -> float:
    return float(np.sqrt(np.mean((reference - altitude) ** 2)))


def test_the_bound_protocol_is_the_paper_s_on_a_built_in_reference():
    values = {p.name: p.value for p in protocol().parameters}
    assert set(values) == {"plant.amplitude_0", "controller.reference"}, values
    assert values["controller.reference"] == "5", "the paper's 5u(t)+5u(t-20)"


def test_the_shipped_ssp_flies_the_staircase_in_fmpy():
    reference, altitude = fly(protocol())
    assert np.all(np.isin(reference, [5.0, 10.0])), np.unique(reference)
    # `fwmav paper` gives 0.987 m for this reference and law; simulate_ssp's first step runs
    # the plant with its inputs at 0.0, which costs about 0.01 m (test_paper_masters.py).
    assert rmse(reference, altitude) < 1.1, rmse(reference, altitude)
    assert abs(altitude[-1] - 10.0) < 0.05, altitude[-1]


def test_another_built_in_reference_is_chosen_in_the_parameter_set():
    chosen = protocol()
    for p in chosen.parameters:
        if p.name == "controller.reference":
            p.value = 1  # constant: ref_level, 10 m
    reference, altitude = fly(chosen)
    assert np.all(reference == 10.0), np.unique(reference)
    assert abs(altitude[-1] - 10.0) < 0.05, altitude[-1]


@pytest.mark.parametrize("model", [0, 1], ids=["physics", "identified"])
def test_the_plant_alone_hovers_in_its_default_experiment(model):
    from fmpy import simulate_fmu

    plant = REPO / "dist" / "FWMAVPlant.fmu"
    result = simulate_fmu(str(plant), stop_time=STOP, output_interval=STEP,
                          start_values={"model": model}, output=["altitude", "roll", "pitch"])
    assert result["time"][-1] == pytest.approx(STOP)
    for name in ("altitude", "roll", "pitch"):
        assert np.max(np.abs(result[name])) < 1e-6, (name, np.max(np.abs(result[name])))
