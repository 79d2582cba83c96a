"""Model Exchange, FMI 2.0 and FMI 3.0: the host integrates the states the
FMU declares, and gets the physics of Co-Simulation.

The oracle of the physics is the same FMU's Co-Simulation step, on the
same input: a velocity held over each 1 ms (a staircase, which fmpy's
input table states with repeated time points, so fmpy takes every change
as an input event and its ME run is exact between events; with an input
that it interpolates, fmpy's root function sets the inputs at its own
times and the stiff current of an electromagnetic absorber makes CVODE
fail). Co-Simulation steps that input exactly in the rack-pinion, the
ball screw and the cable (the closed-form or matrix-exponential step of
their linear circuits and mechanics, with the current's sign change
located inside the step), and integrates the hydraulic's and the
pneumatic's steps (and the cable's steps that switch its diode) at the
relative tolerance the host asks for, here 1e-10: its error is two orders
below ME's at rtol 1e-8, and both far below the bound of 1e-5 of the
peak. fmpy records each event time twice (before and after the event);
the first is the sample Co-Simulation gives at the end of the step.
"""
from __future__ import annotations

import ctypes
import math

import numpy as np
import pytest
from fmpy import simulate_fmu

from me_support import ME, doubles, raw as raw_me_call
from support import Sim, fmu_path, status_of, unpacked
from test_limits import DRIVES

OK, ERROR = 0, 3
H = 1e-3  # s, the input's hold interval and the output interval
RTOL_ME, RTOL_CS = 1e-8, 1e-10
BOUND = 1e-5  # of the peak of F and of P_elec
ABSORBERS = ["RackPinionEHSA", "HydraulicEHSA", "PneumaticEHSA", "BallScrewEHSA", "CableEHSA"]
# The absorbers whose generator current changes sign (the hydraulic's and
# the pneumatic's motors turn one way): their diode circuit switches.
BIDIRECTIONAL = ["RackPinionEHSA", "BallScrewEHSA", "CableEHSA"]
# A road-like stroke: displacement amplitude [m], frequency [Hz], phase [rad].
ROAD = [(0.012, 1.3, 0.0), (0.005, 3.1, 1.0), (0.002, 7.7, 2.0), (0.001, 11.9, 3.0)]


def road_velocity(t):
    return sum(a * 2 * np.pi * f * np.cos(2 * np.pi * f * t + p) for a, f, p in ROAD)


def staircase(velocity, t_end: float, h: float = H, r_load: float = 30.0) -> np.ndarray:
    """fmpy's input table for v = velocity(t_k + h/2) held over [t_k, t_k + h)."""
    tk = np.arange(int(round(t_end / h))) * h
    v = np.repeat([velocity(t + h / 2) for t in tk], 2)
    t = np.repeat(np.append(tk, t_end), 2)[1:-1]
    return np.array(list(zip(t, v, np.full_like(t, r_load))), dtype=[("time", float), ("v", float), ("R_load", float)])


def path(identifier: str, fmi: int):
    return str(fmu_path(identifier, fmi))


def model_exchange(identifier, fmi, inputs, outputs, start=None, logger=None):
    return simulate_fmu(path(identifier, fmi), fmi_type="ModelExchange", solver="CVode", relative_tolerance=RTOL_ME,
                        stop_time=inputs["time"][-1], output_interval=H, input=inputs, output=outputs,
                        start_values=start or {}, debug_logging=logger is not None, logger=logger)


def co_simulation(identifier, fmi, inputs, outputs, start=None):
    return simulate_fmu(path(identifier, fmi), fmi_type="CoSimulation", relative_tolerance=RTOL_CS,
                        stop_time=inputs["time"][-1], step_size=H, output_interval=H, input=inputs, output=outputs,
                        start_values=start or {})


def on_grid(me) -> np.ndarray:
    """The ME rows at the output times, the first of each (before the event)."""
    k = np.rint(me["time"] / H)
    grid = me[np.abs(me["time"] - k * H) < 1e-12]
    _, first = np.unique(np.rint(grid["time"] / H), return_index=True)
    return grid[first]


