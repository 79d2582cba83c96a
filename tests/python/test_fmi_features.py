"""Every capability flag of our model descriptions, exercised through fmpy
on every built FMU that declares it (one declared false, on every FMU that
does so: its refusal), plus the status functions and the Integer and String
variables. A flag value without a test here fails the first test. The tests
drive and read each FMU's own variables (support.Interface): an absorber's
v -> F, P_elec, the quarter car's F_absorber -> v_piston, travel."""
import json
import math
import subprocess
import sys
import zipfile
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE

from support import DIST, Sim, interface, sinusoid

FMUS = sorted(DIST.glob("*.fmu"))
IDS = [p.stem for p in FMUS]
# The FMUs with and without input derivatives (canInterpolateInputs) and
# output derivatives (maxOutputDerivativeOrder): the absorbers, and the car.
INTERPOLATING = [i for i in IDS if interface(i).interpolates]
HOLDING = [i for i in IDS if not interface(i).interpolates]
DERIVING = [i for i in IDS if interface(i).output_derivatives >= 1]
NOT_DERIVING = [i for i in IDS if interface(i).output_derivatives == 0]
H = 1e-3
V, X, A = sinusoid(0.01, 2.0)

# The flag values this file proves: for each value, the test named after it.
TESTED_FLAGS = {
    "canGetAndSetFMUstate": {True: "test_get_and_set_state_replays_bit_identically"},
    "canSerializeFMUstate": {True: "test_a_serialized_state_crosses_processes"},
    "canInterpolateInputs": {True: "test_input_derivatives_make_the_step_follow_the_masters_ramp",
                             False: "test_input_derivatives_are_refused_where_inputs_are_held"},
    "maxOutputDerivativeOrder": {1: "test_output_derivatives_follow_the_output_trend",
                                 0: "test_output_derivatives_are_refused_where_none_are_provided"},
    "providesDirectionalDerivative": {True: "test_directional_derivative_is_the_sensitivity_of_the_next_step"},
    "canHandleVariableCommunicationStepSize": {True: "test_variable_communication_steps"},
    "canBeInstantiatedOnlyOncePerProcess": {False: "test_instances_in_one_process_are_independent"},
    "canNotUseMemoryManagementFunctions": {True: "test_the_memory_callbacks_are_never_called"},
    "canRunAsynchronuously": {False: "test_cancel_step_is_refused_steps_are_synchronous"},
    "needsExecutionTool": {False: "test_get_and_set_state_replays_bit_identically"},
}
# The flags of two values: an absorber's, and a system's (the car's:
# src/registry.rs SYSTEM_CAPABILITIES), which holds its inputs.
ABSORBER_AND_SYSTEM = {"canInterpolateInputs": (True, False), "maxOutputDerivativeOrder": (1, 0)}


def runs_on(test: str, identifier: str) -> bool:
    """Whether `test` is a test function of this module that pytest runs on
    `identifier`: parametrized over identifier with it among the values, and
    not marked skip or xfail."""
    fn = globals().get(test)
    if not (callable(fn) and test.startswith("test_")):
        return False
    marks = getattr(fn, "pytestmark", [])
    if any(m.name in ("skip", "skipif", "xfail") for m in marks):
        return False
    return any(m.name == "parametrize" and "identifier" in [a.strip() for a in m.args[0].split(",")]
               and any(identifier == (p[0] if isinstance(p, tuple) else p) for p in m.args[1]) for m in marks)


