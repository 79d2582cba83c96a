"""The FMI 3.0 archives (dist/fmi3/<id>.fmu) through fmpy's FMU3Slave: what
is FMI 3.0's own (platform tuples in one archive, the instantiation
arguments, fmi3DoStep's outputs, adjoint derivatives, the functions of the
interfaces this FMU does not offer), a misuse subset, the serialized-state
checks, and bit-identity with the FMI 2.0 archive of the same model. The
tests both standards share (state replay, directional derivatives, paper
figures) run through both by the `fmi_version` fixture in their own files.
The tests drive and read each FMU's own variables (support.Interface): an
absorber's v, R_load -> F, P_elec, the quarter car's F_absorber, z_road ->
v_piston, travel."""
import ctypes
import json
import math
import subprocess
import sys
import zipfile
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import pytest
from fmpy.fmi3 import FMU3Slave

from support import DIST, Recorder, Sim, interface, sinusoid, status_of, unpacked

IDS = sorted(p.stem for p in DIST.glob("*.fmu"))
FMUS3 = sorted((DIST / "fmi3").glob("*.fmu"))
H = 1e-3
V, _, _ = sinusoid(0.01, 2.0)
OK, WARNING, DISCARD, ERROR = 0, 1, 2, 3
TUPLES = {"x86_64-linux": ".so", "x86_64-windows": ".dll", "aarch64-linux": ".so"}


def test_every_model_has_an_fmi3_archive():
    # `fmpy validate` and `fmpy simulate` run on each in test_smoke.py.
    assert [p.stem for p in FMUS3] == IDS, f"dist/fmi3 holds {[p.name for p in FMUS3]}, dist holds {IDS}"


@pytest.mark.parametrize("fmu", FMUS3, ids=lambda p: p.stem)
def test_one_archive_holds_every_platform(fmu):
    with zipfile.ZipFile(fmu) as z:
        names = set(z.namelist())
        root = ElementTree.fromstring(z.read("modelDescription.xml"))
    for folder, suffix in TUPLES.items():
        assert f"binaries/{folder}/{fmu.stem}{suffix}" in names, (folder, sorted(n for n in names if n.startswith("binaries/")))
    assert root.get("fmiVersion") == "3.0"
    cs = root.find("CoSimulation")
    # Declared false because not implemented: each has its refusal tested below.
    for flag in ("hasEventMode", "providesIntermediateUpdate", "canReturnEarlyAfterIntermediateUpdate", "mightReturnEarlyFromDoStep"):
        assert cs.get(flag) == "false", flag
    for flag in ("canGetAndSetFMUState", "canSerializeFMUState", "providesDirectionalDerivatives", "providesAdjointDerivatives",
                 "canHandleVariableCommunicationStepSize"):
        assert cs.get(flag) == "true", flag
    # The FMI 2.0 archive's order (each value's test: test_fmi_features.py).
    assert cs.get("maxOutputDerivativeOrder") == str(interface(fmu.stem).output_derivatives)


