"""The co-simulation limit of an SSP package's system (dist/ssp/<X>QuarterCar.ssp,
the QuarterCar and an absorber): its two FMUs with the Default set's
parameters, exchanged once per step (Jacobi, as fmpy.ssp and libcosim step
the package), at several steps h; the integrated absorbers at the relative
tolerance 1e-10. Jacobi's error is first order in h, so 2·E(h) − E(2h)
removes it.

    python cs_pair.py SECONDS H... -- SSP...   one JSON line per package:
        {"ssp": ..., "h": [...], "E_elec": [...], "seconds": [...]}

A lean loop of raw calls (six per step), so that 10 µs steps over 10 s
take about 12 s per package.
"""
from __future__ import annotations

import json
import sys
import tempfile
import time
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave, fmi2Real, fmi2ValueReference
from fmpy.ssp.ssd import read_ssv

from ssp_support import SSD_NS, apply_parameters

TOLERANCE = 1e-10


def _component(tmp: str, name: str, source: str, parameters, tolerance) -> tuple[FMU2Slave, dict]:
    fmu = str(Path(tmp) / source)
    md = read_model_description(fmu)
    variables = {v.name: v for v in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu, str(Path(tmp) / f"{name}_fmu")),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    s.instantiate()
    s.setupExperiment(tolerance=tolerance, startTime=0.0)
    apply_parameters(s, variables, name, parameters)
    s.enterInitializationMode()
    s.exitInitializationMode()
    return s, {n: v.valueReference for n, v in variables.items()}


def energy(ssp, seconds: float, h: float, harvested: str = "absorber.E_elec", tolerance: float | None = TOLERANCE) -> float:
    """`harvested` after `seconds` of the package's Default system at step h,
    the integrated absorbers at `tolerance` (None: their own default)."""
    with zipfile.ZipFile(ssp) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    parameters = read_ssv(str(ssp), "resources/Default.ssv").parameters
    with tempfile.TemporaryDirectory(prefix="ehsa_cs_pair_") as tmp:
        with zipfile.ZipFile(ssp) as z:
            z.extractall(tmp)
        parts = {c.get("name"): _component(tmp, c.get("name"), c.get("source"), parameters, tolerance)
                 for c in root.iterfind(".//ssd:Elements/ssd:Component", SSD_NS)}
        links = [(parts[c.get("startElement")], c.get("startConnector"), parts[c.get("endElement")], c.get("endConnector"))
                 for c in root.iterfind(".//ssd:Connections/ssd:Connection", SSD_NS)]
        # One (get, set) pair of raw calls per connection, on fixed arrays.
        calls = []
        for (src, src_vr), out, (dst, dst_vr), into in links:
            value = (fmi2Real * 1)()
            calls.append((src.fmi2GetReal, src.component, (fmi2ValueReference * 1)(src_vr[out]),
                          dst.fmi2SetReal, dst.component, (fmi2ValueReference * 1)(dst_vr[into]), value))
        steps = [(s.fmi2DoStep, s.component) for s, _ in parts.values()]
        for k in range(round(seconds / h)):
            for get, src, out, put, dst, into, value in calls:
                get(src, out, 1, value)
            for get, src, out, put, dst, into, value in calls:
                put(dst, into, 1, value)
            for do, c in steps:
                do(c, k * h, h, 1)
        component, name = harvested.split(".")
        s, vrs = parts[component]
        result = s.getReal([vrs[name]])[0]
        for s, _ in parts.values():
            s.terminate()
            s.freeInstance()
    return result


def main(argv: list[str]) -> int:
    cut = argv.index("--")
    seconds, hs = float(argv[0]), [float(h) for h in argv[1:cut]]
    for ssp in argv[cut + 1:]:
        line = {"ssp": Path(ssp).name, "h": hs, "E_elec": [], "seconds": []}
        for h in hs:
            t0 = time.perf_counter()
            line["E_elec"].append(energy(ssp, seconds, h))
            line["seconds"].append(time.perf_counter() - t0)
        print(json.dumps(line), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
