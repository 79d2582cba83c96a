"""Co-simulation master: linear vehicle models driving absorber FMUs.

The master is a fixed-step scheme: at t_k it sends every absorber its
relative velocity v_k (held over the step) and the load R_load, steps the
FMUs to t_k + h, and applies forces held over [t_k, t_k + h] to the
vehicle, whose linear equations are advanced by their exact zero-order-hold
discretisation (no integration error in the vehicle; all error sits in the
coupling). coupling="gauss-seidel" (the default) applies the absorbers'
end-of-step forces F_{k+1}; coupling="jacobi" applies F_k, the outputs at
t_k, as an SSP master that exchanges values once per step does (fmpy's and
libcosim's; the QuarterCar FMU and the SSP packages are that system).

Absorbers are used only through the common interface (inputs v [m/s],
R_load [Ω]; outputs F [N, tension > 0], P_elec [W], …), by identifier.

Rigid-inertia absorbers (rack-pinion, ball-screw) leave their inertia out
of F: it is their calculated parameter m_eq [kg], the mass of the rotor and
gears seen at the piston, which sits between body and wheel. The master
reads it (`Absorber.inertia`, 0 for an absorber without one: the cable's
core sits behind its compliance, the hydraulic's rotor behind the oil's)
and carries it in its own mass matrix, exactly and implicitly; the force
it feeds back holds no inertia, so no one-step-late added mass can make
the loop diverge.

Sign conventions: v = d/dt(body − wheel) > 0 is extension; F > 0 pulls
body and wheel together; vertical coordinates are positive up, measured
from static equilibrium (gravity drops out of the linear model).
"""
from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.linalg import expm

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave, fmi2Real, fmi2ValueReference

ROOT = Path(__file__).resolve().parents[1]
DIST = Path(os.environ.get("EHSA_DIST", ROOT / "dist"))
G = 9.81  # gravity [m/s²]


def registered(dist: Path | str = DIST) -> tuple[str, ...]:
    """The absorber models build-fmu packaged into dist, in the library's
    registry order: the linux64 lines of its manifest (no list is kept here,
    so a new absorber needs no edit of the examples)."""
    manifest = Path(dist) / "build-manifest.txt"
    if not manifest.exists():
        return ()
    ids = []
    for line in manifest.read_text().splitlines():
        fields = line.split(" ")
        if len(fields) >= 4 and fields[1] == "linux64" and "/" not in fields[2]:
            ids.append(fields[2].removesuffix(".fmu"))
    return tuple(m for m in dict.fromkeys(ids) if _is_absorber(Path(dist) / f"{m}.fmu"))


def _is_absorber(path: Path) -> bool:
    """An absorber has the common input R_load; a system (the QuarterCar)
    does not. An archive that is absent counts as an absorber not built."""
    if not path.exists():
        return True
    import zipfile
    with zipfile.ZipFile(path) as z:
        return 'name="R_load"' in z.read("modelDescription.xml").decode()


#: The absorber models the project builds (from dist/, see `registered`).
MODELS = registered()


def available(dist: Path | str = DIST) -> list[str]:
    """Identifiers of the absorber FMUs present in dist, in registry order."""
    return [m for m in registered(dist) if (Path(dist) / f"{m}.fmu").exists()]


def fmu_file(identifier: str, dist: Path | str = DIST) -> Path:
    """Path of an absorber FMU by identifier (or a path to an .fmu)."""
    p = Path(identifier)
    if p.suffix == ".fmu":
        return p
    p = Path(dist) / f"{identifier}.fmu"
    if not p.exists():
        raise FileNotFoundError(f"{p} missing: run `cargo run --release -p build-fmu` first")
    return p


_UNZIPPED: dict[str, tuple[str, object]] = {}


def _unzipped(path: Path):
    key = str(path.resolve())
    if key not in _UNZIPPED:
        _UNZIPPED[key] = (extract(key, tempfile.mkdtemp(prefix="ehsa_ex_")), read_model_description(key))
    return _UNZIPPED[key]


