"""Run an SSP archive of dist/ssp in two masters, fmpy and libcosim, each as
its documentation says and with the workarounds its measured behaviour
needs, so that the tests compare the archive and not the masters' quirks.

Both return {"time": end of each step, "<component>.<connector>": value at
that time} for every OUTPUT connector of the system. Input connectors are
left out: fmpy records an input after the exchange that ends the step,
libcosim the value the step was taken with, one step earlier.

    python ssp_support.py SSP SET STEPS H_NS OUT.npy   (libcosim, run by run_libcosim)
"""
from __future__ import annotations

from ctypes import c_double, c_uint32
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np

SSD_NS = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription"}


def ssd_member(set_name: str) -> str:
    """The .ssd of a set: the Default set is SystemStructure.ssd, every
    other set has its own in the archive root."""
    return "SystemStructure.ssd" if set_name == "Default" else f"{set_name}.ssd"


def outputs(ssd_text: bytes) -> list[tuple[str, str]]:
    """(component, connector) of every output connector, in document order."""
    root = ET.fromstring(ssd_text)
    return [(c.get("name"), k.get("name"))
            for c in root.iterfind(".//ssd:Elements/ssd:Component", SSD_NS)
            for k in c.iterfind("ssd:Connectors/ssd:Connector", SSD_NS) if k.get("kind") == "output"]


def base_step(ssp, set_name: str = "Default") -> float:
    """The communication step [s] the archive's .ssd gives libcosim (its
    OSP FixedStepAlgorithm annotation)."""
    with zipfile.ZipFile(ssp) as z:
        root = ET.fromstring(z.read(ssd_member(set_name)))
    found = [e.get("baseStepSize") for e in root.iter("{http://opensimulationplatform.com/SSP/OSPAnnotations}FixedStepAlgorithm")]
    if len(found) != 1:
        raise ValueError(f"{ssp}: {len(found)} FixedStepAlgorithm annotations, not 1")
    return float(found[0])


def steps_of(seconds: float, h: float) -> int:
    n = round(seconds / h)
    if n < 1 or abs(n * h - seconds) > 1e-9 * seconds:
        raise ValueError(f"{seconds} s is not a whole number of {h} s steps")
    return n


def xs_boolean(text) -> bool:
    """An .ssv Boolean's value (xs:boolean: true, false, 1 or 0)."""
    text = str(text).strip()
    if text not in ("true", "false", "1", "0"):
        raise ValueError(f"{text!r} is not an xs:boolean")
    return text in ("true", "1")


def run_fmpy(ssp, set_name: str = "Default", seconds: float = 10.0, h: float | None = None) -> dict[str, np.ndarray]:
    """fmpy.ssp.simulate_ssp with the set's resources/<Set>.ssv (full names),
    at step h (default: the archive's, `base_step`).

    Workarounds: fmpy ignores the .ssd's parameter bindings, so the set is
    handed over as parameter_set; it sets a Boolean to `value != 0.0`, which
    is True for the string "false", so Booleans are made Python bools
    first; its loop `while time < stop_time` takes one step more than
    stop/h, so it is given (N − 0.5)·h for N steps."""
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import read_ssv

    h = base_step(ssp, set_name) if h is None else h
    n = steps_of(seconds, h)
    parameters = read_ssv(str(ssp), f"resources/{set_name}.ssv")
    for p in parameters.parameters:
        if p.type == "Boolean":
            p.value = xs_boolean(p.value)
    r = simulate_ssp(str(ssp), stop_time=(n - 0.5) * h, step_size=h, parameter_set=parameters)
    if len(r) != n:
        raise AssertionError(f"fmpy took {len(r)} steps, not {n}")
    with zipfile.ZipFile(ssp) as z:
        names = [f"{c}.{k}" for c, k in outputs(z.read("SystemStructure.ssd"))]
    result = {"time": h * np.arange(1, n + 1)}
    result.update({name: np.asarray(r[name], dtype=float) for name in names})
    return result


class LibcosimRun:
    """A libcosim run under way in its own process (`start_libcosim`):
    FMI Library logs to stdout and a bad archive can crash it, and the
    caller can run fmpy meanwhile."""

    def __init__(self, ssp, set_name: str, n: int, h_ns: int):
        self.what = f"libcosim run of {ssp} ({set_name})"
        self._tmp = tempfile.TemporaryDirectory(prefix="ehsa_ssp_lc_")
        self._out = Path(self._tmp.name) / "result.npy"
        self._proc = subprocess.Popen([sys.executable, str(Path(__file__).resolve()), str(ssp), set_name, str(n), str(h_ns), str(self._out)],
                                      stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)

    def result(self) -> dict[str, np.ndarray]:
        try:
            stdout, stderr = self._proc.communicate(timeout=600)
            if self._proc.returncode != 0 or not self._out.exists():
                raise RuntimeError(f"{self.what} failed, exit {self._proc.returncode}:\n{stdout[-3000:]}\n{stderr[-3000:]}")
            data = np.load(self._out)
            names = next(line[len("COLUMNS "):].split(" ") for line in stdout.splitlines() if line.startswith("COLUMNS "))
            return {name: data[:, i] for i, name in enumerate(names)}
        finally:
            self._tmp.cleanup()


