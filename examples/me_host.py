"""A strongly coupled Model Exchange host: the QuarterCar and one absorber
integrated as one system, with one state vector and one stiff solver.

    python examples/me_host.py [--absorber RackPinionEHSA] [--duration 10]
        [--rtol 1e-8] [--output-interval 1e-3] [--road C]

Co-simulation exchanges the car's v_piston and the absorber's F once per
communication step, so the coupling lags by a step. Here the connections
are algebraic equations solved inside every right-hand side: the car's
v_piston depends on its states alone and the absorber's F on v and its own
states, so car outputs -> absorber v -> absorber F -> car F_absorber ->
both derivatives, at every time the solver asks. What remains is the
solver's error, set by `rtol`.

The host's loop (FMI 2.0 Model Exchange, through fmpy's FMU2Model):
scipy's BDF (or Radau) steps the stacked states; after each accepted step
the outputs due in it are read from the step's dense output, the event
indicators of both FMUs are compared with those at the step's start, and
a change of sign is located on the dense output by bisection; there the
event iteration runs (EnterEventMode, NewDiscreteStates until no FMU needs
another, EnterContinuousTimeMode, states read back) and the solver
restarts. CompletedIntegratorStep follows every accepted step. The car
carries the absorber's rigid inertia (its m_eq, which its F leaves out)
in its mass matrix, and its F at rest (the hydraulic's gas preload) in
its static equilibrium.

    from me_host import simulate
    res = simulate("RackPinionEHSA", duration=10.0, rtol=1e-8, output_interval=1e-3, road_class="C")
    print(res["E_elec"][-1] / res["time"][-1], "W harvested")
"""
from __future__ import annotations

import argparse
import ctypes
import sys
import tempfile
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model, fmi2Real, fmi2ValueReference
from scipy.integrate import BDF, Radau

sys.path.insert(0, str(Path(__file__).resolve().parent))

import cosim  # noqa: E402
import road  # noqa: E402
from quarter_car import ROAD_START  # noqa: E402
CAR_OUTPUTS = ("v_piston", "travel", "a_body", "F_tyre", "z_r")
ABSORBER_OUTPUTS = ("F", "P_elec", "E_elec")
SOLVERS = {"BDF": BDF, "Radau": Radau}


def _doubles(n: int):
    return (fmi2Real * n)()