def drive(sim, k0, n, names=None):
    """Steps k0 .. k0+n with the drive input at V(t) (support.UNIT_SCALE:
    the car's force) and the second input switching every 100 steps between
    40 and 20 (R_load [Ohm]; the car's road z_road, 40 and 20 mm); returns
    every Float64 output after each step, as raw bytes per row."""
    io = sim.io
    names = names or list(io.outputs)
    refs = [sim.vr[n] for n in names]
    rows = []
    for k in range(k0, k0 + n):
        t = k * H
        second = io.second_scale * (20.0 if (k // 100) % 2 else 40.0)
        sim.slave.setReal([sim.vr[io.drive], sim.vr[io.second]], [io.drive_scale * V(t), second])
        sim.slave.doStep(t, H)
        rows.append(np.array(sim.slave.getReal(refs)))
    return names, np.array(rows)


def setups(identifier):
    """(identifier, start values): as built, and for the car also with its
    road from z_road (as built its road is generated inside), so that the
    drive's second input acts in one run."""
    io = interface(identifier)
    return [(identifier, {})] + ([(identifier, io.second_on)] if io.second_on else [])


SETUPS = [s for i in IDS for s in setups(i)]


@pytest.mark.parametrize("identifier, start", SETUPS, ids=[i + "".join(f"-{k}" for k in s) for i, s in SETUPS])
def test_fmi3_and_fmi2_give_bit_identical_outputs(identifier, start):
    two, three = Sim(identifier, start, fmi=2), Sim(identifier, start, fmi=3)
    io = two.io
    names, a = drive(two, 0, 600)
    names3, b = drive(three, 0, 600, names)
    assert a.tobytes() == b.tobytes(), [n for j, n in enumerate(names) if a[:, j].tobytes() != b[:, j].tobytes()]
    assert np.abs(a[:, 0]).max() > 0 and np.abs(a[:, 1]).max() > 0  # F and P_elec; v_piston and travel
    assert three.slave.getInteger([three.vr["steps"]]) == [600]
    assert three.slave.getString([three.vr["model_identifier"]]) == [identifier]
    refs = [two.vr[n] for n in names]
    if io.output_derivatives:
        # fmi3GetOutputDerivatives gives what fmi2GetRealOutputDerivatives does
        # (validated against the outputs' trend in test_fmi_features.py).
        assert (np.array(three.slave.getOutputDerivatives(refs, [1] * len(refs))).tobytes()
                == np.array(two.slave.getRealOutputDerivatives(refs, [1] * len(refs))).tobytes())
        refused(three, lambda: three.slave.getOutputDerivatives([three.vr[io.drive]], [1]), "fmi3GetOutputDerivatives",
                "not a Real output")
    else:  # refused by both standards (test_fmi_features.py)
        refused(three, lambda: three.slave.getOutputDerivatives(refs, [1] * len(refs)), "fmi3GetOutputDerivatives",
                "maxOutputDerivativeOrder = 0")
    two.free()


@pytest.mark.parametrize("identifier", IDS)
def test_instances_in_one_process_are_independent(identifier):
    """Two FMI 3.0 instances of one library, stepped in turn with different
    values of the second input (loads; the car's road heights), each give
    what it gives alone."""
    io = interface(identifier, 3)

    def started(second):
        return Sim(identifier, fmi=3, start_values={**io.second_on, io.second: second * io.second_scale})

    def alone(second):
        sim, out = started(second), []
        for k in range(300):
            sim.step(H, **{io.drive: io.drive_scale * V(k * H)})
            out.append(sim.get(*io.outputs[:2]))
        return out
    a, b = started(20.0), started(60.0)
    together = [[], []]
    for k in range(300):
        for sim, out in zip((a, b), together):
            sim.step(H, **{io.drive: io.drive_scale * V(k * H)})
            out.append(sim.get(*io.outputs[:2]))
    assert together[0] == alone(20.0) and together[1] == alone(60.0)
    assert together[0] != together[1]


@pytest.mark.parametrize("identifier", IDS)
def test_get_and_set_state_replays_bit_identically(identifier):
    sim = Sim(identifier, fmi=3)
    drive(sim, 0, 300, sim.io.outputs[:1])
    state = sim.slave.getFMUstate()
    _, first = drive(sim, 300, 200)
    for _ in range(2):
        sim.slave.setFMUstate(state)
        _, again = drive(sim, 300, 200)
        assert again.tobytes() == first.tobytes()
    sim.slave.freeFMUstate(state)
    sim.free()


@pytest.mark.parametrize("identifier", IDS)
def test_the_independent_variable_is_the_time(identifier):
    sim = Sim(identifier, fmi=3, start_time=0.25)
    assert sim.get("time") == [0.25]
    drive(sim, 250, 10)
    assert sim.get("time") == [pytest.approx(0.26, abs=1e-12)]


@pytest.mark.parametrize("identifier", IDS)
def test_do_step_reports_no_event_no_early_return_and_its_end(identifier):
    sim = Sim(identifier, fmi=3)
    sim.slave.setReal([sim.vr[sim.io.drive]], [0.05 * sim.io.drive_scale])
    assert FMU3Slave.doStep(sim.slave, 0.0, H) == (False, False, False, pytest.approx(H, abs=0))
    h2 = 2.5e-3  # variable step sizes
    assert FMU3Slave.doStep(sim.slave, H, h2) == (False, False, False, H + h2)


def fresh(identifier, **kw):
    return Sim(identifier, fmi=3, **kw)


def refused(sim, call, *fragments):
    before = len(sim.messages)
    assert status_of(call) == ERROR
    new = sim.messages[before:]
    assert any(s == ERROR and c == "logStatusError" and all(f in m for f in fragments) for s, c, m in new), (fragments, new)


@pytest.mark.parametrize("identifier", IDS)
def test_misuse_is_refused_with_a_message(identifier):
    sim = fresh(identifier, initialize=False)
    refused(sim, lambda: sim.slave.doStep(0.0, H), "fmi3DoStep is not allowed in state 'instantiated'")
    sim = fresh(identifier)
    refused(sim, lambda: sim.slave.exitInitializationMode(), "fmi3ExitInitializationMode is not allowed in state 'step mode'")
    sim = fresh(identifier)
    refused(sim, lambda: sim.slave.getFloat64([100_000]), "fmi3GetFloat64", "unknown value reference 100000")
    io = interface(identifier, 3)
    sim = fresh(identifier)
    refused(sim, lambda: sim.slave.setFloat64([sim.vr[io.drive]], [math.nan]), "fmi3SetFloat64", f"{io.drive} = NaN")
    sim = fresh(identifier)
    refused(sim, lambda: sim.slave.setFloat64([sim.vr[io.second]], [math.inf]), "fmi3SetFloat64", f"{io.second} = inf")
    for h in (0.0, -1e-3, math.nan):
        sim = fresh(identifier)
        refused(sim, lambda: sim.slave.doStep(0.0, h), "fmi3DoStep", "communicationStepSize")
    first = io.outputs[0]
    sim = fresh(identifier)
    refused(sim, lambda: sim.slave.setFloat64([sim.vr[first]], [1.0]), "fmi3SetFloat64", f"'{first}'")
    sim = fresh(identifier)
    fixed = next(v.name for v in sim.md.modelVariables if v.causality == "parameter" and v.variability == "fixed")
    refused(sim, lambda: sim.slave.setFloat64([sim.vr[fixed]], [1.0]), "fmi3SetFloat64", f"'{fixed}'", "step mode")
    sim = fresh(identifier)
    refused(sim, lambda: sim.slave.fmi3GetFloat64(sim.slave.component, (ctypes.c_uint32 * 1)(sim.vr[first]), 1,
                                                  (ctypes.c_double * 2)(), 2), "nValues = 2, expected 1")
    sim = fresh(identifier)
    refused(sim, lambda: sim.slave.getInt8([sim.vr[io.drive]]), "fmi3GetInt8", f"variable '{io.drive}' is not of type Int8")
    sim = fresh(identifier)
    refused(sim, lambda: sim.slave.getBoolean([100_000]), "fmi3GetBoolean", "unknown value reference")
    # After an error the instance is terminated (FMI 3.0's error state); reset recovers.
    assert status_of(lambda: sim.slave.reset()) == OK
    sim.slave.enterInitializationMode()
    sim.slave.exitInitializationMode()
    assert status_of(lambda: sim.slave.doStep(0.0, H)) == OK


N = ctypes.c_size_t


CS_INSTANCE = "this instance was instantiated for Co-Simulation"


@pytest.mark.parametrize("call, fragment", [
    (lambda s: s.enterEventMode(), "fmi3EnterEventMode: not supported: this FMU's Co-Simulation has no event mode"),
    (lambda s: s.enterStepMode(), "no event mode"),
    (lambda s: s.enterConfigurationMode(), "no structural parameters"),
    (lambda s: s.updateDiscreteStates(), "fmi3UpdateDiscreteStates: not supported: this FMU's Co-Simulation has no event mode"),
    (lambda s: s.fmi3GetNumberOfContinuousStates(s.component, ctypes.byref(N())),
     f"fmi3GetNumberOfContinuousStates is a Model Exchange function: {CS_INSTANCE}"),
    (lambda s: s.fmi3GetNumberOfVariableDependencies(s.component, 0, ctypes.byref(N())), "providesPerElementDependencies = false"),
    (lambda s: s.fmi3ActivateModelPartition(s.component, 0, 0.0), "Scheduled Execution"),
    (lambda s: s.fmi3GetShiftDecimal(s.component, None, 0, None), "no clocks"),
], ids=["event_mode", "step_mode", "configuration_mode", "discrete_states", "model_exchange", "dependencies",
        "scheduled_execution", "clocks"])
def test_functions_of_interfaces_not_offered_are_refused_with_the_reason(call, fragment):
    sim = fresh("RackPinionEHSA" if "RackPinionEHSA" in IDS else IDS[0])
    refused(sim, lambda: call(sim.slave), fragment)


@pytest.mark.parametrize("identifier", IDS)
def test_instantiation_refusals(identifier):
    unzipdir, md = unpacked(identifier, 3)
    cases = [
        (dict(guid="{00000000-0000-0000-0000-000000000000}"), {}, "unknown GUID"),
        (dict(guid=md.guid), dict(eventModeUsed=True), "eventModeUsed = true"),
    ]
    for ctor, inst, fragment in cases:
        recorder = Recorder()
        slave = FMU3Slave(unzipDirectory=unzipdir, modelIdentifier=identifier, instanceName="wrong", **ctor)
        with pytest.raises(Exception, match="Failed to instantiate"):
            slave.instantiate(loggingOn=True, logMessage=recorder.log3, **inst)
        assert [(s, c) for s, c, _ in recorder.messages] == [(ERROR, "logStatusError")], recorder.messages
        assert "fmi3InstantiateCoSimulation" in recorder.messages[0][2] and fragment in recorder.messages[0][2]
        slave.freeLibrary()
    # Model Exchange is offered: an instance, which refuses Co-Simulation's
    # fmi3DoStep with a message naming both interfaces.
    slave = FMU3Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=identifier)
    recorder = Recorder()
    cb = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p)(recorder.log3)
    me = slave.dll.fmi3InstantiateModelExchange(b"me", md.guid.encode(), None, False, True, None, cb)
    assert me and recorder.messages == []
    flags = [ctypes.c_bool() for _ in range(3)]
    assert slave.dll.fmi3DoStep(me, 0.0, H, True, *map(ctypes.byref, flags), ctypes.byref(ctypes.c_double())) == ERROR
    assert recorder.messages == [(ERROR, "logStatusError",
                                  "fmi3DoStep is a Co-Simulation function: this instance was instantiated for Model Exchange")]
    slave.dll.fmi3FreeInstance(me)
    slave.freeLibrary()