@pytest.mark.parametrize("fmu", FMUS, ids=IDS)
def test_capability_flags_are_exactly_the_tested_ones(fmu):
    # Read the XML itself (not fmpy's view of it): every capability attribute
    # the CoSimulation element sets must be one this file tests, and the
    # value this FMU declares one whose test runs on it.
    with zipfile.ZipFile(fmu) as z:
        cs = ElementTree.fromstring(z.read("modelDescription.xml")).find("CoSimulation")
    declared = {k: v for k, v in cs.attrib.items() if k != "modelIdentifier"}
    assert set(declared) <= set(TESTED_FLAGS), f"untested capability attributes: {set(declared) - set(TESTED_FLAGS)}"
    parsed = read_model_description(str(fmu)).coSimulation
    absorber = interface(fmu.stem).absorber
    for flag, tests in TESTED_FLAGS.items():
        boolean = all(isinstance(value, bool) for value in tests)
        raw = declared.get(flag, "false" if boolean else "0")
        value = raw == "true" if boolean else int(raw)
        assert value in tests, f"{fmu.stem}: {flag} = {raw}, a value no test here proves"
        if flag in ABSORBER_AND_SYSTEM:
            assert value == ABSORBER_AND_SYSTEM[flag][0 if absorber else 1], (fmu.stem, flag, raw)
        assert getattr(parsed, flag) == value, flag
        assert runs_on(tests[value], fmu.stem), f"{flag} = {raw}: {tests[value]} is not a test that runs on {fmu.stem}"


def drive(sim, k0, n, derivatives=False, outputs=None, scale=1.0):
    """Steps k0 .. k0+n with the drive input at scale·V(t) (an absorber's
    velocity; for the car a force: support.UNIT_SCALE), with dv/dt if
    `derivatives`; the first two Real outputs (or `outputs`) after each."""
    io = sim.io
    out = []
    for k in range(k0, k0 + n):
        t = k * H
        sim.slave.setReal([sim.vr[io.drive]], [scale * io.drive_scale * V(t)])
        if derivatives:
            sim.slave.setRealInputDerivatives([sim.vr[io.drive]], [1], [scale * io.drive_scale * A(t)])
        sim.slave.doStep(t, H)
        out.append(sim.get(*(outputs or io.outputs[:2])))
    return np.array(out)


@pytest.mark.parametrize("identifier, derivatives", [(i, False) for i in IDS] + [(i, True) for i in INTERPOLATING],
                         ids=[f"{i}-held" for i in IDS] + [f"{i}-ramp" for i in INTERPOLATING])
def test_get_and_set_state_replays_bit_identically(identifier, derivatives):
    sim = Sim(identifier)
    drive(sim, 0, 300, derivatives)
    state = sim.slave.getFMUstate()
    first = drive(sim, 300, 200, derivatives)
    for _ in range(2):
        sim.slave.setFMUstate(state)
        again = drive(sim, 300, 200, derivatives)
        assert again.tobytes() == first.tobytes()
    sim.slave.freeFMUstate(state)
    sim.free()


@pytest.mark.parametrize("identifier", IDS)
def test_a_serialized_state_crosses_processes(identifier, tmp_path):
    state_file = tmp_path / "state.bin"
    worker = [sys.executable, str(Path(__file__).with_name("state_worker.py"))]
    cwd = Path(__file__).parent

    def run(mode):
        r = subprocess.run(worker + [mode, identifier, str(state_file)], capture_output=True, text=True, cwd=cwd)
        assert r.returncode == 0, r.stderr
        return json.loads(r.stdout)

    saved = run("save")
    loaded = run("load")
    assert state_file.stat().st_size > 40
    assert loaded["outputs"] == saved["outputs"], "bit-identical continuation in another process"
    assert loaded["messages"] == []


@pytest.mark.parametrize("identifier", IDS)
def test_a_corrupted_serialized_state_is_refused_with_a_message(identifier):
    sim = Sim(identifier)
    drive(sim, 0, 20)
    state = sim.slave.getFMUstate()
    data = bytearray(sim.slave.serializeFMUstate(state))
    data[-1] ^= 0x10
    with pytest.raises(FMICallException, match="status 3"):
        sim.slave.deSerializeFMUstate(bytes(data))
    assert any("checksum mismatch" in m for _, _, m in sim.messages), sim.messages


def rms(x):
    return float(np.sqrt(np.mean(np.square(x))))


