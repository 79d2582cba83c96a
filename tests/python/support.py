"""Drive a built FMU through fmpy, as a user would.

`Sim` wraps fmpy's FMU2Slave (or FMU3Slave, for the FMI 3.0 archive of the
same model) with a logger that records every message, so tests can assert
both results and what the FMU told the user. The FMI 3.0 slave answers to
the FMI 2.0 names the tests use (`setReal`, `getFMUstate`, ...), so a test
runs through either standard: `Sim(..., fmi=3)`, or the `fmi_version`
fixture (conftest.py), which sets `Sim.fmi` for one test.
"""
from __future__ import annotations

import ctypes
import functools
import os
import re
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2CoSimulation, fmi2True
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE
from fmpy.fmi3 import FMU3Slave

ROOT = Path(__file__).resolve().parents[2]
DIST = Path(os.environ.get("EHSA_DIST", ROOT / "dist"))


def fmu_path(identifier: str, fmi: int = 2) -> Path:
    path = DIST / f"{identifier}.fmu" if fmi == 2 else DIST / "fmi3" / f"{identifier}.fmu"
    if not path.exists():
        raise FileNotFoundError(f"{path} missing: run the README's build command first")
    return path


# The tests' input values are written for an absorber's v [m/s] and R_load
# [Ohm]; an input in another unit takes them times this: the reference drive
# of 0.13 m/s is a force of 2.5 kN, a load of 30 Ohm a road 30 mm high.
UNIT_SCALE = {"m/s": 1.0, "Ohm": 1.0, "N": 2e4, "m": 1e-3}


@dataclass
class Interface:
    """What the tests of FMI behaviour every FMU has drive and read, taken
    from its model description: an absorber's v, R_load -> F, P_elec, ...
    and the quarter car's F_absorber, z_road -> v_piston, travel, ... alike."""

    drive: str  # the first Real input, moved every step (v, F_absorber)
    second: str  # the second Real input (R_load, z_road)
    second_min: float  # its declared minimum (0 Ohm, -10 m)
    outputs: tuple[str, ...]  # the Real outputs in value-reference order (F, P_elec, ...; v_piston, travel, ...)
    fixed: str  # the first fixed Real parameter
    tunable: str | None  # the first tunable Real parameter (R_load_compression), if there is one
    second_on: dict  # start values under which `second` acts ({}; {"road_input": True})
    interpolates: bool  # canInterpolateInputs (an FMI 2.0 attribute: False from an FMI 3.0 description)
    output_derivatives: int  # maxOutputDerivativeOrder
    absorber: bool  # the absorbers' interface (inputs v, R_load; outputs F, P_elec)
    drive_scale: float  # UNIT_SCALE of `drive`
    second_scale: float  # UNIT_SCALE of `second`

    @staticmethod
    def of(md) -> "Interface":
        """From an fmpy model description of either standard. An input that
        is used only while a Boolean parameter is true says so in its
        description ("used when road_input = true")."""
        real = [v for v in md.modelVariables if v.type in ("Real", "Float64")]
        drive, second = [v for v in real if v.causality == "input"][:2]
        parameters = [v for v in real if v.causality == "parameter"]
        switch = re.search(r"used when (\w+) = true", second.description or "")
        outputs = tuple(v.name for v in real if v.causality == "output")
        cs = md.coSimulation
        return Interface(
            drive=drive.name, second=second.name, second_min=float(second.min), outputs=outputs,
            fixed=next(v.name for v in parameters if v.variability == "fixed"),
            tunable=next((v.name for v in parameters if v.variability == "tunable"), None),
            second_on={switch[1]: True} if switch else {},
            interpolates=bool(cs.canInterpolateInputs), output_derivatives=int(cs.maxOutputDerivativeOrder or 0),
            absorber=(drive.name, second.name) == ("v", "R_load") and outputs[:2] == ("F", "P_elec"),
            drive_scale=UNIT_SCALE[drive.unit], second_scale=UNIT_SCALE[second.unit])


def interface(identifier: str | Path, fmi: int = 2) -> Interface:
    """The `Interface` of a built FMU (see `unpacked`)."""
    return Interface.of(unpacked(identifier, fmi)[1])


class StatusRecording:
    """Hands the status of each FMI call to `status_of` (fmpy raises
    FMICallException above a warning and returns nothing from its own
    methods, so a warning would look like OK)."""

    recording: list[list[int]] = []

    def _call(self, fname, *args):
        try:
            res = super()._call(fname, *args)
        except FMICallException as e:
            for statuses in StatusRecording.recording:
                statuses.append(e.status)
            raise
        if self._functions[fname].restype == ctypes.c_int:
            for statuses in StatusRecording.recording:
                statuses.append(res)
        return res


class FMU2StatusSlave(StatusRecording, FMU2Slave):
    """fmpy's FMU2Slave with statuses recorded. The name must start with
    "FMU2": fmpy picks the fmi2 functions by it."""


