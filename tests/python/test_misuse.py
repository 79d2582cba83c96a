"""Misuse of every built FMU through the common interface: each wrong call
gets an error status and a logger message (never a crash, a hang or a
non-finite output), and fmi2Reset brings the instance back to its start.

Raw C calls (NULL pointers, the interface type, exact status codes) go
through ctypes on the FMU's own library; the rest through fmpy's FMU2Slave,
which raises on an error status. The cases name each FMU's own variables
(support.Interface): an absorber's v, R_load and F are the quarter car's
F_absorber, z_road and v_piston."""
import ctypes
import math

import numpy as np
import pytest
from fmpy.fmi2 import FMU2Slave, fmi2CoSimulation, fmi2DoStepStatus, fmi2LastSuccessfulTime, fmi2ModelExchange

from support import DIST, FMI2_STATUS, Interface, Library, Recorder, Sim, interface, printf_text, raw, status_of, unpacked

FMUS = sorted(p.stem for p in DIST.glob("*.fmu"))
OK, WARNING, DISCARD, ERROR = 0, 1, 2, 3
UNKNOWN_VR = 987_654
H = 1e-3


def start(io: Interface) -> dict:
    """Values away from the start values, settable again after a reset:
    the second input (and the tunable parameter, if there is one)."""
    return {io.second: 55.0 * io.second_scale, **({io.tunable: 77.0} if io.tunable else {})}


def drive(sim: Sim, n: int = 50):
    """A short run with a moving drive input (an absorber's piston, the car's
    absorber force); returns every Real output after each step (Booleans: get_bool)."""
    rows = []
    for _ in range(n):
        sim.step(H, **{sim.io.drive: 0.1 * sim.io.drive_scale * math.sin(2 * math.pi * sim.time)})
        rows.append(sim.get(*sim.io.outputs))
    return np.array(rows)


def running(fmu: str) -> Sim:
    sim = Sim(fmu, start(interface(fmu)))
    drive(sim, 20)
    return sim


def check_messages(recorder, md):
    """Every message uses a declared category and is printf-safe."""
    declared = {c.name for c in md.logCategories}
    for (_, category, _), raw_message in zip(recorder.messages, recorder.raw_messages):
        assert category in declared, category
        printf_text(raw_message)


def assert_refused(sim: Sim, call, *fragments):
    """`call` fails with fmi2Error and logs why; the outputs stay finite."""
    before = len(sim.messages)
    assert status_of(call) == ERROR
    new = sim.messages[before:]
    assert any(s == ERROR and c == "logStatusError" and all(f in m for f in fragments) for s, c, m in new), new
    check_messages(sim.recorder, sim.md)
    assert_outputs_finite(sim)


def assert_outputs_finite(sim: Sim):
    names = [v.name for v in sim.md.modelVariables if v.type == "Real"]
    values = sim.get(*names)  # fmi2GetReal is allowed in the error state
    assert all(math.isfinite(x) for x in values), dict(zip(names, values))


def assert_reset_restores(sim: Sim):
    """fmi2Reset: instantiated state, start values back, runs like a fresh instance."""
    sim.slave.reset()
    sim.slave.setupExperiment(startTime=0.0)  # allowed only in the instantiated state
    sim.time = 0.0
    sim.slave.enterInitializationMode()
    for v in sim.md.modelVariables:
        if v.type == "Real" and v.start is not None and v.causality in ("input", "parameter"):
            assert sim.get(v.name)[0] == float(v.start), v.name
    sim.slave.exitInitializationMode()
    sim.set(**start(sim.io))
    fresh = Sim(sim.md.coSimulation.modelIdentifier)
    fresh.set(**start(sim.io))
    assert np.array_equal(drive(sim), drive(fresh))
    fresh.free()
    sim.free()


# --- wrong calls on a running instance -------------------------------------

def _set(name, value):
    return lambda s: s.slave.setReal([s.vr[name]], [value])


def _step(dt, h):
    return lambda s: s.slave.doStep(s.time + dt, h)


def _terminate_then_step(s):
    s.slave.terminate()
    s.slave.doStep(s.time, H)