class Instance:
    """One initialised FMU instance (start values set before initialisation,
    Booleans as Booleans) with a lean step call over fixed inputs and
    outputs: raw ctypes calls, ~3 µs per FMU call."""

    def __init__(self, path: Path, start_values: dict | None, inputs, outputs, name: str):
        self.path = path
        unzipdir, md = _unzipped(self.path)
        self.identifier = md.coSimulation.modelIdentifier
        self.variables = {v.name: v for v in md.modelVariables}
        self.start_values = dict(start_values or {})
        unknown = [k for k in self.start_values if k not in self.variables]
        if unknown:
            raise KeyError(f"{self.identifier} has no variable(s) {unknown}")
        self.slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                               modelIdentifier=self.identifier, instanceName=name)
        self.slave.instantiate(loggingOn=False)
        for k, value in self.start_values.items():
            if self.variables[k].type == "Boolean":
                self.slave.setBoolean([self.vr(k)], [bool(value)])
            else:
                self.slave.setReal([self.vr(k)], [float(value)])
        self.slave.setupExperiment(startTime=0.0)
        self.slave.enterInitializationMode()
        self.slave.exitInitializationMode()
        self.outputs = tuple(outputs)
        self._in_vr = (fmi2ValueReference * len(inputs))(*[self.vr(n) for n in inputs])
        self._in = (fmi2Real * len(inputs))()
        self._out_vr = (fmi2ValueReference * len(self.outputs))(*[self.vr(n) for n in self.outputs])
        self._out = (fmi2Real * len(self.outputs))()
        self._set, self._get, self._do = self.slave.fmi2SetReal, self.slave.fmi2GetReal, self.slave.fmi2DoStep
        self._c = self.slave.component
        self._get(self._c, self._out_vr, len(self.outputs), self._out)
        self.t = 0.0

    def vr(self, name: str) -> int:
        return self.variables[name].valueReference

    def start(self, name: str) -> float:
        """Start value of a variable (the FMU default unless overridden)."""
        if name in self.start_values:
            return float(self.start_values[name])
        return float(self.variables[name].start)

    def get(self, *names):
        return self.slave.getReal([self.vr(n) for n in names])

    @property
    def last(self):
        """The outputs after the last step (after initialisation before it)."""
        return self._out

    def _step(self, values, h: float):
        """Hold the inputs at `values` over [t, t+h]; returns the outputs at
        t+h (a ctypes array, in the order of `outputs`)."""
        self._in[:] = values
        self._set(self._c, self._in_vr, len(self._in), self._in)
        self._do(self._c, self.t, h, 1)
        self.t += h
        self._get(self._c, self._out_vr, len(self.outputs), self._out)
        return self._out

    def free(self):
        """Terminate and free. An instance in the error state refuses
        fmi2Terminate: it is freed all the same, and the error that put it
        there is what the caller sees."""
        self.slave.dll.fmi2Terminate(self._c)
        self.slave.freeInstance()


class Absorber(Instance):
    """One initialised absorber FMU instance: inputs v and R_load, outputs
    F, P_elec and `extra_outputs`."""

    def __init__(self, identifier: str, start_values: dict | None = None, dist=DIST,
                 name: str = "absorber", extra_outputs=()):
        super().__init__(fmu_file(identifier, dist), start_values, ("v", "R_load"),
                         ("F", "P_elec") + tuple(extra_outputs), name)

    def step(self, v: float, r_load: float, h: float):
        """Hold v and R_load over [t, t+h]; returns the outputs at t+h
        (a ctypes array: F, P_elec, extra outputs)."""
        return self._step((v, r_load), h)

    def inertia(self) -> float:
        """The absorber's rigid inertia at the piston [kg], which its F
        leaves to the vehicle: its calculated parameter m_eq, or 0."""
        return self.get("m_eq")[0] if "m_eq" in self.variables else 0.0


@dataclass
class Corner:
    """One suspension corner: relative displacement s = c·q (body − wheel,
    extension > 0), tyre deflection w·q − z_r; spring k_s [N/m], passive
    damper c_p [N·s/m] in parallel with the absorber, tyre k_t [N/m] and
    c_t [N·s/m], static wheel load [N]."""
    c: np.ndarray
    w: np.ndarray
    k_s: float
    k_t: float
    c_t: float = 0.0
    c_p: float = 0.0
    static_load: float = 1.0