def derivatives_at(sim, unknowns, knowns, u0):
    """Central differences of the next step's outputs to each known."""
    state = sim.slave.getFMUstate()
    t = sim.time
    columns = []
    for known, du in knowns:
        fd = []
        for sign in (+1, -1):
            sim.slave.setFMUstate(state)
            sim.slave.setReal([sim.vr[n] for n in u0], list(u0.values()))
            sim.slave.setReal([sim.vr[known]], [u0[known] + sign * du])
            sim.slave.doStep(t, H)
            fd.append(np.array(sim.slave.getReal([sim.vr[n] for n in unknowns])))
        columns.append((fd[0] - fd[1]) / (2 * du))
    sim.slave.setFMUstate(state)
    sim.slave.setReal([sim.vr[n] for n in u0], list(u0.values()))
    sim.slave.freeFMUstate(state)
    return np.array(columns).T  # unknowns × knowns


@pytest.mark.parametrize("identifier", IDS)
def test_adjoint_derivative_is_the_seed_times_the_jacobian(identifier):
    """The car with its road from z_road, so that both inputs act."""
    io = interface(identifier, 3)
    sim = Sim(identifier, io.second_on, fmi=3)
    drive(sim, 0, 200, io.outputs[:1])
    sim.time = 200 * H
    unknowns = list(io.outputs[:2])
    knowns = [(io.drive, 1e-5 * io.drive_scale), (io.second, 1e-2 * io.second_scale)]
    u0 = {io.drive: io.drive_scale * V(sim.time), io.second: 40.0 * io.second_scale}
    fd = derivatives_at(sim, unknowns, knowns, u0)
    u, k = [sim.vr[n] for n in unknowns], [sim.vr[n] for n, _ in knowns]
    jac = np.array([sim.slave.getDirectionalDerivative(u, [kk], [1.0]) for kk in k]).T
    seed = [0.3, -2.0]
    adjoint = np.array(sim.slave.getAdjointDerivative(u, k, seed, nSensitivity=len(k)))
    # Same Jacobian both ways: the adjoint is seedᵀ·J to rounding.
    assert adjoint == pytest.approx(np.array(seed) @ jac, rel=1e-12, abs=1e-12 * np.abs(jac).max())
    # And J is the central difference of the step (noise floor as in the FMI 2.0 test).
    y = np.abs(np.array(sim.get(*unknowns))).max()
    for j, (_, du) in enumerate(knowns):
        noise = 1e-7 * y / du
        assert np.max(np.abs(jac[:, j] - fd[:, j])) <= 1e-4 * np.max(np.abs(fd[:, j])) + noise, (knowns[j], jac, fd)
    refused(sim, lambda: sim.slave.fmi3GetAdjointDerivative(sim.slave.component, (ctypes.c_uint32 * 2)(*u), 2,
                                                            (ctypes.c_uint32 * 2)(*k), 2, (ctypes.c_double * 1)(1.0), 1,
                                                            (ctypes.c_double * 2)(), 2), "nSeed = 1, expected 2")