def start_libcosim(ssp, set_name: str = "Default", seconds: float = 10.0, h: float | None = None) -> LibcosimRun:
    """libcosim on the set's .ssd of the extracted archive (it reads the
    component-level bindings, resources/<Set>_<component>.ssv), at step h
    (default: the archive's); `.result()` waits for it.

    libcosim counts time in integer nanoseconds and hands the FMUs
    t_k = k·h_ns/1e9 and h_k = t_(k+1) − t_k, which differ from h by a few
    ulps from step to step (fmpy hands exactly h every step)."""
    h = base_step(ssp, set_name) if h is None else h
    return LibcosimRun(ssp, set_name, steps_of(seconds, h), round(h * 1e9))


def run_libcosim(ssp, set_name: str = "Default", seconds: float = 10.0, h: float | None = None) -> dict[str, np.ndarray]:
    """`start_libcosim(...).result()`."""
    return start_libcosim(ssp, set_name, seconds, h).result()


def run_jacobi(ssp, set_name: str | None = "Default", seconds: float = 10.0, h: float | None = None,
               steps: str = "fmpy") -> dict[str, np.ndarray]:
    """A Jacobi master of our own over the archive's FMUs (fmpy's
    FMU2Slave, the set's full-name .ssv, connected inputs from the outputs
    after initialisation), handing the FMUs either fmpy's step sequence
    (`steps="fmpy"`: t_k = k·h, exactly h) or libcosim's (`"libcosim"`,
    see `start_libcosim`). It tells a difference between the two masters
    that is theirs (the step sizes they hand over) from one of the archive.
    `set_name` None applies no set: the FMUs' own defaults, at the step of
    SystemStructure.ssd."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    from fmpy.ssp.ssd import read_ssv

    h = base_step(ssp, set_name or "Default") if h is None else h
    n = steps_of(seconds, h)
    h_ns = round(h * 1e9)
    with zipfile.ZipFile(ssp) as z:
        root = ET.fromstring(z.read(ssd_member(set_name or "Default")))
    parameters = [] if set_name is None else read_ssv(str(ssp), f"resources/{set_name}.ssv").parameters
    slaves, names = {}, {}
    with tempfile.TemporaryDirectory(prefix="ehsa_ssp_j_") as tmp:
        with zipfile.ZipFile(ssp) as z:
            z.extractall(tmp)
        for c in root.iterfind(".//ssd:Elements/ssd:Component", SSD_NS):
            name, fmu = c.get("name"), str(Path(tmp) / c.get("source"))
            md = read_model_description(fmu)
            names[name] = {v.name: v for v in md.modelVariables}
            s = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu, str(Path(tmp) / f"{name}_fmu")),
                          modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
            s.instantiate()
            s.setupExperiment(startTime=0.0)
            apply_parameters(s, names[name], name, parameters)
            s.enterInitializationMode()
            s.exitInitializationMode()
            slaves[name] = s
        links = [((con.get("startElement"), con.get("startConnector")), (con.get("endElement"), con.get("endConnector")))
                 for con in root.iterfind(".//ssd:Connections/ssd:Connection", SSD_NS)]
        columns = outputs(ET.tostring(root))
        # One fmi2GetReal per component for every value a step reads (the
        # recorded outputs and the connections' sources) and one fmi2SetReal
        # per component for its connected inputs, called on the FMUs' own
        # functions with arrays made once: the loop's Python costs more than
        # the FMUs' steps.
        wanted = list(dict.fromkeys(columns + [a for a, _ in links]))
        components = list(dict.fromkeys(c for c, _ in wanted))
        read = [w for c in components for w in wanted if w[0] == c]  # in the order `sample` returns them
        gets = {c: _c_vrs([names[c][k].valueReference for cc, k in read if cc == c]) for c in components}
        got = {c: (c_double * len(vrs))() for c, vrs in gets.items()}
        column_at = [read.index(col) for col in columns]
        sets = {}
        for a, (c, k) in links:
            vrs, sources = sets.setdefault(c, ([], []))
            vrs.append(names[c][k].valueReference)
            sources.append(read.index(a))
        sets = {c: (_c_vrs(vrs), (c_double * len(vrs))(), sources) for c, (vrs, sources) in sets.items()}

        def sample() -> np.ndarray:
            for c, vrs in gets.items():
                _ok(slaves[c].dll.fmi2GetReal(slaves[c].component, vrs, len(vrs), got[c]), c, "fmi2GetReal")
            return np.concatenate([np.frombuffer(got[c]) for c in components])

        data = np.empty((n, len(columns)))
        values = sample()
        for k in range(n):
            for c, (vrs, inputs, sources) in sets.items():
                inputs[:] = values[sources].tolist()
                _ok(slaves[c].dll.fmi2SetReal(slaves[c].component, vrs, len(vrs), inputs), c, "fmi2SetReal")
            t, step = (k * h, h) if steps == "fmpy" else (k * h_ns / 1e9, (k + 1) * h_ns / 1e9 - k * h_ns / 1e9)
            for c, s in slaves.items():
                _ok(s.dll.fmi2DoStep(s.component, t, step, 1), c, f"fmi2DoStep at t = {t}")
            values = sample()
            data[k] = values[column_at]
        for s in slaves.values():
            s.terminate()
            s.freeInstance()
    result = {"time": h * np.arange(1, n + 1)}
    result.update({f"{c}.{name}": data[:, i] for i, (c, name) in enumerate(columns)})
    return result


def _c_vrs(vrs: list[int]):
    return (c_uint32 * len(vrs))(*vrs)


def _ok(status: int, component: str, call: str) -> None:
    if status > 1:  # worse than fmi2Warning
        raise RuntimeError(f"{component}: {call} returned status {status}")


def _libcosim_main(ssp: str, set_name: str, n: str, h_ns: str, out: str) -> int:
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy._internal import get_last_error_message

    log_output_level(CosimLogLevel.WARNING)
    n, h_ns = int(n), int(h_ns)
    with tempfile.TemporaryDirectory(prefix="ehsa_ssp_") as tmp:
        with zipfile.ZipFile(ssp) as z:
            z.extractall(tmp)
        ssd = Path(tmp) / ssd_member(set_name)
        try:
            ex = CosimExecution.from_ssp_file(str(ssd), step_size=h_ns)
        except AssertionError:
            print(f"libcosim cannot load {ssd.name}: {get_last_error_message()}", file=sys.stderr)
            return 3
        index = {i.name.decode(): i.index for i in ex.slave_infos()}
        refs = {c: {v.name.decode(): v.reference for v in ex.slave_variables(i)} for c, i in index.items()}
        columns = outputs(ssd.read_bytes())
        # A time-series observer records every output at every step inside
        # libcosim, so that the n steps are one call (a Python loop around
        # single steps costs more than the FMUs' own work).
        obs = CosimObserver.create_time_series(buffer_size=n)
        ex.add_observer(obs)
        for c, k in columns:
            if not obs.start_time_series(index[c], refs[c][k], CosimVariableType.REAL):
                print(f"libcosim cannot observe {c}.{k}: {get_last_error_message()}", file=sys.stderr)
                return 4
        if not ex.step(n):
            print(f"libcosim failed within its {n} steps: {get_last_error_message()}", file=sys.stderr)
            return 4
        if ex.status().current_time != n * h_ns:
            print(f"libcosim stopped at {ex.status().current_time} ns, not {n * h_ns}", file=sys.stderr)
            return 5
        data = np.empty((n, 1 + len(columns)))
        for i, (c, k) in enumerate(columns):
            times, steps, samples = obs.time_series_real_samples(index[c], refs[c][k], 1, n)
            if list(steps) != list(range(1, n + 1)):
                print(f"libcosim recorded {c}.{k} at {len(steps)} steps, not at steps 1 to {n}", file=sys.stderr)
                return 5
            data[:, 0] = np.asarray(times) * 1e-9
            data[:, 1 + i] = samples
    np.save(out, data)
    print("COLUMNS " + " ".join(["time"] + [f"{c}.{k}" for c, k in columns]))
    return 0


if __name__ == "__main__":
    sys.exit(_libcosim_main(*sys.argv[1:]))


def apply_parameters(slave, variables: dict, component: str, parameters) -> None:
    """Set on `slave` (an instantiated FMU2Slave) the parameters of a
    parameter set named `<component>.<variable>`; `variables` by name."""
    for p in parameters:
        if p.name.startswith(component + "."):
            v = variables[p.name[len(component) + 1:]]
            if v.type == "Boolean":
                slave.setBoolean([v.valueReference], [xs_boolean(p.value)])
            else:
                slave.setReal([v.valueReference], [float(p.value)])