class FMU3StatusSlave(StatusRecording, FMU3Slave):
    """fmpy's FMU3Slave with statuses recorded, answering to the FMI 2.0
    names the tests use. FMI 3.0 has no fmi3SetupExperiment: its arguments
    are kept for fmi3EnterInitializationMode."""

    _experiment = (None, 0.0, None)

    def setupExperiment(self, tolerance=None, startTime=0.0, stopTime=None):
        self._experiment = (tolerance, startTime, stopTime)

    def enterInitializationMode(self, *args, **kwargs):
        super().enterInitializationMode(*(args or self._experiment), **kwargs)

    def setReal(self, vr, values):
        self.setFloat64(vr, values)

    def getReal(self, vr):
        return self.getFloat64(vr)

    def getInteger(self, vr):
        return self.getInt32(vr)

    def getRealOutputDerivatives(self, vr, order):
        return self.getOutputDerivatives(vr, order)

    def getFMUstate(self):
        return self.getFMUState()

    def setFMUstate(self, state):
        self.setFMUState(state)

    def freeFMUstate(self, state):
        self.freeFMUState(state)

    def serializeFMUstate(self, state):
        return self.serializeFMUState(state)

    def deSerializeFMUstate(self, data):
        return self.deserializeFMUState(data)


class Sim:
    """One FMU instance, started and initialised, with recorded log messages.
    `identifier`: a model identifier (its FMU in DIST) or the path of an FMU."""

    _extracted: dict[str, tuple[str, object]] = {}
    # The standard a Sim uses unless told: 2, or 3 inside a test that asks
    # for the `fmi_version` fixture.
    fmi = 2

    def __init__(self, identifier: str | Path, start_values: dict | None = None, start_time: float = 0.0,
                 instance_name: str = "test", logging_on: bool = True, initialize: bool = True,
                 environment: int | None = None, fmi: int | None = None):
        self.fmi = Sim.fmi if fmi is None else fmi
        self.unzipdir, self.md = unpacked(identifier, self.fmi)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.var = {v.name: v for v in self.md.modelVariables}
        self.io = Interface.of(self.md)
        self.recorder = Recorder(environment)
        self.messages = self.recorder.messages
        slave = FMU2StatusSlave if self.fmi == 2 else FMU3StatusSlave
        self.slave = slave(guid=self.md.guid, unzipDirectory=self.unzipdir,
                           modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=instance_name)
        if self.fmi == 2:
            self.slave.instantiate(loggingOn=logging_on, callbacks=self.recorder.callbacks)
        else:
            self.slave.instantiate(loggingOn=logging_on, logMessage=self.recorder.log3)
        self.time = start_time
        if initialize:
            self.set(**(start_values or {}))
            self.slave.setupExperiment(startTime=start_time)
            self.slave.enterInitializationMode()
            self.slave.exitInitializationMode()

    def set(self, **values):
        for name, value in values.items():
            if self.var[name].type == "Boolean":
                self.slave.setBoolean([self.vr[name]], [bool(value)])
            else:
                self.slave.setReal([self.vr[name]], [float(value)])

    def get_bool(self, *names):
        return [bool(b) for b in self.slave.getBoolean([self.vr[n] for n in names])]

    def get(self, *names):
        return self.slave.getReal([self.vr[n] for n in names])

    def step(self, h: float, **inputs):
        self.set(**inputs)
        status = self.slave.doStep(self.time, h)
        self.time += h
        return status

    def run(self, velocity, t_end: float, h: float, outputs=("F", "P_elec", "x"), **fixed_inputs):
        """Step with v = velocity(t) set at the start of each step; returns
        the end-of-step times and a dict of output arrays."""
        self.set(**fixed_inputs)
        n = int(round(t_end / h))
        t = np.empty(n)
        out = {name: np.empty(n) for name in outputs}
        refs = [self.vr[name] for name in outputs]
        v_ref = self.vr["v"]
        for k in range(n):
            self.slave.setReal([v_ref], [float(velocity(self.time))])
            self.slave.doStep(self.time, h)
            self.time = (k + 1) * h
            t[k] = self.time
            for name, value in zip(outputs, self.slave.getReal(refs)):
                out[name][k] = value
        return t, out

    def free(self):
        self.slave.terminate()
        self.slave.freeInstance()


def cached(fn):
    """`functools.cache` for a helper that makes `Sim`s: keyed also on the
    standard in use (`Sim.fmi`), so a test run through FMI 3.0 never reads
    a result its FMI 2.0 run cached."""
    @functools.lru_cache(maxsize=None)
    def by_standard(fmi, *args, **kwargs):
        return fn(*args, **kwargs)

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        return by_standard(Sim.fmi, *args, **kwargs)
    return wrapper


def sinusoid(amplitude: float, freq: float):
    """x = A sin(ωt) from mid stroke: returns (v(t), x(t), a(t))."""
    w = 2 * np.pi * freq
    return (lambda t: amplitude * w * np.cos(w * t),
            lambda t: amplitude * np.sin(w * t),
            lambda t: -amplitude * w * w * np.sin(w * t))