def assert_same_physics(me, cs, names=("F", "P_elec")):
    me = on_grid(me)
    assert np.array_equal(np.rint(me["time"] / H), np.rint(cs["time"] / H)), (len(me), len(cs))
    for name in names:
        peak = np.max(np.abs(cs[name]))
        error = np.max(np.abs(me[name] - cs[name]))
        assert peak > 0 and error <= BOUND * peak, f"{name}: max |ME - CS| = {error:.3g}, {error / peak:.2e} of the peak {peak:.4g}"


@pytest.mark.parametrize("identifier", ABSORBERS)
def test_model_exchange_has_the_physics_of_co_simulation(identifier, fmi_version):
    inputs = staircase(road_velocity, 2.0)
    me = model_exchange(identifier, fmi_version, inputs, ["F", "P_elec"])
    cs = co_simulation(identifier, fmi_version, inputs, ["F", "P_elec"])
    assert_same_physics(me, cs)


@pytest.mark.parametrize("identifier", BIDIRECTIONAL)
def test_model_exchange_locates_the_diode_switches(identifier, fmi_version):
    """With R_load_compression > 0 the load switches with the sign of the
    current: ME stops at each sign change (an event between the input's
    steps, where the diode's indicator, the current, is 0; the other
    events are at the rated current, where its indicator is 0), and agrees
    with Co-Simulation."""
    inputs, start = staircase(road_velocity, 2.0), {"R_load_compression": 10.0}
    indicators = [v.name for v in unpacked(identifier, fmi_version)[1].modelVariables if v.name.startswith("z_")]
    me = model_exchange(identifier, fmi_version, inputs, ["F", "P_elec", "I_gen", *indicators], start)
    cs = co_simulation(identifier, fmi_version, inputs, ["F", "P_elec", "I_gen"], start)
    assert_same_physics(me, cs)
    off_grid = me[np.abs(me["time"] - np.rint(me["time"] / H) * H) > 1e-9]
    _, first = np.unique(off_grid["time"], return_index=True)
    events = off_grid[first]  # the samples before each state event
    at_root = np.array([[abs(e[z]) <= 1e-6 * np.max(np.abs(me[z])) for z in indicators] for e in events])
    assert at_root.any(axis=1).all(), "every state event is at a root of an indicator"
    diode = events["time"][at_root[:, indicators.index("z_diode")]]
    i = cs["I_gen"]
    switched = np.flatnonzero(np.sign(i[1:]) * np.sign(i[:-1]) < 0)  # the current changes sign in (t_k, t_k+1]
    assert len(switched) > 20, "the drive must reverse the current many times"
    # One diode event in each output interval in which the current changes sign, none elsewhere.
    assert np.array_equal(np.floor(diode / H).astype(int), np.rint(cs["time"][switched] / H).astype(int)), \
        (diode[:5], cs["time"][switched][:5])


# --- the limit flags --------------------------------------------------------

LIMIT_DRIVES = [d for d in DRIVES if d.name in ("ball-screw generator limits", "pneumatic end stop", "hydraulic gas limit")]


def switches(result, flag: str) -> np.ndarray:
    """The rows at which `flag` differs from the row before (the first
    row, if it is set: at the initial event, in ME, the flag can hold from
    t = 0, where Co-Simulation's holds from the end of the first step)."""
    values = np.concatenate(([False], result[flag]))
    return np.flatnonzero(values[1:] != values[:-1])