def misuse(fmu: str) -> dict:
    """The wrong calls on a running instance of `fmu` and what their
    messages must say, by its variable names. "drive" is v (the car:
    F_absorber), "second" R_load (z_road), the outputs F ... E_mech (v_piston
    ... z_r); the tunable parameter's cases are for the FMUs that have one
    (R_load_compression). Out of range: 10^6 times the drive's unit scale
    (v = 10^6 m/s), and the second input 5 units below its minimum (R_load = -5)."""
    io = interface(fmu)
    drive, second, first, last = io.drive, io.second, io.outputs[0], io.outputs[-1]
    below = io.second_min - 5.0 * io.second_scale
    cases = {
        "set_first_output": (_set(first, 1.0), (f"'{first}'", "cannot be set")),
        "set_last_output": (_set(last, 0.0), (f"'{last}'", "cannot be set")),
        "set_unknown_vr": (lambda s: s.slave.setReal([UNKNOWN_VR], [1.0]), ("unknown value reference", str(UNKNOWN_VR))),
        "get_unknown_vr": (lambda s: s.slave.getReal([UNKNOWN_VR]), ("unknown value reference", str(UNKNOWN_VR))),
        "step_zero": (_step(0.0, 0.0), ("communicationStepSize",)),
        "step_negative": (_step(0.0, -H), ("communicationStepSize",)),
        "step_nan": (_step(0.0, float("nan")), ("communicationStepSize",)),
        "step_inf": (_step(0.0, float("inf")), ("communicationStepSize",)),
        "time_ahead": (_step(0.5, H), ("currentCommunicationPoint",)),
        "time_repeated": (_step(-H, H), ("currentCommunicationPoint",)),
        "time_nan": (lambda s: s.slave.doStep(float("nan"), H), ("currentCommunicationPoint",)),
        "drive_nan": (_set(drive, float("nan")), (f"{drive} = NaN", "finite")),
        "drive_inf": (_set(drive, float("inf")), (f"{drive} = inf", "finite")),
        "drive_minus_inf": (_set(drive, float("-inf")), (f"{drive} = -inf", "finite")),
        "drive_absurd": (_set(drive, 1e6 * io.drive_scale), (f"{drive} = {1e6 * io.drive_scale:.15g}", "range")),
        "drive_absurd_negative": (_set(drive, -1e6 * io.drive_scale), (f"{drive} = {-1e6 * io.drive_scale:.15g}", "range")),
        "second_nan": (_set(second, float("nan")), (second, "finite")),
        "second_inf": (_set(second, float("inf")), (second, "finite")),
        "second_below_min": (_set(second, below), (f"{second} = {below:.15g}", "range")),
        "step_after_terminate": (_terminate_then_step, ("fmi2DoStep", "terminated")),
        "enter_initialization_again": (lambda s: s.slave.enterInitializationMode(),
                                       ("fmi2EnterInitializationMode", "step complete")),
        "setup_experiment_again": (lambda s: s.slave.setupExperiment(startTime=0.0),
                                   ("fmi2SetupExperiment", "step complete")),
    }
    if io.tunable:
        cases["tunable_nan"] = (_set(io.tunable, float("nan")), (io.tunable, "finite"))
        cases["tunable_negative"] = (_set(io.tunable, -5.0), (f"{io.tunable} = -5", "range"))
    return cases


def pytest_generate_tests(metafunc):
    # Every test runs on every FMU; test_misuse_is_refused_and_reset_recovers
    # on each case of misuse(fmu).
    if metafunc.function is test_misuse_is_refused_and_reset_recovers:
        pairs = [(fmu, case) for fmu in FMUS for case in misuse(fmu)]
        metafunc.parametrize("fmu, case", pairs, ids=[f"{case}-{fmu}" for fmu, case in pairs])
    else:
        metafunc.parametrize("fmu", FMUS)


def test_misuse_is_refused_and_reset_recovers(fmu, case):
    call, fragments = misuse(fmu)[case]
    sim = running(fmu)
    inputs_before = sim.get(sim.io.drive, sim.io.second)
    assert_refused(sim, lambda: call(sim), *fragments)
    assert sim.get(sim.io.drive, sim.io.second) == inputs_before  # a refused value is not stored
    # The error state refuses further steps until the reset.
    assert status_of(lambda: sim.slave.doStep(sim.time, H)) == ERROR
    assert_reset_restores(sim)


def test_fixed_parameter_refused_while_stepping(fmu):
    sim = running(fmu)
    name = sim.io.fixed
    assert_refused(sim, lambda: _set(name, 1.0)(sim), f"'{name}'", "step complete")
    assert_reset_restores(sim)