@pytest.mark.parametrize("identifier", INTERPOLATING)
def test_input_derivatives_make_the_step_follow_the_masters_ramp(identifier):
    """With dv/dt set, v ramps over each 2 ms step instead of being held:
    the force comes closer to a 20 µs run's."""
    fine = Sim(identifier)
    n_fine, every = 25_000, 100
    ref = []
    for k in range(n_fine):
        t = k * 2e-5
        fine.slave.setReal([fine.vr["v"]], [V(t)])
        fine.slave.doStep(t, 2e-5)
        if (k + 1) % every == 0:
            ref.append(fine.get("F")[0])
    ref = np.array(ref)[50:]  # 2 ms samples after 0.1 s

    def coarse(derivatives):
        sim = Sim(identifier)
        out = []
        for k in range(250):
            t = k * 2e-3
            sim.slave.setReal([sim.vr["v"]], [V(t)])
            if derivatives:
                status = sim.slave.fmi2SetRealInputDerivatives(sim.slave.component, *vr_args([sim.vr["v"]], [1], [A(t)]))
                assert status == 0
            sim.slave.doStep(t, 2e-3)
            out.append(sim.get("F")[0])
        return np.array(out)[50:]

    err_held = rms(coarse(False) - ref)
    err_ramp = rms(coarse(True) - ref)
    # Measured err_ramp/err_held: RackPinion 0.46, Hydraulic 0.16, Pneumatic 0.013,
    # BallScrew 0.46, Cable 0.33 (what remains is the state's own 2 ms discretisation).
    assert err_ramp < 0.75 * err_held, (err_ramp, err_held, rms(ref))


def vr_args(vrs, orders, values):
    from ctypes import c_double, c_int, c_uint
    return (c_uint * len(vrs))(*vrs), len(vrs), (c_int * len(vrs))(*orders), (c_double * len(vrs))(*values)


@pytest.mark.parametrize("identifier", INTERPOLATING)
def test_input_derivatives_of_other_inputs_are_ignored_with_a_warning(identifier):
    sim = Sim(identifier)
    status = sim.slave.fmi2SetRealInputDerivatives(sim.slave.component, *vr_args([sim.vr["R_load"]], [1], [5.0]))
    assert status == 1  # fmi2Warning
    assert any("ignored R_load" in m for _, _, m in sim.messages)
    with pytest.raises(FMICallException, match="status 3"):
        sim.slave.setRealInputDerivatives([sim.vr["F"]], [1], [1.0])
    assert any("'F'" in m and "cannot be set" in m for _, _, m in sim.messages), sim.messages


@pytest.mark.parametrize("identifier", HOLDING)
def test_input_derivatives_are_refused_where_inputs_are_held(identifier):
    """canInterpolateInputs = false: fmi2SetRealInputDerivatives is refused
    (fmi2Error) with a message naming the capability, for each input, before
    and after initialisation; nothing of it is kept (after a reset the
    instance runs as a fresh one)."""
    io = interface(identifier)
    for initialize in (False, True):
        for name in (io.drive, io.second):
            sim = Sim(identifier, initialize=initialize)
            with pytest.raises(FMICallException, match="status 3"):
                sim.slave.setRealInputDerivatives([sim.vr[name]], [1], [1e3])
            assert any(s == 3 and "canInterpolateInputs = false" in m for s, _, m in sim.messages), sim.messages
    sim.slave.reset()
    sim.slave.setupExperiment(startTime=0.0)
    sim.slave.enterInitializationMode()
    sim.slave.exitInitializationMode()
    assert drive(sim, 0, 50).tobytes() == drive(Sim(identifier), 0, 50).tobytes()


@pytest.mark.parametrize("identifier", INTERPOLATING)
def test_an_extrapolation_beyond_the_speed_limit_is_discarded(identifier):
    sim = Sim(identifier)
    drive(sim, 0, 10)
    sim.slave.setRealInputDerivatives([sim.vr["v"]], [1], [9e5])
    with pytest.raises(FMICallException, match="status 2"):
        sim.slave.doStep(10 * H, 0.1)
    assert sim.slave.getRealStatus(2) == pytest.approx(10 * H)  # fmi2LastSuccessfulTime
    assert sim.slave.getBooleanStatus(3) is False  # fmi2Terminated
    assert any("extrapolated" in m for _, _, m in sim.messages)