@pytest.mark.parametrize("drive", LIMIT_DRIVES, ids=lambda d: d.name)
def test_a_limit_flag_switches_at_an_event_and_is_told_once(drive, fmi_version):
    """The drives of test_limits.py (each into a limit and out again), as
    a staircase: in ME a flag is a discrete state, so it changes only
    between the two samples fmpy records at one event time, and within one
    input interval of the step at whose end Co-Simulation's flag changes;
    one logEvents message per limit, with status OK."""
    messages = []
    if fmi_version == 2:
        def logger(env, name, status, category, message):
            messages.append((status, category.decode(), message.decode()))
    else:
        def logger(env, status, category, message):
            messages.append((status, category.decode(), message.decode()))
    inputs = staircase(drive.velocity, drive.t_end, drive.h, drive.start.get("R_load", 30.0))
    flags = [limit.flag for limit in drive.limits]
    me = model_exchange(drive.identifier, fmi_version, inputs, flags, logger=logger)
    cs = co_simulation(drive.identifier, fmi_version, inputs, flags)
    for flag in flags:
        at = switches(me, flag)
        assert len(at) >= 2, f"{flag}: the drive must reach the limit and leave it"
        later = at[at > 0]
        assert np.array_equal(me["time"][later], me["time"][later - 1]), f"{flag} changed between samples of different times"
        in_cs = cs["time"][switches(cs, flag)]
        assert len(in_cs) == len(at) and np.all(np.abs(me["time"][at] - in_cs) <= drive.h * (1 + 1e-9)), \
            (flag, me["time"][at], in_cs)
    events = [m for m in messages if m[1] == "logEvents"]
    for limit in drive.limits:
        told = [text for status, _, text in events if limit.told in text and status == OK]
        assert len(told) == 1, f"{limit.flag}: {len(told)} messages, expected one: {events}"
    assert len(events) == len(drive.limits), events


# --- misuse, FMU state and directional derivatives --------------------------

FMUS = ABSORBERS + ["QuarterCar"]


def assert_refused(messages: list, call, *fragments, raw: bool = False):
    """`call` gives Error (the status it returns, if `raw`; else that of
    its calls through fmpy), logged with a message holding every fragment."""
    before = len(messages)
    status = call() if raw else status_of(call)
    assert status == ERROR, status
    new = messages[before:]
    assert any(s == ERROR and all(f in m for f in fragments) for s, _, m in new), new


@pytest.mark.parametrize("identifier", FMUS)
def test_a_co_simulation_call_is_refused_in_a_model_exchange_instance(identifier, fmi_version):
    me = ME(identifier, fmi=fmi_version)
    if fmi_version == 2:
        call = lambda: me.raw("fmi2DoStep", 0.0, H, 1)  # noqa: E731
    else:
        flags, last = [ctypes.c_int() for _ in range(3)], ctypes.c_double()
        call = lambda: me.raw("fmi3DoStep", 0.0, H, 1, *map(ctypes.byref, flags), ctypes.byref(last))  # noqa: E731
    assert_refused(me.messages, call, f"fmi{fmi_version}DoStep is a Co-Simulation function", "instantiated for Model Exchange",
                   raw=True)


@pytest.mark.parametrize("identifier", FMUS)
def test_a_model_exchange_call_is_refused_in_a_co_simulation_instance(identifier, fmi_version):
    calls = ["fmi2SetContinuousStates", "fmi2GetDerivatives"] if fmi_version == 2 else \
        ["fmi3SetContinuousStates", "fmi3GetContinuousStateDerivatives"]
    for fname in calls:
        sim = Sim(identifier, fmi=fmi_version)
        nx = len(sim.md.derivatives)
        call = lambda: raw_me_call(sim.slave.dll, sim.slave.component, fname, doubles([0.0] * nx), nx)  # noqa: E731
        assert_refused(sim.messages, call, f"{fname} is a Model Exchange function", "instantiated for Co-Simulation", raw=True)
        sim.slave.freeInstance()


def bad_states(nx: int) -> dict:
    """Continuous states a host must not hand over: (values, nx, fragment)."""
    finite = [0.01] * nx
    return {
        "nx_too_large": (finite + [0.0], nx + 1, f"nx = {nx + 1}"),
        "nx_too_small": (finite[:-1], nx - 1, f"nx = {nx - 1}"),
        "nan": ([*finite[:-1], math.nan], nx, "is not a finite number"),
        "inf": ([math.inf, *finite[1:]], nx, "is not a finite number"),
        "minus_inf": ([*finite[:1], -math.inf, *finite[2:]], nx, "is not a finite number"),
    }


@pytest.mark.parametrize("case", list(bad_states(4)))
@pytest.mark.parametrize("identifier", FMUS)
def test_states_that_are_not_the_models_are_refused_and_change_nothing(identifier, case, fmi_version):
    me = ME(identifier, fmi=fmi_version)
    me.set_time(0.01)
    before = np.arange(1, me.nx + 1) * 1e-3  # a state of the host's, other than the start
    me.set_states(before)
    values, nx, fragment = bad_states(me.nx)[case]
    assert_refused(me.messages, lambda: me.set_states(values, nx), "SetContinuousStates", fragment)
    assert np.array_equal(me.states(), before)  # readable in the error state, as they were