@dataclass
class Vehicle:
    """Linear vehicle M q̈ + C q̇ + K q = forces; q[0] is body heave [m]."""
    name: str
    mass: np.ndarray
    corners: list[Corner]
    source: str = ""
    wheelbase: float = 0.0
    info: dict = field(default_factory=dict)

    @property
    def n(self) -> int:
        return self.mass.shape[0]

    def matrices(self):
        K = np.zeros((self.n, self.n))
        C = np.zeros((self.n, self.n))
        for cr in self.corners:
            K += cr.k_s * np.outer(cr.c, cr.c) + cr.k_t * np.outer(cr.w, cr.w)
            C += cr.c_p * np.outer(cr.c, cr.c) + cr.c_t * np.outer(cr.w, cr.w)
        return K, C


def at_rest_on(vehicle: Vehicle, z0) -> np.ndarray:
    """The state at rest on roads held at heights z0 (one per corner): the
    static equilibrium K·q = Σ k_t·w·z0 (gravity is in the coordinates'
    origin), velocities 0, as the QuarterCar FMU starts."""
    K, _ = vehicle.matrices()
    W = np.array([cr.w for cr in vehicle.corners])
    kt = np.array([cr.k_t for cr in vehicle.corners])
    return np.concatenate([np.linalg.solve(K, W.T @ (kt * np.asarray(z0, dtype=float))), np.zeros(vehicle.n)])


def discretise(vehicle: Vehicle, h: float, inertia):
    """Exact ZOH discretisation with absorber inertias m_c (one per corner)
    added to the mass matrix. Returns Ad, and input matrices for the
    absorber forces, road displacements and road velocities."""
    n, nc = vehicle.n, len(vehicle.corners)
    Cmat = np.array([cr.c for cr in vehicle.corners])      # nc × n
    W = np.array([cr.w for cr in vehicle.corners])
    kt = np.array([cr.k_t for cr in vehicle.corners])
    ct = np.array([cr.c_t for cr in vehicle.corners])
    M = vehicle.mass + Cmat.T @ np.diag(inertia) @ Cmat
    K, C = vehicle.matrices()
    Minv = np.linalg.inv(M)
    B = np.hstack([-Cmat.T, W.T * kt, W.T * ct])            # n × 3nc
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
    Bc = np.vstack([np.zeros((n, 3 * nc)), Minv @ B])
    aug = np.zeros((2 * n + 3 * nc, 2 * n + 3 * nc))
    aug[:2 * n, :2 * n] = A
    aug[:2 * n, 2 * n:] = Bc
    E = expm(aug * h)
    Ad, Bd = E[:2 * n, :2 * n], E[:2 * n, 2 * n:]
    return Ad, Bd[:, :nc], Bd[:, nc:2 * nc], Bd[:, 2 * nc:]