# --- wrong calls before initialization -------------------------------------

def _enter_then_step(s):
    s.slave.setupExperiment(startTime=0.0)
    s.slave.enterInitializationMode()
    s.slave.doStep(0.0, H)


def _setup(**kwargs):
    return lambda s: s.slave.setupExperiment(**kwargs)


EARLY = {
    "setup_nan_start": (_setup(startTime=float("nan")), ("fmi2SetupExperiment", "start")),
    "setup_stop_before_start": (_setup(startTime=1.0, stopTime=0.5), ("fmi2SetupExperiment", "stop")),
    "setup_negative_tolerance": (_setup(tolerance=-1e-6, startTime=0.0), ("fmi2SetupExperiment", "tolerance")),
    "step_instantiated": (lambda s: s.slave.doStep(0.0, H), ("fmi2DoStep", "'instantiated'")),
    "step_initialization_mode": (_enter_then_step, ("fmi2DoStep", "'initialization mode'")),
    "get_real_instantiated": (lambda s: s.slave.getReal([s.vr[s.io.outputs[0]]]), ("fmi2GetReal", "'instantiated'")),
    "exit_without_enter": (lambda s: s.slave.exitInitializationMode(), ("fmi2ExitInitializationMode", "'instantiated'")),
    "terminate_instantiated": (lambda s: s.slave.terminate(), ("fmi2Terminate", "'instantiated'")),
}


@pytest.mark.parametrize("case", EARLY)
def test_early_call_is_refused_and_reset_recovers(fmu, case):
    call, fragments = EARLY[case]
    sim = Sim(fmu, initialize=False)
    assert_refused(sim, lambda: call(sim), *fragments)
    assert_reset_restores(sim)


def test_steps_must_follow_start_and_stop_time(fmu):
    sim = Sim(fmu, initialize=False)
    sim.slave.setupExperiment(startTime=1.5, stopTime=1.505)
    sim.slave.enterInitializationMode()
    sim.slave.exitInitializationMode()
    assert_refused(sim, lambda: sim.slave.doStep(0.0, H), "currentCommunicationPoint = 0 s", "expected 1.5 s")
    sim.slave.reset()
    sim.slave.setupExperiment(startTime=1.5, stopTime=1.505)
    sim.slave.enterInitializationMode()
    sim.slave.exitInitializationMode()
    sim.time = 1.5
    for _ in range(5):  # t accumulates rounding: compared with a tolerance
        sim.step(H, **{sim.io.drive: 0.05 * sim.io.drive_scale})
    assert_refused(sim, lambda: sim.slave.doStep(sim.time, H), "stop time")
    assert_reset_restores(sim)


def test_free_in_error_state(fmu):
    sim = running(fmu)
    assert_refused(sim, lambda: sim.slave.setReal([sim.vr[sim.io.drive]], [float("nan")]), sim.io.drive)
    sim.slave.freeInstance()  # allowed in the error state, without a reset


RECOVERABLE = ["drive_nan", "set_first_output", "time_ahead", "step_after_terminate"]


@pytest.mark.parametrize("case", RECOVERABLE)
def test_set_fmu_state_recovers_from_the_error_state(fmu, case):
    """FMI 2.0 (fmi2Error): the simulation can be restarted from an FMU state
    got before the error with fmi2SetFMUstate. An FMU state is a copy
    of model, clock and state machine: the restored instance is back in
    step complete and runs on bit for bit as one that never failed."""
    call, fragments = misuse(fmu)[case]
    sim, twin = running(fmu), running(fmu)
    state = sim.slave.getFMUstate()
    assert_refused(sim, lambda: call(sim), *fragments)
    assert status_of(lambda: sim.slave.doStep(sim.time, H)) == ERROR  # in the error state
    assert status_of(lambda: sim.slave.setFMUstate(state)) == OK
    assert np.array_equal(drive(sim), drive(twin))
    # An error state saved is an error state restored: the state machine is
    # part of it. (Every restore is to the current communication point, as
    # the steps' noSetFMUStatePriorToCurrentPoint promised.)
    good = sim.slave.getFMUstate()
    assert_refused(sim, lambda: call(sim), *fragments)
    in_error = sim.slave.getFMUstate()
    sim.slave.setFMUstate(good)
    assert status_of(lambda: sim.slave.setFMUstate(in_error)) == OK
    assert status_of(lambda: sim.slave.doStep(sim.time, H)) == ERROR
    for s in (state, good, in_error):
        sim.slave.freeFMUstate(s)
    twin.free()
    sim.slave.freeInstance()  # fmi2Terminate is refused in the error state


