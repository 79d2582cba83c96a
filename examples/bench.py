"""Bench drives for the validation report: an absorber FMU on a test
machine that imposes the displacement (sinusoid, triangle, constant speed).

The FMU holds each velocity sample over its step; F, P_elec and x come back
at the step end. The fit below pairs F_{k+1} with the held v_k and the
mid-step displacement x_{k+1} − v_k h/2, so no half-step phase error leaks
into the stiffness term. A rigid-inertia absorber's F leaves out its m_eq
(the vehicle carries it); the papers' force is F + m_eq·a, with a the
imposed motion's acceleration (`Run.a`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import cosim


@dataclass
class Run:
    t: np.ndarray       # step-end times [s]
    v: np.ndarray       # held velocity of each step [m/s]
    x: np.ndarray       # mid-step displacement [m]
    F: np.ndarray       # force at step end [N]
    a: np.ndarray       # mid-step acceleration of the imposed motion [m/s²]
    P: np.ndarray       # P_elec at step end [W]
    extra: dict
    period: float
    R_load: float

    def last(self, cycles: int = 1):
        """Mask of the last whole cycles (or, with no period, the last half)."""
        if self.period <= 0:
            return self.t > self.t[-1] / 2
        return self.t > self.t[-1] - cycles * self.period - 1e-12

    def total(self, inertia: float = 0.0) -> np.ndarray:
        """F + inertia·a [N]: the force with a rigid inertia [kg] added."""
        return self.F + inertia * self.a

    def fit(self, cycles: int = 2, inertia: float = 0.0):
        """Least squares F + inertia·a = c v + K x + f0 over the last cycles:
        (c, K, f0); at one frequency K = k − ω² m."""
        s = self.last(cycles)
        A = np.column_stack([self.v[s], self.x[s], np.ones(s.sum())])
        return tuple(np.linalg.lstsq(A, self.total(inertia)[s], rcond=None)[0])

    def efficiency(self, cycles: int = 2) -> float:
        """Mean P_elec over mean absorbed power F·v."""
        s = self.last(cycles)
        return float(np.mean(self.P[s]) / np.mean(self.F[s] * self.v[s]))


def drive(identifier: str, velocity, t_end: float, r_load: float, start: dict | None = None,
          h: float = 1e-3, extra=(), period: float = 0.0, dist=cosim.DIST) -> Run:
    """Impose v = velocity(t) (vectorised over the step start times)."""
    ab = cosim.Absorber(identifier, start, dist=dist, extra_outputs=extra)
    n = int(round(t_end / h))
    v = np.asarray(velocity(h * np.arange(n)), float) * np.ones(n)
    out = np.empty((n, len(ab.outputs)))
    try:
        for k in range(n):
            out[k] = ab.step(v[k], r_load, h)
    finally:
        ab.free()
    x_end = np.cumsum(v) * h                   # the FMU's own x = ∫ v dt
    return Run(h * np.arange(1, n + 1), v, x_end - v * h / 2, out[:, 0], np.gradient(v, h), out[:, 1],
               {name: out[:, 2 + j] for j, name in enumerate(ab.outputs[2:])}, period, r_load)


def sine(identifier: str, amplitude: float, freq: float, cycles: int, r_load: float, **kw) -> Run:
    """x = A sin(ωt) from mid stroke."""
    w = 2 * np.pi * freq
    # Held value of each step: the mean velocity over the step (exact x at step ends).
    h = kw.get("h", 1e-3)
    vel = lambda t: amplitude * (np.sin(w * (t + h)) - np.sin(w * t)) / h
    return drive(identifier, vel, cycles / freq, r_load, period=1 / freq, **kw)


def triangle(identifier: str, amplitude: float, speed: float, cycles: int, r_load: float, **kw) -> Run:
    """Uniform speed ±speed between ±amplitude, starting at mid stroke."""
    quarter = amplitude / speed
    period = 4 * quarter
    vel = lambda t: np.where(((t + quarter) % period) < 2 * quarter, speed, -speed)
    return drive(identifier, vel, cycles * period, r_load, period=period, **kw)


def pct(model: float, paper: float) -> str:
    return f"{100 * (model / paper - 1):+.1f} %"