@dataclass
class Result:
    """Time histories of one run (rows: steps; columns: corners)."""
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    v: np.ndarray
    F: np.ndarray
    P_elec: np.ndarray
    R_load: np.ndarray
    z_r: np.ndarray
    vehicle: Vehicle
    extra: dict
    inertia: np.ndarray
    settle: float
    preload: np.ndarray

    def _after(self):
        return self.t >= self.settle

    def body_acc(self) -> np.ndarray:
        """Body heave acceleration [m/s²], the step-mean (Δq̇/h)."""
        h = self.t[1] - self.t[0]
        return np.diff(self.qd[:, 0], prepend=0.0) / h

    def tyre_load(self) -> np.ndarray:
        """Dynamic tyre force per corner [N] (tension-free linear tyre)."""
        W = np.array([cr.w for cr in self.vehicle.corners])
        kt = np.array([cr.k_t for cr in self.vehicle.corners])
        ct = np.array([cr.c_t for cr in self.vehicle.corners])
        h = self.t[1] - self.t[0]
        zrd = np.diff(self.z_r, axis=0, prepend=self.z_r[:1]) / h
        return kt * (self.q @ W.T - self.z_r) + ct * (self.qd @ W.T - zrd)

    def summary(self) -> dict:
        """Mean harvested power [W] (sum over absorbers), mean absorbed
        power [W], RMS body acceleration [m/s²], RMS tyre-load variation [N]
        and relative to the static wheel load [-] (mean over corners), RMS
        and peak absorber speed [m/s] — all after the settling time; and the
        energies since t = 0 [J], harvested and absorbed (preload work
        excluded): from rest, E_elec ≤ E_mech at any time for a passive
        absorber, while over a short window the means need not obey it (energy
        the absorber stores, in its inductance, gas or compliant core, comes
        back)."""
        sel = self._after()
        static = np.array([cr.static_load for cr in self.vehicle.corners])
        ft = self.tyre_load()[sel]
        rms_ft = np.sqrt(np.mean(ft ** 2, axis=0))
        p_mech = self.F[sel] * self.v[sel]
        h = self.t[1] - self.t[0]
        return {
            "E_elec_J": float(np.sum(self.P_elec) * h),
            "E_mech_J": float(np.sum((self.F - self.preload) * self.v) * h),
            "P_elec_W": float(np.sum(np.mean(self.P_elec[sel], axis=0))),
            "P_mech_W": float(np.sum(np.mean(p_mech, axis=0))),
            "acc_rms_mps2": float(np.sqrt(np.mean(self.body_acc()[sel] ** 2))),
            "tyre_rms_N": float(np.mean(rms_ft)),
            "tyre_rel": float(np.mean(rms_ft / static)),
            "v_rms_mps": float(np.sqrt(np.mean(self.v[sel] ** 2))),
            "v_peak_mps": float(np.max(np.abs(self.v[sel]))),
        }


def simulate(vehicle: Vehicle, absorbers: list[Absorber], z_r: np.ndarray, h: float,
             r_load=None, settle: float = 1.0, coupling: str = "gauss-seidel") -> Result:
    """Run the master loop over the road inputs z_r (corners × samples at
    step h; sample k is the road at t = k·h). r_load: None (each FMU's
    R_load start value), a number, a sequence per corner, or a callable
    r_load(t, qd, v) -> number or sequence (a load command from the body
    state: qd the vehicle velocities at t, v the absorber velocities).
    coupling: see the module doc."""
    if coupling not in ("gauss-seidel", "jacobi"):
        raise ValueError(f"unknown coupling {coupling!r} (gauss-seidel, jacobi)")
    nc, n = len(vehicle.corners), vehicle.n
    if len(absorbers) != nc:
        raise ValueError(f"{vehicle.name} has {nc} corners, got {len(absorbers)} absorbers")
    z_r = np.atleast_2d(z_r)
    steps = z_r.shape[1] - 1
    loads = _load_fn(r_load, absorbers)
    m_c = np.array([a.inertia() for a in absorbers])
    Ad, Bf, Bz, Bzd = discretise(vehicle, h, m_c)
    Cv = np.array([cr.c for cr in vehicle.corners])
    # Road: ZOH of the mid-step displacement and the mean velocity per step.
    road = (Bz @ (0.5 * (z_r[:, 1:] + z_r[:, :-1])) + Bzd @ (np.diff(z_r, axis=1) / h)).T
    X = at_rest_on(vehicle, z_r[:, 0])
    n_extra = [len(a.outputs) - 2 for a in absorbers]
    out_X = np.empty((steps, 2 * n))
    out_v, out_F, out_P, out_R = (np.empty((steps, nc)) for _ in range(4))
    out_extra = [np.empty((steps, k)) for k in n_extra]
    F_rest = np.empty(nc)
    # A force at rest (gas preload of the hydraulic and pneumatic absorbers)
    # is carried by the static equilibrium the vehicle coordinates start from.
    preload = np.array([a.get("F")[0] for a in absorbers])
    for k in range(steps):
        qd = X[n:]
        v = Cv @ qd
        R = loads(k * h, qd, v)
        for i, ab in enumerate(absorbers):
            o = ab.step(v[i], R[i], h)
            out_F[k, i] = o[0]
            out_P[k, i] = o[1]
            if n_extra[i]:
                out_extra[i][k] = o[2:]
        if coupling == "gauss-seidel":
            F_rest[:] = out_F[k] - preload
        elif k == 0:
            F_rest[:] = 0.0  # at rest: the absorbers' force is their preload
        else:
            F_rest[:] = out_F[k - 1] - preload  # F_k, the outputs at t_k
        X = Ad @ X + Bf @ F_rest + road[k]
        out_X[k] = X
        out_v[k] = v
        out_R[k] = R
    if not (np.isfinite(out_X).all() and np.isfinite(out_F).all()):
        raise FloatingPointError("co-simulation diverged (non-finite state)")
    t = h * np.arange(1, steps + 1)
    extra = {f"{a.identifier}[{i}].{name}": out_extra[i][:, j]
             for i, a in enumerate(absorbers) for j, name in enumerate(a.outputs[2:])}
    return Result(t, out_X[:, :n], out_X[:, n:], out_v, out_F, out_P, out_R, z_r[:, 1:].T,
                  vehicle, extra, m_c, settle, preload)