def fit_cycle(t, force, amplitude, freq, cycles_to_skip=2):
    """Least squares F = c·v + K·x (+ offset) over whole cycles after a
    settling time: at one frequency m and k cannot be separated (ẍ = −ω²x),
    so K = k − ω²m. Kinematics are evaluated at the output times."""
    v, x, _ = sinusoid(amplitude, freq)
    period = 1.0 / freq
    n_cycles = int((t[-1] - cycles_to_skip * period) / period)
    sel = (t > t[-1] - n_cycles * period)
    A = np.column_stack([v(t[sel]), x(t[sel]), np.ones(sel.sum())])
    (c, K, f0), *_ = np.linalg.lstsq(A, force[sel], rcond=None)
    return c, K, f0


# --- Raw calls and misuse helpers (status codes without fmpy's exceptions) ---

FMI2_STATUS = ("fmi2OK", "fmi2Warning", "fmi2Discard", "fmi2Error", "fmi2Fatal", "fmi2Pending")


def unpacked(identifier: str | Path, fmi: int = 2):
    """(unzip directory, model description) of a built FMU, by model
    identifier (its FMU of standard `fmi` in DIST) or path, extracted once."""
    path = identifier if isinstance(identifier, Path) else fmu_path(identifier, fmi)
    key = str(path)
    if key not in Sim._extracted:
        Sim._extracted[key] = (extract(key, tempfile.mkdtemp(prefix="ehsa_")), read_model_description(key))
    return Sim._extracted[key]


class Recorder:
    """Logger callbacks that record (status, category, message) in
    `messages`, and the componentEnvironment and instance name of each call."""

    def __init__(self, environment: int | None = None, with_logger: bool = True):
        self.messages: list[tuple[int, str, str]] = []
        self.raw_messages: list[bytes] = []
        self.environments: list[int | None] = []
        self.names: list[str] = []

        def logger(env, name, status, category, message):
            self.environments.append(env)
            self.names.append(name.decode())
            self.raw_messages.append(message)
            self.messages.append((status, category.decode(), message.decode()))

        cb = fmi2CallbackFunctions()
        if with_logger:
            cb.logger = fmi2CallbackLoggerTYPE(logger)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(lambda n, s: None)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(lambda p: None)
        cb.componentEnvironment = environment
        self.callbacks = cb

    def log3(self, env, status, category, message):
        """The FMI 3.0 logMessage callback (no instance name, no printf format)."""
        self.environments.append(env)
        self.raw_messages.append(message)
        self.messages.append((status, category.decode(), message.decode()))


class Library:
    """An FMU's shared library, loaded through fmpy but not instantiated,
    for raw fmi2Instantiate calls that FMU2Slave cannot make (NULL callback
    struct, model-exchange type, NULL or odd strings)."""

    def __init__(self, identifier: str):
        self.unzipdir, self.md = unpacked(identifier)
        self.slave = FMU2StatusSlave(guid=self.md.guid, unzipDirectory=self.unzipdir,
                                     modelIdentifier=self.md.coSimulation.modelIdentifier)
        self.dll = self.slave.dll

    def instantiate(self, recorder: Recorder | None, guid: bytes | None = b"", fmu_type: int = fmi2CoSimulation,
                    name: bytes | None = b"raw", logging_on: int = fmi2True):
        """Raw fmi2Instantiate: the component pointer (int) or None."""
        guid = self.md.guid.encode() if guid == b"" else guid
        resources = Path(self.unzipdir, "resources").as_uri().encode()
        callbacks = ctypes.byref(recorder.callbacks) if recorder is not None else None
        return self.dll.fmi2Instantiate(name, fmu_type, guid, resources, callbacks, 0, logging_on)

    def call(self, fname: str, *args) -> int:
        """Raw status of an FMI function (fmpy's argtypes, no exception)."""
        return getattr(self.dll, fname)(*args)

    def close(self):
        self.slave.freeLibrary()


def raw(sim: "Sim", fname: str, *args) -> int:
    """Raw status of an instance call, without fmpy raising on errors."""
    return getattr(sim.slave.dll, fname)(sim.slave.component, *args)


def status_of(call) -> int:
    """The worst status of the FMI calls `call` makes through an
    `FMU2StatusSlave` (`Sim.slave`, `Library.slave`): the code fmpy raised
    on, else the largest returned, so fmi2Warning is told from fmi2OK. fmpy
    itself raises only above fmi2Warning and drops the status of a call that
    returns."""
    statuses: list[int] = []
    StatusRecording.recording.append(statuses)
    try:
        call()
    except FMICallException as e:
        return e.status
    finally:
        StatusRecording.recording.pop()  # nested calls: last in, first out
    assert statuses, "status_of: the call made no FMI call through a status-recording slave"
    return max(statuses)


def printf_text(raw_message: bytes) -> str:
    """What a host that prints the message through printf (no varargs)
    shows. Fails if the format string holds a conversion other than %%."""
    assert re.fullmatch(rb"(?:[^%]|%%)*", raw_message), f"unescaped '%' in {raw_message!r}"
    libc = ctypes.CDLL(None)
    buf = ctypes.create_string_buffer(len(raw_message) + 1)
    libc.snprintf(buf, ctypes.c_size_t(len(buf)), raw_message)
    return buf.value.decode()
