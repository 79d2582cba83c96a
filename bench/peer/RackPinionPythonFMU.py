"""The peer: the rack-pinion absorber of src/absorber/rack_pinion.rs written
as a PythonFMU, to compare exporters on the same physics.

Same equations (paper 001 eqs. (6)-(8), (14), (15)), same parameters (the
defaults of src/absorber/rack_pinion.rs, derived in docs/models/rack_pinion.md),
the generator current as the state, the same acceleration estimate (backward
difference of successive velocity inputs) and the same integration: the exact
solution of L di/dt = e - R i over the step (src/physics/rl_circuit.rs), split
where the diode circuit switches the load. Written for speed in plain Python:
scalars, math module, no numpy.

Build: pythonfmu build -f bench/peer/RackPinionPythonFMU.py -d dist/peer
"""
import math

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real

X_SERIES = 1e-4


def span(i0, emf, r, l, t):
    """End current, charge and integral of i^2 over t (see rl_circuit.rs)."""
    lam, b = r / l, emf / l
    x = lam * t
    one_minus_q = -math.expm1(-x)
    phi1 = one_minus_q / x if x > 0.0 else 1.0
    i = i0 * (1.0 - one_minus_q) + b * t * phi1
    if x >= X_SERIES:
        charge = i0 * t * phi1 + b * t * t * (1.0 - phi1) / x
        return i, charge, max((emf * charge - 0.5 * l * (i * i - i0 * i0)) / r, 0.0)
    c1 = b - lam * i0
    c2 = -0.5 * lam * c1
    charge = t * (i0 + t * (c1 / 2.0 + t * c2 / 3.0))
    i2 = t * (i0 * i0 + t * (i0 * c1 + t * ((c1 * c1 + 2.0 * i0 * c2) / 3.0 + t * (c1 * c2 / 2.0 + t * c2 * c2 / 5.0))))
    return i, charge, i2


def time_to_zero(i0, emf, r, l):
    z = -i0 * r / emf
    return -i0 * l / emf * (math.log1p(z) / z if z > 0.0 else 1.0)


class RackPinionPythonFMU(Fmi2Slave):
    author = "ehsa-fmu benchmark"
    description = "Rack-pinion EHSA (paper 001), PythonFMU twin of RackPinionEHSA"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.v, self.R_load, self.R_load_compression = 0.0, 30.0, 0.0
        self.G, self.eta_g, self.k_g = 2753.0, 0.781, 50.0
        self.J_g, self.J_m, self.m_rc, self.k_v = 2e-5, 1.21e-5, 1.5, 0.0
        self.ke, self.kt, self.R_i, self.L = 0.137, 0.137, 6.6, 1.7e-3
        self.F_c, self.v_t = 0.0, 1e-3
        self.F = self.P_elec = self.I_gen = self.E_elec = self.E_mech = 0.0
        self.i, self.previous, self.m_eq = 0.0, None, 0.0
        self.register_variable(Real("v", causality=Fmi2Causality.input))
        self.register_variable(Real("R_load", causality=Fmi2Causality.input))
        for name in ("R_load_compression", "G", "eta_g", "k_g", "J_g", "J_m", "m_rc", "k_v", "ke", "kt", "R_i", "L", "F_c", "v_t"):
            self.register_variable(Real(name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable))
        for name in ("F", "P_elec", "I_gen", "E_elec", "E_mech"):
            self.register_variable(Real(name, causality=Fmi2Causality.output))

    def exit_initialization_mode(self):
        r = self.k_g / self.G
        self.m_eq = (self.J_g + self.J_m * self.k_g ** 2 / self.eta_g) / r ** 2 + self.m_rc
        self.i, self.previous = 0.0, None
        self._outputs(self._mechanical(0.0))

    def _load(self, i):
        return self.R_load_compression if i < 0.0 and self.R_load_compression > 0.0 else self.R_load

    def _mechanical(self, a):
        friction = self.F_c * math.tanh(self.v / self.v_t) if self.v_t > 0.0 else 0.0
        return self.m_eq * a + self.k_v * self.v + friction

    def _outputs(self, mechanical):
        self.F = mechanical + self.G * self.kt * self.i / self.eta_g
        self.I_gen = self.i
        self.P_elec = self._load(self.i) * self.i * self.i

    def do_step(self, current_time, step_size):
        a = 0.0 if self.previous is None else (self.v - self.previous[0]) / self.previous[1]
        emf, i0 = self.ke * self.G * self.v, self.i
        r1 = self._load(i0 if i0 != 0.0 else emf)
        i, charge, i2 = span(i0, emf, self.R_i + r1, self.L, step_size)
        e_load = r1 * i2
        r2 = self._load(emf)
        if i * i0 < 0.0 and r2 != r1:
            t0 = min(time_to_zero(i0, emf, self.R_i + r1, self.L), step_size)
            _, qa, i2a = span(i0, emf, self.R_i + r1, self.L, t0)
            i, qb, i2b = span(0.0, emf, self.R_i + r2, self.L, step_size - t0)
            charge, e_load = qa + qb, r1 * i2a + r2 * i2b
        mechanical = self._mechanical(a)
        self.E_mech += (mechanical + self.G * self.kt * (charge / step_size) / self.eta_g) * self.v * step_size
        self.E_elec += e_load
        self.i = i
        self._outputs(mechanical)
        self.previous = (self.v, step_size)
        return True