def test_a_refused_set_fmu_state_leaves_the_error_state_as_it_is(fmu):
    """fmi2SetFMUstate with a NULL state is refused and changes nothing: the
    instance stays in the error state, and fmi2Reset still recovers it."""
    sim = running(fmu)
    assert_refused(sim, lambda: _set(sim.io.drive, float("nan"))(sim), f"{sim.io.drive} = NaN")
    before = len(sim.messages)
    assert raw(sim, "fmi2SetFMUstate", None) == ERROR
    assert any(s == ERROR and "fmi2SetFMUstate" in m and "NULL" in m for s, _, m in sim.messages[before:]), sim.messages[before:]
    assert status_of(lambda: sim.slave.doStep(sim.time, H)) == ERROR
    assert_reset_restores(sim)


# --- instantiation ---------------------------------------------------------

def test_wrong_guid_through_fmpy(fmu):
    unzipdir, _ = unpacked(fmu)
    recorder = Recorder(environment=0xE45A)
    slave = FMU2Slave(guid="{00000000-0000-0000-0000-000000000000}", unzipDirectory=unzipdir,
                      modelIdentifier=fmu, instanceName="wrong")
    with pytest.raises(Exception, match="Failed to instantiate"):
        slave.instantiate(loggingOn=True, callbacks=recorder.callbacks)
    slave.freeLibrary()
    assert [(s, c) for s, c, _ in recorder.messages] == [(ERROR, "logStatusError")]
    assert "unknown GUID {00000000-0000-0000-0000-000000000000}" in recorder.messages[0][2]
    assert recorder.environments == [0xE45A] and recorder.names == ["wrong"]


@pytest.mark.parametrize("guid, fmu_type, name, fragment", [
    (b"{not-a-guid}", 1, b"raw", "unknown GUID {not-a-guid}"),
    (None, 1, b"raw", "fmuGUID is NULL"),
    (b"{\xff\xfe}", 1, b"raw", "fmuGUID is not UTF-8"),
    (b"", 7, b"raw", "fmuType 7"),
    (b"", 1, None, "instanceName"),
    (b"", 1, b"", "instanceName"),
], ids=["wrong_guid", "null_guid", "non_utf8_guid", "bad_type", "null_name", "empty_name"])
def test_instantiate_refused_with_message(fmu, guid, fmu_type, name, fragment):
    lib = Library(fmu)
    recorder = Recorder(environment=0xBEEF)
    assert lib.instantiate(recorder, guid=guid, fmu_type=fmu_type, name=name) is None
    lib.close()
    assert len(recorder.messages) == 1
    status, category, message = recorder.messages[0]
    assert (status, category) == (ERROR, "logStatusError") and fragment in message, message
    assert recorder.environments == [0xBEEF]
    check_messages(recorder, lib.md)


def test_each_interface_refuses_the_other_s_calls_with_a_message(fmu):
    """fmi2Instantiate gives a Model Exchange instance (fmuType =
    fmi2ModelExchange) as well as a Co-Simulation one; each refuses a call
    of the other interface with fmi2Error and a message naming both."""
    lib = Library(fmu)
    for fmu_type, call, args, message in (
            (fmi2ModelExchange, "fmi2DoStep", (ctypes.c_double(0.0), ctypes.c_double(H), 1),
             "fmi2DoStep is a Co-Simulation function: this instance was instantiated for Model Exchange"),
            (fmi2CoSimulation, "fmi2SetTime", (ctypes.c_double(0.0),),
             "fmi2SetTime is a Model Exchange function: this instance was instantiated for Co-Simulation")):
        recorder = Recorder(environment=0xBEEF)
        c = lib.instantiate(recorder, fmu_type=fmu_type)
        assert c is not None and recorder.messages == []
        assert lib.call(call, ctypes.c_void_p(c), *args) == ERROR
        assert recorder.messages == [(ERROR, "logStatusError", message)], recorder.messages
        check_messages(recorder, lib.md)
        lib.call("fmi2FreeInstance", c)
    lib.close()


def test_null_callback_struct_refused(fmu):
    lib = Library(fmu)
    assert lib.instantiate(None) is None
    lib.close()