def third_difference_bound(y, h):
    """3·h²·max|y'''| from the outputs: the truncation error of the central
    difference plus that of the three-point extrapolation (11/6·h²·y''')."""
    d3 = np.abs(y[3:] - 3 * y[2:-1] + 3 * y[1:-2] - y[:-3]) / h**3
    return 3 * h * h * np.max(d3[50:], axis=0)


def derivative_run(identifier, velocity, acceleration, n):
    sim = Sim(identifier)
    refs = [sim.vr["F"], sim.vr["P_elec"]]
    y, dy = [], []
    for k in range(n):
        t = k * H
        sim.slave.setReal([sim.vr["v"]], [velocity(t)])
        sim.slave.setRealInputDerivatives([sim.vr["v"]], [1], [acceleration(t)])
        sim.slave.doStep(t, H)
        y.append(sim.slave.getReal(refs))
        dy.append(sim.slave.getRealOutputDerivatives(refs, [1, 1]))
    return sim, np.array(y), np.array(dy)


@pytest.mark.parametrize("identifier", DERIVING)
def test_output_derivatives_follow_the_output_trend(identifier):
    """Constant piston acceleration given as dv/dt: the probes continue the
    inputs exactly as the next steps do, so the derivative equals the
    three-point extrapolation of the real next outputs; and it matches the
    central differences of the outputs within their truncation error."""
    sim, y, dy = derivative_run(identifier, lambda t: 2.0 * t, lambda t: 2.0, 200)
    forward = (-2.5 * y[1:-2] + 4.0 * y[2:-1] - 1.5 * y[3:]) / H
    central = (y[2:] - y[:-2]) / (2 * H)
    bound = third_difference_bound(y, H)
    for j, name in enumerate(["F", "P_elec"]):
        scale = np.max(np.abs(central[50:, j]))
        assert scale > 0, name
        assert np.max(np.abs(dy[50:-3, j] - forward[50:, j])) <= 1e-6 * scale, name
        assert np.max(np.abs(dy[51:-1, j] - central[50:, j])) <= 1e-4 * scale + bound[j], name
    with pytest.raises(FMICallException):
        sim.slave.getRealOutputDerivatives([sim.vr["F"]], [2])
    assert any("maxOutputDerivativeOrder" in m for _, _, m in sim.messages)


@pytest.mark.parametrize("identifier", DERIVING)
def test_output_derivatives_follow_a_sinusoidal_drive(identifier):
    """With jerk (the inertial force's rate matters): against central
    differences of the FMU's own outputs, within 1 % (the jerk estimate's
    O(h)) plus the truncation error of the two formulas. Measured on
    RackPinion: 0.2 % of the largest derivative."""
    _, y, dy = derivative_run(identifier, V, A, 400)
    central = (y[2:] - y[:-2]) / (2 * H)
    bound = third_difference_bound(y, H)
    for j, name in enumerate(["F", "P_elec"]):
        scale = np.max(np.abs(central[50:, j]))
        err = np.max(np.abs(dy[51:-1, j] - central[50:, j]))
        assert err <= 1e-2 * scale + bound[j], (name, err / scale, bound[j] / scale)


@pytest.mark.parametrize("identifier", NOT_DERIVING)
def test_output_derivatives_are_refused_where_none_are_provided(identifier, fmi_version):
    """maxOutputDerivativeOrder = 0 (in both standards' descriptions):
    fmi2GetRealOutputDerivatives and fmi3GetOutputDerivatives are refused
    (error) for every Real output with a message naming the capability."""
    assert interface(identifier, fmi_version).output_derivatives == 0
    function = "fmi2GetRealOutputDerivatives" if fmi_version == 2 else "fmi3GetOutputDerivatives"
    for name in interface(identifier).outputs:
        sim = Sim(identifier)
        drive(sim, 0, 5)
        with pytest.raises(FMICallException, match="status 3"):
            sim.slave.getRealOutputDerivatives([sim.vr[name]], [1])
        assert any(s == 3 and function in m and "maxOutputDerivativeOrder = 0" in m for s, _, m in sim.messages), sim.messages