class Model:
    """One FMI 2.0 Model Exchange instance, initialised and in
    continuous-time mode, with raw calls on fixed arrays."""

    def __init__(self, path: Path, start_values: dict, name: str, before_exit=None):
        unzipdir = extract(str(path), tempfile.mkdtemp(prefix="ehsa_me_"))
        md = read_model_description(str(path))
        self.variables = {v.name: v for v in md.modelVariables}
        self.fmu = FMU2Model(guid=md.guid, unzipDirectory=unzipdir,
                             modelIdentifier=md.modelExchange.modelIdentifier, instanceName=name)
        self.nx, self.nz = len(md.derivatives), md.numberOfEventIndicators
        self.state_vrs = [d.variable.derivative.valueReference for d in md.derivatives]
        self.derivative_vrs = [d.variable.valueReference for d in md.derivatives]
        self._x, self._dx, self._z = _doubles(self.nx), _doubles(self.nx), _doubles(self.nz)
        self.fmu.instantiate()
        self.set(**start_values)
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        if before_exit is not None:
            before_exit(self)
        self.fmu.exitInitializationMode()  # into event mode
        self.c = self.fmu.component

    def vr(self, name: str) -> int:
        return self.variables[name].valueReference

    def set(self, **values):
        for name, value in values.items():
            if self.variables[name].type == "Boolean":
                self.fmu.setBoolean([self.vr(name)], [bool(value)])
            else:
                self.fmu.setReal([self.vr(name)], [float(value)])

    def get(self, *names):
        return self.fmu.getReal([self.vr(n) for n in names])

    def reals(self, names):
        """A fast reader of the Reals `names` (returns a ctypes array)."""
        vr = (fmi2ValueReference * len(names))(*[self.vr(n) for n in names])
        out = _doubles(len(names))
        get, c, n = self.fmu.fmi2GetReal, self.c, len(names)
        return lambda: (get(c, vr, n, out), out)[1]

    def writer(self, name: str):
        """A fast writer of the Real `name`."""
        vr, value, set_real, c = (fmi2ValueReference * 1)(self.vr(name)), _doubles(1), self.fmu.fmi2SetReal, self.c

        def write(x):
            value[0] = x
            set_real(c, vr, 1, value)
        return write

    def jacobian(self, unknowns, knowns):
        """A reader of the matrix d(unknowns)/d(knowns) (value references)
        at the present time, states and inputs: one directional
        derivative per known."""
        u = (fmi2ValueReference * len(unknowns))(*unknowns)
        ks = [(fmi2ValueReference * 1)(k) for k in knowns]
        seed, column = _doubles(1), _doubles(len(unknowns))
        seed[0] = 1.0
        call, c, n = self.fmu.fmi2GetDirectionalDerivative, self.c, len(unknowns)

        def read():
            out = np.empty((n, len(ks)))
            for j, k in enumerate(ks):
                call(c, u, n, k, 1, seed, column)
                out[:, j] = column
            return out
        return read

    def put(self, t: float, x: np.ndarray):
        self.fmu.fmi2SetTime(self.c, t)
        if self.nx:
            self._x[:] = x
            self.fmu.fmi2SetContinuousStates(self.c, self._x, self.nx)

    def derivatives(self):
        self.fmu.fmi2GetDerivatives(self.c, self._dx, self.nx)
        return self._dx

    def indicators(self):
        if self.nz:
            self.fmu.fmi2GetEventIndicators(self.c, self._z, self.nz)
        return self._z

    def states(self) -> np.ndarray:
        self.fmu.fmi2GetContinuousStates(self.c, self._x, self.nx)
        return np.array(self._x)

    def nominals(self) -> np.ndarray:
        self.fmu.fmi2GetNominalsOfContinuousStates(self.c, self._x, self.nx)
        return np.array(self._x)

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


