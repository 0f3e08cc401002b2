"""Run-time behaviour of each FMU through FMPy's FMU2Slave: start values, determinism across
threads, FMU state, refusal of bad calls, reset, and the trivial FMU's y = u."""

import math
import threading

import pytest
from fmpy.fmi1 import FMICallException

from fmuutil import STEP, close, initialise, load_fmu, new_slave, run_steps

STEPS = 200
# This project's FMUs declare every capability these tests use: for them a missing one is a
# failure, not a reason to skip (an FMU given through FWMAV_FMUS may lack it).
OURS = {"FWMAVPlant", "FWMAVController", "FWMAVTrivial"}


def skip_unless(fmu, capable: bool, why: str):
    assert capable or fmu.name not in OURS, f"{fmu.name}: {why}"
    if not capable:
        pytest.skip(why)


def bits(rows):
    # Compare floats bit for bit (so -0.0 != 0.0 and NaN == NaN of the same payload).
    return [[v.hex() for v in row] for row in rows]


def reference_run(fmu, steps=STEPS):
    s, _log = new_slave(fmu, "reference")
    try:
        initialise(s)
        return run_steps(s, fmu, steps)
    finally:
        close(s)


# --- start values ---------------------------------------------------------------------------


def parse_start(var):
    if var.type == "Real":
        return float(var.start)
    if var.type in ("Integer", "Enumeration"):
        return int(var.start)
    if var.type == "Boolean":
        return var.start in ("true", "1")
    return var.start


def test_start_values_read_back(fmu):
    # No static validator checks that the binary starts from the values its XML declares.
    with_start = [v for v in fmu.md.modelVariables if v.start is not None and v.causality != "independent"]
    assert with_start, f"{fmu.name} declares no start value"
    s, log = new_slave(fmu)
    try:
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        getters = {"Real": s.getReal, "Integer": s.getInteger, "Enumeration": s.getInteger,
                   "Boolean": s.getBoolean, "String": s.getString}
        wrong = []
        for v in with_start:
            got = getters[v.type]([v.valueReference])[0]
            if v.type == "Boolean":
                got = bool(got)
            elif v.type == "String":
                got = got.decode("utf-8")
            want = parse_start(v)
            if got != want:
                wrong.append(f"{v.name} ({v.type}, vr {v.valueReference}): XML start {v.start!r}, FMU {got!r}")
        assert not wrong, "start values differ from the XML:\n" + "\n".join(wrong)
        s.exitInitializationMode()
    finally:
        close(s)


# --- determinism across threads ----------------------------------------------------------------


def test_threads_match_single_thread(fmu, tmp_path):
    """Four instances stepped on four threads give the single-threaded run bit for bit.

    The threads' instances come from a copy of the FMU unpacked for this test alone, so its
    binary is loaded afresh and whatever it keeps per process (the controller's cache of
    fuzzy-set placements) starts cold whichever test ran before: the four threads initialise
    at once and race to fill it. The reference run uses the session's copy.
    """
    cold = load_fmu(fmu.path, tmp_path)
    assert cold.unzipdir != fmu.unzipdir
    n = 4
    # FMU2Slave's constructor changes the working directory, so build the instances here and
    # only initialise and step them in the threads (ctypes releases the GIL, so the FMU code
    # runs in parallel).
    slaves = [new_slave(cold, f"thread{i}")[0] for i in range(n)]
    results, errors = [None] * n, []
    barrier = threading.Barrier(n)

    def work(i):
        try:
            barrier.wait(timeout=60)  # initialise together: the placements race
            initialise(slaves[i])
            results[i] = bits(run_steps(slaves[i], cold, STEPS))
        except Exception as e:  # reported below, in the main thread
            errors.append(f"thread {i}: {e!r}")
            barrier.abort()

    threads = [threading.Thread(target=work, args=(i,)) for i in range(n)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=120)
    assert not any(t.is_alive() for t in threads), "a thread did not finish in 120 s (deadlock?)"
    for s in slaves:
        close(s)
    assert not errors, "\n".join(errors)
    expected = bits(reference_run(fmu))
    for i, r in enumerate(results):
        assert r == expected, f"thread {i} differs from the single-threaded run"