@pytest.mark.parametrize("identifier", IDS)
def test_directional_derivative_is_the_sensitivity_of_the_next_step(identifier, fmi_version):
    """Against central differences of the next step, to each input (the car
    with its road from z_road, so that both act)."""
    io = interface(identifier)
    sim = Sim(identifier, io.second_on)
    drive(sim, 0, 200)
    unknowns = [sim.vr[n] for n in io.outputs[:2]]
    drive_vr = sim.vr[io.drive]
    state = sim.slave.getFMUstate()
    t = 200 * H
    v0 = io.drive_scale * V(t)
    for known, u0, du in [(io.drive, v0, 1e-5 * io.drive_scale), (io.second, 30.0 * io.second_scale, 1e-2 * io.second_scale)]:
        sim.slave.setReal([drive_vr], [v0])
        jac = sim.slave.getDirectionalDerivative(unknowns, [sim.vr[known]], [1.0])
        fd = []
        for sign in (+1, -1):
            sim.slave.setFMUstate(state)
            sim.slave.setReal([drive_vr], [v0])
            sim.slave.setReal([sim.vr[known]], [u0 + sign * du])
            sim.slave.doStep(t, H)
            fd.append(np.array(sim.slave.getReal(unknowns)))
        sim.slave.setFMUstate(state)
        sim.slave.setReal([sim.vr[known]], [u0])
        fd = (fd[0] - fd[1]) / (2 * du)
        assert np.all(np.isfinite(jac))
        # The step map is smooth only down to the solver's error control: the
        # outputs carry noise below the solver tolerance (rtol 1e-6), which the reference's
        # difference quotient amplifies by 1/du; a floor of 1e-7 allows for it.
        y = np.abs(np.array(sim.slave.getReal(unknowns))).max()
        noise = 1e-7 * y / du
        assert np.max(np.abs(np.array(jac) - fd)) <= 1e-4 * np.max(np.abs(fd)) + noise, (known, jac, fd, noise)
    sim.slave.freeFMUstate(state)


@pytest.mark.skipif("RackPinionEHSA" not in IDS, reason="RackPinionEHSA not built")
def test_rack_pinion_step_sensitivity_matches_the_closed_form():
    """Held v over h: i relaxes with τ = L/(R_i + R) towards ke·G·v/(R_i + R)
    and F = (G/η)·kt·i (no inertial term: m_eq is the vehicle's), so
    ∂F/∂v = G²·ke·kt/(η·(R_i + R))·(1 − e^(−h/τ)), with nothing of the
    m_eq/h = 119 kN·s/m an inertial force held over the step would add."""
    sim = Sim("RackPinionEHSA")
    drive(sim, 0, 100)
    p = dict(zip(["G", "eta_g", "ke", "kt", "R_i", "L", "R_load"], sim.get("G", "eta_g", "ke", "kt", "R_i", "L", "R_load")))
    r = p["R_i"] + p["R_load"]
    tau = p["L"] / r
    expected = p["G"] ** 2 * p["ke"] * p["kt"] / (p["eta_g"] * r) * (1 - math.exp(-H / tau))
    sim.slave.setReal([sim.vr["v"]], [V(100 * H)])
    jac = sim.slave.getDirectionalDerivative([sim.vr["F"]], [sim.vr["v"]], [1.0])[0]
    assert jac == pytest.approx(expected, rel=1e-4)