class Pair:
    """The car and the absorber as one ODE in y = (car states, absorber
    states), their connections solved at every evaluation."""

    def __init__(self, car: Model, absorber: Model):
        self.car, self.absorber = car, absorber
        self.n = car.nx
        self._v_piston = car.reals(("v_piston",))
        self._f = absorber.reals(("F",))
        self._set_v, self._set_f = absorber.writer("v"), car.writer("F_absorber")
        self._car_jacobian = car.jacobian(car.derivative_vrs + [car.vr("v_piston")], car.state_vrs + [car.vr("F_absorber")])
        self._absorber_jacobian = absorber.jacobian(absorber.derivative_vrs + [absorber.vr("F")],
                                                    absorber.state_vrs + [absorber.vr("v")])

    def evaluate(self, t: float, y: np.ndarray):
        """Both FMUs at (t, y), the connections solved in their order."""
        self.car.put(t, y[:self.n])
        self.absorber.put(t, y[self.n:])
        self.connect()

    def connect(self):
        self._set_v(self._v_piston()[0])
        self._set_f(self._f()[0])

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        self.evaluate(t, y)
        return np.concatenate((self.car.derivatives(), self.absorber.derivatives()))

    def jacobian(self, t: float, y: np.ndarray) -> np.ndarray:
        """d(rhs)/dy by the chain rule through the connections, from each
        FMU's directional derivatives: the car's derivatives and v_piston
        by its states and F_absorber, the absorber's derivatives and F by
        its states and v."""
        self.evaluate(t, y)
        car, ab, n = self._car_jacobian(), self._absorber_jacobian(), self.n
        dc_x, dc_f, v_x = car[:n, :n], car[:n, n:], car[n:, :n]  # v_piston depends on the states alone
        da_x, da_v, f_x, f_v = ab[:-1, :-1], ab[:-1, -1:], ab[-1:, :-1], ab[-1, -1]
        return np.block([[dc_x + f_v * dc_f @ v_x, dc_f @ f_x], [da_v @ v_x, da_x]])

    def indicators(self, t: float, y: np.ndarray) -> np.ndarray:
        self.evaluate(t, y)
        return np.concatenate((self.car.indicators(), self.absorber.indicators()))

    def states(self) -> np.ndarray:
        return np.concatenate((self.car.states(), self.absorber.states()))

    def nominals(self) -> np.ndarray:
        return np.concatenate((self.car.nominals(), self.absorber.nominals()))

    def event_iteration(self):
        """Discrete states to their fixed point, the connections solved
        between updates; returns (terminate, next event time or inf)."""
        models = (self.car, self.absorber)
        for m in models:
            m.fmu.enterEventMode()
        terminate, next_time = False, np.inf
        while True:
            self.connect()
            needed = False
            for m in models:
                more, stop, _, _, timed, when = m.fmu.newDiscreteStates()
                needed, terminate = needed or more, terminate or stop
                if timed:
                    next_time = min(next_time, when)
            if not needed or terminate:
                break
        for m in models:
            m.fmu.enterContinuousTimeMode()
        return terminate, next_time

    def free(self):
        self.car.free()
        self.absorber.free()

    def completed_step(self) -> bool:
        """CompletedIntegratorStep on both; True if one asks for an event."""
        asks = False
        for m in (self.car, self.absorber):
            enter, _ = m.fmu.completedIntegratorStep()
            asks = asks or enter
        return asks


def _domain(z: np.ndarray) -> np.ndarray:
    """FMI's two domains of an event indicator: z > 0 and z <= 0."""
    return z > 0.0


def _locate(pair: Pair, sol, t0: float, t1: float, before: np.ndarray) -> float:
    """The first time in (t0, t1] at which an indicator has left its domain
    `before`, to a few ulps of t, by bisection on the dense output."""
    a, b = t0, t1
    while b - a > 4e-16 * max(1.0, abs(b)):
        m = 0.5 * (a + b)
        if m <= a or m >= b:
            break
        if np.array_equal(_domain(pair.indicators(m, sol(m))), before):
            a = m
        else:
            b = m
    return b


def car_parameters(absorber: Model, road_class: str, speed: float) -> dict:
    """The car's parameters for this absorber: its rigid inertia (m_eq,
    0 for a compliant absorber) and its force at rest."""
    m_eq = absorber.get("m_eq")[0] if "m_eq" in absorber.variables else 0.0
    return {"m_absorber": m_eq, "F_static": absorber.get("F")[0], "G_q": road.roughness(road_class),
            "speed": speed, "road_input": False, "c_p": 0.0}


def simulate(absorber: str, duration: float = 10.0, rtol: float = 1e-8, output_interval: float = 1e-3,
             road_class: str = "C", speed: float = 60.0 / 3.6, absorber_values: dict | None = None,
             car_values: dict | None = None, method: str = "BDF", dist=cosim.DIST) -> dict:
    """The coupled pair over `duration` [s]; returns arrays of the outputs
    (CAR_OUTPUTS, ABSORBER_OUTPUTS) at every multiple of `output_interval`,
    'time', and the counts 'steps', 'events', 'rhs', 'jacobians'."""
    pair = coupled(absorber, road_class, speed, absorber_values, car_values, dist)
    try:
        return _integrate(pair, duration, rtol, output_interval, SOLVERS[method])
    finally:
        pair.free()