# --- FMU state ---------------------------------------------------------------------------------


def test_get_set_state_round_trip(fmu):
    skip_unless(fmu, fmu.cs.canGetAndSetFMUstate, "canGetAndSetFMUstate is false")
    s, _log = new_slave(fmu)
    try:
        initialise(s)
        run_steps(s, fmu, 50)
        state = s.getFMUstate()
        first = bits(run_steps(s, fmu, 50, k0=50))
        s.setFMUstate(state)
        assert bits(run_steps(s, fmu, 50, k0=50)) == first, "re-stepping from a restored state differs"
        # Restoring twice from the same state works too (the state is not consumed).
        s.setFMUstate(state)
        assert bits(run_steps(s, fmu, 50, k0=50)) == first
        s.freeFMUstate(state)
    finally:
        close(s)


def test_serialized_state(fmu):
    skip_unless(fmu, fmu.cs.canSerializeFMUstate, "canSerializeFMUstate is false")
    s, log = new_slave(fmu, "source")
    other, other_log = new_slave(fmu, "target")
    try:
        initialise(s)
        run_steps(s, fmu, 50)
        state = s.getFMUstate()
        blob = s.serializeFMUstate(state)
        assert len(blob) > 0
        first = bits(run_steps(s, fmu, 50, k0=50))

        # Round trip in the same instance.
        restored = s.deSerializeFMUstate(blob)
        s.setFMUstate(restored)
        assert bits(run_steps(s, fmu, 50, k0=50)) == first, "de-serialized state re-steps differently"

        # And in another instance of the same FMU: a serialized state is meant to travel.
        initialise(other)
        moved = other.deSerializeFMUstate(blob)
        other.setFMUstate(moved)
        assert bits(run_steps(other, fmu, 50, k0=50)) == first, "state moved to another instance differs"

        # Damaged blobs are refused with fmi2Error and a log line, and the instance stays usable.
        damaged = {
            "truncated": blob[:-1],
            "truncated to half": blob[: len(blob) // 2],
            "empty": b"",
            "first byte flipped": bytes([blob[0] ^ 0xFF]) + blob[1:],
            "middle byte flipped": blob[: len(blob) // 2] + bytes([blob[len(blob) // 2] ^ 0x01]) + blob[len(blob) // 2 + 1:],
            "last byte flipped": blob[:-1] + bytes([blob[-1] ^ 0x80]),
        }
        for what, bad in damaged.items():
            log.clear()
            with pytest.raises(FMICallException, match="fmi2DeSerializeFMUstate"):
                s.deSerializeFMUstate(bad)
            assert log.errors(), f"{what} blob refused without a log message"
        s.setFMUstate(restored)
        assert bits(run_steps(s, fmu, 50, k0=50)) == first, "instance not usable after refusing a bad blob"

        for st in (state, restored):
            s.freeFMUstate(st)
        other.freeFMUstate(moved)
    finally:
        close(s)
        close(other)


# --- bad calls ---------------------------------------------------------------------------------


def test_wrong_guid_refused(fmu):
    with pytest.raises(Exception, match="Failed to instantiate"):
        new_slave(fmu, guid="{00000000-0000-0000-0000-000000000000}")


def test_unknown_value_reference(fmu):
    unknown = max(v.valueReference for v in fmu.md.modelVariables) + 1000
    s, log = new_slave(fmu)
    try:
        initialise(s)
        for call, args in (("setReal", ([unknown], [1.0])), ("getReal", ([unknown],)),
                           ("setInteger", ([unknown], [1])), ("getInteger", ([unknown],))):
            log.clear()
            with pytest.raises(FMICallException):
                getattr(s, call)(*args)
            assert log.errors(), f"{call} of unknown vr {unknown} failed without a log message"
    finally:
        close(s)


def test_non_finite_input_refused(fmu):
    skip_unless(fmu, bool(fmu.real_inputs), "no Real input")
    s, log = new_slave(fmu)
    try:
        initialise(s)
        run_steps(s, fmu, 5)
        for bad in (float("nan"), float("inf"), float("-inf")):
            log.clear()
            with pytest.raises(FMICallException, match="fmi2SetReal"):
                s.setReal(fmu.input_vrs[:1], [bad])
            assert log.errors(), f"setReal({fmu.real_inputs[0].name}={bad}) refused without a log message"
        # The next step with good inputs still works and gives finite outputs.
        rows = run_steps(s, fmu, 5, k0=5)
        assert all(math.isfinite(v) for v in rows[-1]), rows[-1]
    finally:
        close(s)


@pytest.mark.parametrize("h", [-STEP, 0.0])
def test_bad_step_size_refused(fmu, h):
    s, log = new_slave(fmu)
    try:
        initialise(s)
        with pytest.raises(FMICallException, match="fmi2DoStep"):
            s.doStep(0.0, h)
        assert log.errors(), f"doStep(h={h}) refused without a log message"
    finally:
        close(s)


def test_computed_step_size_accepted(fmu):
    # Masters compute step sizes such as 0.009999999999999998 and communication points that
    # are one ulp off the accumulated time: both are legal.
    s, _log = new_slave(fmu)
    try:
        initialise(s)
        s.doStep(0.0, 0.009999999999999998)
        s.doStep(0.01, 0.01)
        assert all(math.isfinite(v) for v in s.getReal(fmu.output_vrs))
    finally:
        close(s)


def test_illegal_calls_refused(fmu):
    # The FMI 2.0 state machine: each refused call answers fmi2Error with a log line.
    s, log = new_slave(fmu)
    fixed = [v for v in fmu.md.modelVariables
             if v.type == "Real" and v.causality == "parameter" and v.variability == "fixed"]
    output = fmu.real_outputs[0]

    def refused(what, call, *args):
        log.clear()
        with pytest.raises(FMICallException):
            call(*args)
        assert log.errors(), f"{what} refused without a log message"

    try:
        refused("doStep before initialisation", s.doStep, 0.0, STEP)
        s.setupExperiment(startTime=0.0, stopTime=2 * STEP)
        s.enterInitializationMode()
        s.exitInitializationMode()
        refused("setReal of an output", s.setReal, [output.valueReference], [1.0])
        if fixed:
            refused("setReal of a fixed parameter after initialisation", s.setReal,
                    [fixed[0].valueReference], [float(fixed[0].start)])
        refused("doStep from the wrong communication point", s.doStep, 5.0, STEP)
        s.doStep(0.0, STEP)
        s.doStep(STEP, STEP)
        refused("doStep past the stop time", s.doStep, 2 * STEP, STEP)
        s.terminate()
        refused("doStep after terminate", s.doStep, 2 * STEP, STEP)
    finally:
        s.freeInstance()


# --- reset -------------------------------------------------------------------------------------


def test_reset_replays_first_run(fmu):
    s, _log = new_slave(fmu)
    try:
        initialise(s)
        first = bits(run_steps(s, fmu, 100))
        s.reset()
        initialise(s)
        assert bits(run_steps(s, fmu, 100)) == first, "after reset the trajectory differs from the first run"
    finally:
        close(s)


# --- the trivial FMU ---------------------------------------------------------------------------


def test_trivial_y_follows_u(trivial):
    u, y = trivial.var("u").valueReference, trivial.var("y").valueReference
    s, _log = new_slave(trivial)
    try:
        initialise(s)
        s.setReal([u], [3.5])
        s.doStep(0.0, STEP)
        assert s.getReal([y]) == [3.5]
    finally:
        close(s)