@pytest.mark.parametrize("identifier", IDS)
def test_variable_communication_steps(identifier):
    """Steps of 0.5, 1 and 2 ms in turn land on the same trajectory as
    constant 0.1 ms steps (compared at the shared communication points).
    An absorber is driven by v(t) given at each step's start. A car's inputs
    (its first force and, on its road input, its first road height z_road)
    are held over the mixed steps' intervals in both runs, so that the two
    see the same inputs: on its road input the car is exact at any step; on
    its generated road, a profile of distance with the same heights
    whatever the steps, only the road's mean over each step differs."""
    io = interface(identifier)
    # A car's body height and its (first) suspension travel.
    names = ("E_elec", "x") if io.absorber else ("z_body", next(n for n in io.outputs if n.startswith("travel")))
    mixed_sizes = [5e-4, 1e-3, 2e-3, 5e-4]
    breaks = np.cumsum([0.0] + mixed_sizes * 100)

    def held(signal, t):
        """An absorber's input at t; a car's at the start of the mixed step
        holding t, and 0 over the first (the car's first step takes its
        absorber at rest whatever its input)."""
        if io.absorber:
            return signal(t)
        start = breaks[np.searchsorted(breaks, t + 1e-12) - 1]
        return signal(start) if start > 0 else 0.0

    def run(sizes, start, t_end=0.3):
        sim = Sim(identifier, start)
        t, k, out = 0.0, 0, {}
        while t < t_end - 1e-12:
            h = sizes[k % len(sizes)]
            sim.slave.setReal([sim.vr[io.drive]], [io.drive_scale * held(V, t)])
            if start:
                road = held(lambda s: 10.0 * (1 - np.cos(2 * np.pi * 3.0 * s)), t)
                sim.slave.setReal([sim.vr[io.second]], [io.second_scale * road])
            sim.slave.doStep(t, h)
            t, k = t + h, k + 1
            out[round(t, 7)] = sim.get(*names)
        return out

    for start in ([io.second_on] if io.absorber else [io.second_on, {}]):
        fine, mixed = run([1e-4], start), run(mixed_sizes, start)
        common = sorted(set(fine) & set(mixed))
        assert len(common) > 50
        e_f = np.array([fine[t] for t in common])
        e_m = np.array([mixed[t] for t in common])
        if io.absorber:
            assert np.max(np.abs(e_m[:, 1] - e_f[:, 1])) < 0.02 * 0.01  # x within 2 % of the stroke
            assert abs(e_m[-1, 0] - e_f[-1, 0]) < 0.05 * abs(e_f[-1, 0])  # harvested energy within 5 %
        else:
            # Exact on the held input (measured at most 5.7e-13 of the
            # largest); on the generated road within 0.1 % (measured at
            # most 0.04 %, the travel).
            bound = 1e-11 if start else 1e-3
            for j, name in enumerate(names):
                assert np.max(np.abs(e_m[:, j] - e_f[:, j])) < bound * np.max(np.abs(e_f[:, j])), (start, name)


@pytest.mark.parametrize("identifier", [i for i in IDS if not interface(i).absorber])
@pytest.mark.parametrize("h", [1.0947e-13, 1e-15])
def test_a_car_s_outputs_stay_physical_and_continuous_after_any_positive_step(identifier, h):
    """Masters end a run with whatever step reaches the stop time:
    OMSimulator, adding up t += h, ends 2000 steps of 1 ms with one of
    1.1e-13 s. A car on its generated road with a moving force, after
    steps of 1 ms to t = 1.9999999999998905 s, takes one of h: every output
    but the accelerations moves by less than 1e-9 of its largest over the
    run (continuous), and the accelerations, means over the step, are
    those of the next step of 1 µs to 1e-3 of their largest (the
    accelerations there, not a difference of velocities over h)."""
    io = interface(identifier)
    sim = Sim(identifier)
    t, rows = 0.0, []
    for k in range(2000):
        step = 1e-3 if k < 1999 else 1.9999999999998905 - t
        sim.slave.setReal([sim.vr[io.drive]], [io.drive_scale * V(t)])
        sim.slave.doStep(t, step)
        t += step
        rows.append(sim.get(*io.outputs))
    before = np.array(rows[-1])
    sim.slave.doStep(t, h)
    after = np.array(sim.get(*io.outputs))
    sim.slave.doStep(t + h, 1e-6)
    next_step = np.array(sim.get(*io.outputs))
    largest = np.max(np.abs(rows), axis=0)
    accelerations = np.array([name.startswith("a_") for name in io.outputs])
    assert accelerations.any() and np.all(np.isfinite(after))
    moved = np.abs(after - before) / largest
    assert np.all(moved[~accelerations] < 1e-9), dict(zip(io.outputs, moved))
    off = np.abs(after - next_step)[accelerations] / largest[accelerations]
    assert np.all(off < 1e-3), dict(zip(np.array(io.outputs)[accelerations], off))