def coupled(absorber: str, road_class: str = "C", speed: float = 60.0 / 3.6, absorber_values: dict | None = None,
            car_values: dict | None = None, dist=cosim.DIST) -> Pair:
    """The QuarterCar and `absorber`, initialised and connected, for any host's solver."""
    values = {**ROAD_START.get(absorber, {}), **(absorber_values or {})}
    ab = Model(cosim.fmu_file(absorber, dist), values, "absorber", before_exit=lambda m: m.set(v=0.0))
    car_start = {**car_parameters(ab, road_class, speed), **(car_values or {})}
    return Pair(Model(cosim.fmu_file("QuarterCar", dist), car_start, "car"), ab)


def _integrate(pair: Pair, duration: float, rtol: float, output_interval: float, solver) -> dict:
    n_out = int(round(duration / output_interval)) + 1
    times = np.minimum(np.arange(n_out) * output_interval, duration)  # the last one at the end
    read = (pair.car.reals(CAR_OUTPUTS), pair.absorber.reals(ABSORBER_OUTPUTS))
    rows = np.empty((n_out, len(CAR_OUTPUTS) + len(ABSORBER_OUTPUTS)))
    counts = {"steps": 0, "events": 0, "rhs": 0, "jacobians": 0}

    def rhs(t, y):
        counts["rhs"] += 1
        return pair.rhs(t, y)

    def jacobian(t, y):
        counts["jacobians"] += 1
        return pair.jacobian(t, y)

    def sample(k, t, y):
        pair.evaluate(t, y)
        rows[k] = [*read[0](), *read[1]()]

    t, k = 0.0, 0
    terminate, next_time = pair.event_iteration()
    while t < duration and not terminate:
        y = pair.states()
        atol = rtol * pair.nominals()
        stop = min(duration, next_time)
        ode = solver(rhs, t, y, stop, rtol=rtol, atol=atol, jac=jacobian)
        z_before = _domain(pair.indicators(t, y))
        event = False
        while ode.status == "running" and not event:
            t0 = ode.t
            ode.step()
            if ode.status == "failed":
                raise RuntimeError(f"the solver failed at t = {ode.t} s: {ode.message}")
            counts["steps"] += 1
            sol, t1 = ode.dense_output(), ode.t
            if not np.array_equal(_domain(pair.indicators(t1, ode.y)), z_before):
                t1, event = _locate(pair, sol, t0, t1, z_before), True
            while k < n_out and times[k] <= t1:
                sample(k, times[k], sol(times[k]))
                k += 1
            pair.evaluate(t1, sol(t1))
            event = pair.completed_step() or event or t1 >= next_time
            t = t1
        if event:
            counts["events"] += 1
            terminate, next_time = pair.event_iteration()
    if k == 0 or k < n_out and not terminate:
        raise RuntimeError(f"only {k} of {n_out} outputs recorded")
    res = {"time": times[:k], **{name: rows[:k, i] for i, name in enumerate(CAR_OUTPUTS + ABSORBER_OUTPUTS)}}
    return {**res, **counts}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--absorber", default="RackPinionEHSA")
    p.add_argument("--duration", type=float, default=10.0)
    p.add_argument("--rtol", type=float, default=1e-8)
    p.add_argument("--output-interval", type=float, default=1e-3)
    p.add_argument("--road", default="C", help="ISO 8608 class A-H")
    p.add_argument("--method", default="BDF", choices=sorted(SOLVERS))
    a = p.parse_args(argv)
    res = simulate(a.absorber, a.duration, a.rtol, a.output_interval, a.road, method=a.method)
    t = res["time"][-1]
    print(f"{a.absorber} on a class {a.road} road, {t:g} s: E_elec = {res['E_elec'][-1]:.6f} J "
          f"(mean {res['E_elec'][-1] / t:.3f} W), RMS a_body = {np.sqrt(np.mean(res['a_body'] ** 2)):.3f} m/s2; "
          f"{res['steps']} steps, {res['events']} events, {res['rhs']} right-hand sides")


if __name__ == "__main__":
    main()