class Car(Instance):
    """One initialised QuarterCar FMU (dist/QuarterCar.fmu): the quarter car
    the SSP packages connect an absorber to; input F_absorber."""

    OUTPUTS = ("v_piston", "z_body", "z_wheel", "v_body", "v_wheel", "z_r")

    def __init__(self, start_values: dict, dist=DIST, name: str = "car"):
        path = Path(dist) / "QuarterCar.fmu"
        if not path.exists():
            raise FileNotFoundError(f"{path} missing: run `cargo run --release -p build-fmu` first")
        super().__init__(path, start_values, ("F_absorber",), self.OUTPUTS, name)

    def step(self, f_absorber: float, h: float):
        """Hold F_absorber over [t, t+h]; returns the outputs at t+h (OUTPUTS)."""
        return self._step((f_absorber,), h)


def simulate_car(vehicle: Vehicle, absorber: Absorber, road: dict, steps: int, h: float,
                 r_load=None, settle: float = 1.0) -> Result:
    """A quarter car (vehicles.quarter_car) run as the QuarterCar FMU with the
    absorber FMU, exchanging values once per step (Jacobi) exactly as the SSP
    masters do, so that dist/ssp/<absorber>QuarterCar.ssp gives the same
    numbers in any SSP tool. road: QuarterCar parameters G_q [m³], waviness,
    speed [m/s], road_seed. The absorber's inertia and rest force are taken
    as in `simulate` and handed to the car (m_absorber, F_static)."""
    loads = _load_fn(r_load, [absorber])
    m_c = absorber.inertia()
    preload = absorber.get("F")[0]
    info = vehicle.info
    car = Car({**{k: info[k] for k in ("m_s", "m_u", "k_s", "k_t", "c_t", "c_p")}, **road,
               "m_absorber": m_c, "F_static": preload})
    out = {name: np.empty(steps) for name in ("v", "F", "P", "R", *Car.OUTPUTS)}
    f = preload  # the absorber's output at t = 0 (the car takes it at rest)
    try:
        for k in range(steps):
            v, qd = car.last[0], np.array([car.last[3], car.last[4]])
            r = loads(k * h, qd, np.array([v]))[0]
            o = absorber.step(v, r, h)
            y = car.step(f, h)
            f = o[0]
            out["v"][k], out["F"][k], out["P"][k], out["R"][k] = v, o[0], o[1], r
            for name, x in zip(Car.OUTPUTS, y):
                out[name][k] = x
    finally:
        car.free()
    t = h * np.arange(1, steps + 1)
    col = lambda *names: np.column_stack([out[n] for n in names])  # noqa: E731
    return Result(t, col("z_body", "z_wheel"), col("v_body", "v_wheel"), col("v"), col("F"), col("P"), col("R"),
                  col("z_r"), vehicle, {}, np.array([m_c]), settle, np.array([preload]))


def _load_fn(r_load, absorbers):
    nc = len(absorbers)
    if callable(r_load):
        return lambda t, qd, v: np.broadcast_to(np.asarray(r_load(t, qd, v), float), (nc,))
    if r_load is None:
        fixed = np.array([a.start("R_load") for a in absorbers])
    else:
        fixed = np.broadcast_to(np.asarray(r_load, float), (nc,)).copy()
    return lambda t, qd, v: fixed
