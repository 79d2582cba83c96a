"""Drive a built FMU through Model Exchange, as a host would: `ME` wraps
fmpy's FMU2Model (or FMU3Model, for the FMI 3.0 archive) with the message
recorder of `support`, so tests assert what the FMU computed and what it
told the user, and with statuses recorded (`support.status_of`). Calls of
the other interface go through `raw`, with their C signatures."""
from __future__ import annotations

import ctypes
from ctypes import POINTER, c_double, c_int, c_size_t, c_void_p

import numpy as np
from fmpy.fmi2 import FMU2Model
from fmpy.fmi3 import FMU3Model

from support import Recorder, StatusRecording, unpacked

# The C signatures of the calls a test makes on the other interface's
# instance (fmpy loads only its own interface's functions).
SIGNATURES = {
    "fmi2DoStep": [c_void_p, c_double, c_double, c_int],
    "fmi3DoStep": [c_void_p, c_double, c_double, c_int, POINTER(c_int), POINTER(c_int), POINTER(c_int), POINTER(c_double)],
    "fmi2SetContinuousStates": [c_void_p, POINTER(c_double), c_size_t],
    "fmi2GetDerivatives": [c_void_p, POINTER(c_double), c_size_t],
    "fmi3SetContinuousStates": [c_void_p, POINTER(c_double), c_size_t],
    "fmi3GetContinuousStateDerivatives": [c_void_p, POINTER(c_double), c_size_t],
}


def raw(dll, component, fname: str, *args) -> int:
    """The status of `fname` called straight on the library."""
    f = getattr(dll, fname)
    f.argtypes, f.restype = SIGNATURES[fname], c_int
    return f(component, *args)


def doubles(values) -> ctypes.Array:
    values = list(values)
    return (c_double * len(values))(*values)


class FMU2StatusModel(StatusRecording, FMU2Model):
    """fmpy's FMU2Model with statuses recorded (the name must start with
    "FMU2": fmpy picks the fmi2 functions by it)."""


class FMU3StatusModel(StatusRecording, FMU3Model):
    """fmpy's FMU3Model with statuses recorded."""


class ME:
    """One Model Exchange instance of a built FMU, by model identifier:
    start values set, initialised through the initial event iteration and
    in continuous-time mode (unless `initialize` is false)."""

    def __init__(self, identifier: str, start_values: dict | None = None, fmi: int = 2, initialize: bool = True):
        self.fmi = fmi
        unzipdir, self.md = unpacked(identifier, fmi)
        self.var = {v.name: v for v in self.md.modelVariables}
        self.vr = {name: v.valueReference for name, v in self.var.items()}
        self.nx, self.nz = len(self.md.derivatives), self.md.numberOfEventIndicators
        self.states_names = [d.variable.derivative.name for d in self.md.derivatives]
        self.recorder = Recorder()
        self.messages = self.recorder.messages
        model = FMU2StatusModel if fmi == 2 else FMU3StatusModel
        self.fmu = model(guid=self.md.guid, unzipDirectory=unzipdir,
                         modelIdentifier=self.md.modelExchange.modelIdentifier, instanceName="test")
        if fmi == 2:
            self.fmu.instantiate(loggingOn=True, callbacks=self.recorder.callbacks)
        else:
            self.fmu.instantiate(loggingOn=True, logMessage=self.recorder.log3)
        self.component = self.fmu.component
        self.set(**(start_values or {}))
        if initialize:
            self.enter_initialization()
            self.fmu.exitInitializationMode()
            self.event_iteration()
            self.fmu.enterContinuousTimeMode()

    def enter_initialization(self):
        if self.fmi == 2:
            self.fmu.setupExperiment(startTime=0.0)
            self.fmu.enterInitializationMode()
        else:
            self.fmu.enterInitializationMode(startTime=0.0)

    def event_iteration(self) -> int:
        """Discrete-state updates until none is needed; returns how many."""
        update = self.fmu.newDiscreteStates if self.fmi == 2 else self.fmu.updateDiscreteStates
        for n in range(1, 100):
            if not update()[0]:
                return n
        raise AssertionError("the event iteration does not settle")

    def event(self):
        """A whole event: event mode, the iteration, continuous-time mode."""
        self.fmu.enterEventMode()
        self.event_iteration()
        self.fmu.enterContinuousTimeMode()

    def set(self, **values):
        for name, value in values.items():
            if self.var[name].type == "Boolean":
                self.fmu.setBoolean([self.vr[name]], [bool(value)])
            elif self.fmi == 2:
                self.fmu.setReal([self.vr[name]], [float(value)])
            else:
                self.fmu.setFloat64([self.vr[name]], [float(value)])

    def get(self, *names) -> list[float]:
        refs = [self.vr[n] for n in names]
        return self.fmu.getReal(refs) if self.fmi == 2 else self.fmu.getFloat64(refs)

    def get_bool(self, *names) -> list[bool]:
        return [bool(b) for b in self.fmu.getBoolean([self.vr[n] for n in names])]

    def set_time(self, t: float):
        self.fmu.setTime(t)

    def states(self) -> np.ndarray:
        x = doubles([0.0] * self.nx)
        self.fmu.getContinuousStates(x, self.nx)
        return np.array(x)

    def set_states(self, x, nx: int | None = None):
        self.fmu.setContinuousStates(doubles(x), len(x) if nx is None else nx)

    def derivatives(self) -> np.ndarray:
        dx = doubles([0.0] * self.nx)
        if self.fmi == 2:
            self.fmu.getDerivatives(dx, self.nx)
        else:
            self.fmu.getContinuousStateDerivatives(dx, self.nx)
        return np.array(dx)

    def indicators(self) -> np.ndarray:
        z = doubles([0.0] * self.nz)
        self.fmu.getEventIndicators(z, self.nz)
        return np.array(z)

    def directional(self, unknowns, knowns, seed) -> list[float]:
        """d(unknowns) for the change `seed` of `knowns` (names)."""
        u, k = [self.vr[n] for n in unknowns], [self.vr[n] for n in knowns]
        return self.fmu.getDirectionalDerivative(u, k, list(seed))

    def get_state(self):
        return self.fmu.getFMUstate() if self.fmi == 2 else self.fmu.getFMUState()

    def set_state(self, state):
        self.fmu.setFMUstate(state) if self.fmi == 2 else self.fmu.setFMUState(state)

    def serialize(self, state) -> bytes:
        return self.fmu.serializeFMUstate(state) if self.fmi == 2 else self.fmu.serializeFMUState(state)

    def deserialize(self, data: bytes):
        return self.fmu.deSerializeFMUstate(data) if self.fmi == 2 else self.fmu.deserializeFMUState(data)

    def raw(self, fname: str, *args) -> int:
        return raw(self.fmu.dll, self.component, fname, *args)

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