@pytest.mark.parametrize("identifier", IDS)
def test_instances_in_one_process_are_independent(identifier):
    io = interface(identifier)
    alone = drive(Sim(identifier, instance_name="alone"), 0, 300)
    a = Sim(identifier, instance_name="a")
    b = Sim(identifier, instance_name="b", start_values={**io.second_on, io.second: 5.0 * io.second_scale})
    out_a = []
    for k in range(300):
        out_b = drive(b, k, 1, scale=2.0)
        out_a.append(drive(a, k, 1)[0])
    assert np.array(out_a).tobytes() == alone.tobytes()
    assert out_b[0, 0] != out_a[-1][0]


@pytest.mark.parametrize("identifier", IDS)
def test_the_memory_callbacks_are_never_called(identifier):
    calls = []
    sim = Sim(identifier, initialize=False)
    sim.slave.freeInstance()
    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE(lambda *a: None)
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(lambda n, s: calls.append("alloc"))
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(lambda p: calls.append("free"))
    sim.slave.instantiate(callbacks=cb)
    sim.slave.setupExperiment(startTime=0.0)
    sim.slave.enterInitializationMode()
    sim.slave.exitInitializationMode()
    drive(sim, 0, 50)
    s = sim.slave.getFMUstate()
    sim.slave.deSerializeFMUstate(sim.slave.serializeFMUstate(s), s)
    sim.slave.freeFMUstate(s)
    sim.free()
    assert calls == []


@pytest.mark.parametrize("identifier", IDS)
def test_cancel_step_is_refused_steps_are_synchronous(identifier):
    sim = Sim(identifier)
    drive(sim, 0, 5)
    with pytest.raises(FMICallException, match="status 3"):
        sim.slave.cancelStep()
    assert any("fmi2CancelStep is not allowed" in m for _, _, m in sim.messages)


@pytest.mark.parametrize("identifier", IDS)
def test_status_functions(identifier):
    from ctypes import byref, c_double, c_int
    sim = Sim(identifier)
    drive(sim, 0, 7)
    assert sim.slave.getRealStatus(2) == 7 * H  # fmi2LastSuccessfulTime, exactly the last point
    assert sim.slave.getBooleanStatus(3) is False  # fmi2Terminated
    comp = sim.slave.component
    # Kinds that need an asynchronous step (fmi2Pending) are not available: fmi2Discard.
    for call, value in [(sim.slave.fmi2GetStatus, c_int()), (sim.slave.fmi2GetIntegerStatus, c_int()),
                        (sim.slave.fmi2GetRealStatus, c_double())]:
        with pytest.raises(FMICallException, match="status 2"):
            call(comp, 0, byref(value))  # fmi2DoStepStatus
    assert sim.slave.getTypesPlatform() == "default"
    assert sim.slave.getVersion() == "2.0"


@pytest.mark.parametrize("identifier", IDS)
def test_integer_and_string_variables(identifier):
    sim = Sim(identifier)
    md = read_model_description(str(DIST / f"{identifier}.fmu"))
    types = {v.name: v.type for v in md.modelVariables}
    assert types["steps"] == "Integer" and types["model_identifier"] == "String"
    assert sim.slave.getString([sim.vr["model_identifier"]]) == [identifier.encode()]
    drive(sim, 0, 13)
    assert sim.slave.getInteger([sim.vr["steps"]]) == [13]
    with pytest.raises(FMICallException):
        sim.slave.setInteger([sim.vr["steps"]], [3])
    assert any("'steps'" in m and "cannot be set" in m for _, _, m in sim.messages)
    fresh = Sim(identifier, initialize=False)
    with pytest.raises(FMICallException):
        fresh.slave.setString([fresh.vr["model_identifier"]], ["other"])
    with pytest.raises(FMICallException):
        fresh.slave.getInteger([fresh.vr[fresh.io.outputs[0]]])
