#!/usr/bin/env python3
"""The coupling error of SSP packages: each package's Default set run by
libcosim at the package's step and at a reference step, and the harvested
energy E_elec of each absorber compared.

    python scripts/ssp_coupling.py [--seconds 5] [--reference 1e-5] [--step S] [--set NAME] SSP...

An SSP master exchanges values once per step, every FMU stepping from the
same communication point (Jacobi), so an absorber's force reaches the car
a step late: that is the coupling error, which shrinks with the step. It
prints, per package, E_elec at the reference step (the sum over the
absorbers) and the relative error at the step of every absorber and of the
sum. docs/ssp.md ("Coupling") states what it printed.
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

OSP = "{http://opensimulationplatform.com/SSP/OSPAnnotations}FixedStepAlgorithm"
SSD = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription"}


def package_step(ssd: Path) -> float:
    return float(next(ET.parse(ssd).getroot().iter(OSP)).get("baseStepSize"))


def energies(ssd: Path, h: float, seconds: float) -> dict[str, float]:
    """E_elec [J] of every absorber component after `seconds` at step `h`."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_ssp_file(str(ssd), step_size=round(h * 1e9))
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer)
    if not ex.simulate_until(round(seconds * 1e9)):
        raise RuntimeError(f"libcosim failed on {ssd} at h = {h} s")
    out = {}
    for info in ex.slave_infos():
        refs = {v.name.decode(): v.reference for v in ex.slave_variables(info.index)}
        if "E_elec" in refs:
            out[info.name.decode()] = observer.last_real_values(info.index, [refs["E_elec"]])[0]
    return out


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("ssp", nargs="+", type=Path)
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--reference", type=float, default=1e-5, help="reference step [s]")
    ap.add_argument("--step", type=float, default=None, help="step [s] (default: the package's)")
    ap.add_argument("--set", default="Default", help="parameter set (its <Set>.ssd)")
    a = ap.parse_args(argv)
    print(f"| package | step | E_elec at {a.reference * 1e6:g} µs [J] | error of the sum | worst absorber |")
    print("|---|---|---|---|---|")
    for ssp in a.ssp:
        with tempfile.TemporaryDirectory(prefix="ehsa_coupling_") as tmp:
            with zipfile.ZipFile(ssp) as z:
                z.extractall(tmp)
            ssd = Path(tmp) / ("SystemStructure.ssd" if a.set == "Default" else f"{a.set}.ssd")
            h = a.step or package_step(ssd)
            reference, stepped = energies(ssd, a.reference, a.seconds), energies(ssd, h, a.seconds)
        total = sum(reference.values())
        error = sum(stepped.values()) / total - 1.0
        worst = max(reference, key=lambda c: abs(stepped[c] / reference[c] - 1.0))
        print(f"| {ssp.stem}{'' if a.set == 'Default' else ' ' + a.set} | {h * 1e3:g} ms | {total:.4g} | {100 * error:+.3f} % | "
              f"{worst} {100 * (stepped[worst] / reference[worst] - 1.0):+.3f} % |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