def test_a_road_input_with_tyre_damping_is_refused_at_the_end_of_initialisation(fmi_version):
    """The tyre damper's force c_t·dz_road/dt needs the road's rate, which
    an input height does not give: Model Exchange refuses road_input with
    c_t > 0 (and runs it with c_t = 0)."""
    me = ME("QuarterCar", {"road_input": True, "c_t": 150.0}, fmi=fmi_version, initialize=False)
    me.enter_initialization()
    assert_refused(me.messages, me.fmu.exitInitializationMode, "ExitInitializationMode", "road_input = true with c_t = 150",
                   "Model Exchange")
    ok = ME("QuarterCar", {"road_input": True, "c_t": 0.0}, fmi=fmi_version)
    ok.set(z_road=0.01)
    assert ok.derivatives()[3] == pytest.approx(float(ok.get("k_t")[0]) * 0.01 / float(ok.get("m_u")[0]))


@pytest.mark.parametrize("identifier", FMUS)
def test_an_fmu_state_restores_the_equations_bit_for_bit(identifier, fmi_version):
    """Get a state in continuous-time mode, move on (other time, states
    and inputs, an event), restore it: the derivatives and indicators are
    the same bits; so from its serialized bytes, in this instance and in
    another."""
    me = ME(identifier, fmi=fmi_version)
    drive = me.md.modelVariables[0].name  # the first input: v, or the car's F_absorber
    me.set(**{drive: 0.2 if identifier != "QuarterCar" else 300.0})
    me.set_time(0.05)
    me.set_states(me.states() + 0.01 * np.arange(1, me.nx + 1))
    taken = (me.derivatives(), me.indicators(), me.states())
    state = me.get_state()
    data = me.serialize(state)
    me.set(**{drive: -0.3 if identifier != "QuarterCar" else -500.0})
    me.set_time(0.07)
    me.set_states(-me.states())
    me.event()

    def same(instance):
        now = (instance.derivatives(), instance.indicators(), instance.states())
        for a, b in zip(now, taken):
            assert a.tobytes() == b.tobytes(), (a, b)

    me.set_state(state)
    same(me)
    me.set_states(me.states() * 3.0)
    me.set_state(me.deserialize(data))
    same(me)
    other = ME(identifier, fmi=fmi_version)
    other.set_state(other.deserialize(data))
    same(other)


def test_directional_derivatives_are_the_jacobian_of_the_equations(fmi_version):
    """Against closed forms: the rack-pinion's circuit L·dI/dt = ke·G·v −
    (R_i + R_load)·I (one load: R_load_compression = 0), and the quarter
    car's body, m_s·dv_body/dt = −k_s·(z_body − z_wheel) − … with no
    absorber inertia coupling it to the wheel (m_absorber = 0)."""
    rack = ME("RackPinionEHSA", fmi=fmi_version)
    rack.set(v=0.2)
    rack.set_time(0.01)
    rack.set_states([0.001, 0.5, 0.0, 0.0])
    ke, g, r_i, r_load, inductance = rack.get("ke", "G", "R_i", "R_load", "L")
    by_current = rack.directional(["der(I_gen)"], ["I_gen"], [1.0])[0]
    by_velocity = rack.directional(["der(I_gen)"], ["v"], [1.0])[0]
    assert by_current == pytest.approx(-(r_i + r_load) / inductance, rel=1e-8)
    assert by_velocity == pytest.approx(ke * g / inductance, rel=1e-8)
    car = ME("QuarterCar", {"m_absorber": 0.0}, fmi=fmi_version)
    car.set_time(0.01)
    car.set_states([0.01, 0.002, 0.1, -0.1])
    k_s, m_s = car.get("k_s", "m_s")
    assert car.directional(["der(v_body)"], ["z_body"], [1.0])[0] == pytest.approx(-k_s / m_s, rel=1e-8)