def serialized(identifier, fmi, steps=50):
    sim = Sim(identifier, fmi=fmi)
    drive(sim, 0, steps, sim.io.outputs[:1])
    state = sim.slave.getFMUstate()
    data = bytes(sim.slave.serializeFMUstate(state))
    sim.slave.freeFMUstate(state)
    return data


@pytest.mark.parametrize("identifier", IDS)
def test_serialized_states_that_are_not_this_instances_are_refused(identifier):
    good = serialized(identifier, 3)
    other = next(i for i in IDS if i != identifier)
    corrupted = bytearray(good)
    corrupted[-1] ^= 0x10
    cases = [
        (bytes(corrupted), "checksum mismatch"),
        (good[: len(good) // 2], "size"),
        (good[:10], "truncated"),
        (serialized(other, 3), "belongs to the model with GUID"),
        (serialized(identifier, 2), "taken through FMI 2; this instance is FMI 3.0"),
    ]
    for data, fragment in cases:
        sim = Sim(identifier, fmi=3)
        refused(sim, lambda: sim.slave.deSerializeFMUstate(data), "fmi3DeserializeFMUState", fragment)
    sim = Sim(identifier, fmi=3)
    state = sim.slave.deSerializeFMUstate(good)
    sim.slave.setFMUstate(state)
    assert sim.slave.getInteger([sim.vr["steps"]]) == [50]


@pytest.mark.parametrize("identifier", IDS)
def test_a_serialized_state_crosses_processes(identifier, tmp_path):
    state_file = tmp_path / "state.bin"
    worker = [sys.executable, str(Path(__file__).with_name("state_worker.py"))]

    def run(mode):
        r = subprocess.run(worker + [mode, identifier, str(state_file), "3"], capture_output=True, text=True,
                           cwd=Path(__file__).parent)
        assert r.returncode == 0, r.stderr
        return json.loads(r.stdout)

    saved, loaded = run("save"), run("load")
    assert loaded["outputs"] == saved["outputs"], "bit-identical continuation in another process"
    assert loaded["messages"] == []


@pytest.mark.parametrize("identifier", IDS)
def test_no_panic_and_no_crash_on_null_arguments(identifier):
    sim = fresh(identifier)
    dll, c = sim.slave.dll, sim.slave.component
    for call in (
        lambda: dll.fmi3GetFloat64(c, None, 1, (ctypes.c_double * 1)(), 1),
        lambda: dll.fmi3GetFloat64(c, (ctypes.c_uint32 * 1)(0), 1, None, 1),
        lambda: dll.fmi3DoStep(c, ctypes.c_double(0.0), ctypes.c_double(H), True, None, None, None, None),
        lambda: dll.fmi3GetFMUState(c, None),
        lambda: dll.fmi3SerializedFMUStateSize(c, None, None),
    ):
        s = Sim(identifier, fmi=3)
        dll, c = s.slave.dll, s.slave.component
        before = len(s.messages)
        assert call() == ERROR
        assert any(st == ERROR and "NULL" in m for st, _, m in s.messages[before:]), s.messages[before:]
    assert dll.fmi3DoStep(None, ctypes.c_double(0.0), ctypes.c_double(H), True, None, None, None, None) == ERROR