def test_null_logger_function_is_survivable(fmu):
    """A callback struct without a logger: the instance works, errors are
    returned as statuses and nothing dereferences the NULL logger."""
    lib = Library(fmu)
    recorder = Recorder(with_logger=False)
    c = lib.instantiate(recorder)
    assert c is not None
    assert lib.call("fmi2DoStep", c, 0.0, H, 1) == ERROR  # not yet initialised
    assert lib.call("fmi2Reset", c) == OK
    assert lib.call("fmi2SetupExperiment", c, 0, 0.0, 0.0, 0, 0.0) == OK
    assert lib.call("fmi2EnterInitializationMode", c) == OK
    assert lib.call("fmi2ExitInitializationMode", c) == OK
    assert lib.call("fmi2DoStep", c, 0.0, H, 1) == OK
    lib.call("fmi2FreeInstance", c)
    lib.close()


# --- NULL pointers on a running instance -----------------------------------

def test_null_pointers_refused(fmu):
    sim = running(fmu)
    vr = (ctypes.c_uint * 1)(sim.vr[sim.io.outputs[0]])
    value = (ctypes.c_double * 1)(0.0)
    lib = sim.slave.dll
    assert lib.fmi2DoStep(None, sim.time, H, 1) == ERROR
    assert lib.fmi2GetReal(None, vr, 1, value) == ERROR
    lib.fmi2FreeInstance(None)
    for fname, args, fragment in [
        ("fmi2GetReal", (vr, 1, None), "value[] is NULL"),
        ("fmi2GetReal", (None, 1, value), "vr[] is NULL"),
        ("fmi2SetReal", (None, 1, value), "vr[] is NULL"),
        ("fmi2SetDebugLogging", (1, 1, None), "categories[] is NULL"),
        ("fmi2GetRealStatus", (fmi2LastSuccessfulTime, None), "value is NULL"),
    ]:
        before = len(sim.messages)
        assert raw(sim, fname, *args) == ERROR, fname
        assert any(s == ERROR and fragment in m for s, _, m in sim.messages[before:]), (fname, sim.messages[before:])
        assert_outputs_finite(sim)
        sim.slave.reset()
        sim.slave.setupExperiment(startTime=0.0)
        sim.slave.enterInitializationMode()
        sim.slave.exitInitializationMode()
        sim.time = 0.0
        drive(sim, 5)
    sim.free()


# --- absurd but allowed inputs: finite, physically valid -------------------

@pytest.mark.parametrize("v_name", ["max", "min"])
def test_extreme_allowed_inputs_stay_finite(fmu, v_name):
    """At the drive's declared limit (an absorber's velocity, the car's
    force), from rest in one step, with the second input at its minimum (an
    absorber's short circuit, the car's road 10 m down), with a huge and a
    tiny step: never a non-finite output."""
    io = interface(fmu)
    sim = Sim(fmu, {**io.second_on, io.second: io.second_min})
    v = sim.var[io.drive]
    v_limit = float(v.max if v_name == "max" else v.min)
    for h in (1e-3, 1e-12, 1.0, 100.0, 1e-3):
        status = raw(sim, "fmi2SetReal", (ctypes.c_uint * 1)(sim.vr[io.drive]), 1, (ctypes.c_double * 1)(v_limit))
        assert status == OK
        before = len(sim.messages)
        status = raw(sim, "fmi2DoStep", sim.time, h, 1)
        # Legal inputs: the step is done, fmi2OK even where a physical limit
        # is reached (an end stop, say: its event is logged with fmi2OK).
        new = sim.messages[before:]
        assert status == OK, (h, FMI2_STATUS[status], new)
        assert all(s == OK for s, _, _ in new), new
        assert_outputs_finite(sim)
        sim.time += h
    check_messages(sim.recorder, sim.md)
    if io.absorber:
        F, v_out, P_mech = sim.get("F", "v", "P_mech")
        assert F * v_out >= 0 and P_mech == pytest.approx(F * v_out)  # still a resisting force


# --- logging ---------------------------------------------------------------

def discard_message_count(sim: Sim) -> int:
    """fmi2GetStatus(fmi2DoStepStatus) returns fmi2Discard with a
    logStatusDiscard message; count how many messages it produced."""
    before = len(sim.messages)
    value = ctypes.c_int(0)
    assert raw(sim, "fmi2GetStatus", fmi2DoStepStatus, ctypes.byref(value)) == DISCARD
    new = sim.messages[before:]
    assert all((s, c) == (DISCARD, "logStatusDiscard") for s, c, _ in new), new
    return len(new)


def test_debug_logging_category_filter(fmu):
    sim = running(fmu)
    assert discard_message_count(sim) == 1
    sim.slave.setDebugLogging(True, ["logStatusError"])
    assert discard_message_count(sim) == 0
    sim.slave.setDebugLogging(True, ["logStatusDiscard"])
    assert discard_message_count(sim) == 1
    sim.slave.setDebugLogging(False, [])
    assert discard_message_count(sim) == 0
    sim.slave.setDebugLogging(True, ["logAll"])
    assert discard_message_count(sim) == 1
    sim.slave.setDebugLogging(True, [])
    assert discard_message_count(sim) == 1
    check_messages(sim.recorder, sim.md)
    sim.free()


def test_logging_off_still_reports_errors(fmu):
    sim = Sim(fmu, start(interface(fmu)), logging_on=False)
    drive(sim, 5)
    assert discard_message_count(sim) == 0
    first = sim.io.outputs[0]
    assert_refused(sim, lambda: sim.slave.setReal([sim.vr[first]], [1.0]), f"'{first}'")
    assert_reset_restores(sim)


def test_unknown_log_category_warns(fmu):
    sim = running(fmu)
    names = (ctypes.c_char_p * 2)(b"logStatusWarning", b"logNoSuchCategory")
    before = len(sim.messages)
    assert raw(sim, "fmi2SetDebugLogging", 1, 2, names) == WARNING
    new = sim.messages[before:]
    assert len(new) == 1 and new[0][:2] == (WARNING, "logStatusWarning") and "logNoSuchCategory" in new[0][2], new
    drive(sim, 5)  # a warning leaves the instance usable
    sim.free()


def test_status_of_tells_warning_from_ok(fmu):
    """fmpy raises only above fmi2Warning: support.status_of still sees the
    warning of a call that returned, and OK where there was none."""
    sim = running(fmu)
    assert status_of(lambda: sim.slave.setDebugLogging(True, ["logStatusWarning"])) == OK
    assert status_of(lambda: sim.slave.setDebugLogging(True, ["logStatusWarning", "logNoSuchCategory"])) == WARNING
    if sim.io.interpolates:  # the derivative of an input other than the drive is ignored
        assert status_of(lambda: sim.slave.setRealInputDerivatives([sim.vr[sim.io.second]], [1], [0.0])) == WARNING
    assert status_of(lambda: sim.step(H, **{sim.io.drive: 0.01 * sim.io.drive_scale})) == OK
    assert status_of(lambda: sim.slave.setReal([sim.vr[sim.io.outputs[0]]], [1.0])) == ERROR
    sim.slave.freeInstance()  # fmi2Terminate is refused in the error state


def test_literal_percent_reaches_host_intact(fmu):
    """Messages carrying user text with '%' (and printf conversions) reach
    a printf-style host unchanged: every '%' is escaped as '%%'."""
    sim = running(fmu)
    odd = b"100%_%s%d%n%"
    names = (ctypes.c_char_p * 2)(b"logStatusWarning", odd)
    before = len(sim.recorder.raw_messages)
    assert raw(sim, "fmi2SetDebugLogging", 1, 2, names) == WARNING
    (message,) = sim.recorder.raw_messages[before:]
    assert odd.decode() in printf_text(message)
    sim.free()

    lib = Library(fmu)
    recorder = Recorder()
    assert lib.instantiate(recorder, guid=b"{50%-off-%s}") is None
    lib.close()
    assert "unknown GUID {50%-off-%s}" in printf_text(recorder.raw_messages[0])


def test_component_environment_and_name_passed_back(fmu):
    env = 0x5EED_F00D
    sim = Sim(fmu, start(interface(fmu)), environment=env, instance_name="front-left")
    drive(sim, 5)
    discard_message_count(sim)
    assert_refused(sim, lambda: sim.slave.setReal([sim.vr[sim.io.drive]], [float("nan")]), sim.io.drive)
    assert len(sim.recorder.environments) >= 2
    assert set(sim.recorder.environments) == {env}
    assert set(sim.recorder.names) == {"front-left"}
    sim.slave.reset()
    sim.slave.freeInstance()
