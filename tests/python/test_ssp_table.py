"""Every parameter of every set of every SSP archive (an absorber on the
QuarterCar, four on the FullCar) against an independent
SI table (ssp_si_table.py: the papers' and the cars' figures in their own
units, converted there), and against the variable it sets: a parameter of
that FMU (or an input's start value), in its declared unit, within its min
and max."""
import math
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from functools import lru_cache
from pathlib import Path

import pytest
from fmpy import read_model_description

import ssp_si_table as table
from test_ssp import CARS, PACKAGES, sets_of, ssp_of

SSV = "{http://ssp-standard.org/SSP1/SystemStructureParameterValues}"
#: Values taken or computed from exact figures agree to rounding.
EXACT = 1e-12


def parse(raw: bytes) -> dict:
    """name → (type, value, unit or None) of an .ssv."""
    out = {}
    for p in ET.fromstring(raw).iter(f"{SSV}Parameter"):
        (v,) = list(p)
        kind = v.tag.removeprefix(SSV)
        text = v.get("value")
        out[p.get("name")] = (kind, text in ("true", "1") if kind == "Boolean" else float(text), v.get("unit"))
    return out


@lru_cache(maxsize=None)
def variables(identifier: str, car: str) -> dict:
    """component → {name: variable} of the FMUs inside the archive."""
    ssp = ssp_of(identifier, car)
    out = {}
    with zipfile.ZipFile(ssp) as z, tempfile.TemporaryDirectory() as tmp:
        members = [(car, f"resources/{car}.fmu")] + [(c, f"resources/{identifier}.fmu") for c in CARS[car]]
        for component, member in members:
            path = Path(tmp) / Path(member).name
            path.write_bytes(z.read(member))
            out[component] = {v.name: v for v in read_model_description(str(path)).modelVariables}
    return out


def start_values(identifier: str) -> dict:
    out = {}
    for v in variables(identifier, "QuarterCar")["absorber"].values():
        if v.start is not None and v.type in ("Real", "Float64"):
            out[v.name] = float(v.start)
        elif v.start is not None and v.type == "Boolean":
            out[v.name] = v.start in ("true", "1", True)
    return out


CASES = [(a, car, s) for a, car in PACKAGES for s in sets_of(ssp_of(a, car))]


@pytest.mark.parametrize("identifier,car,set_name", CASES)
def test_the_set_holds_the_tables_values(identifier, car, set_name):
    with zipfile.ZipFile(ssp_of(identifier, car)) as z:
        found = parse(z.read(f"resources/{set_name}.ssv"))
    want = table.expected(identifier, set_name, start_values(identifier), car)
    assert sorted(found) == sorted(want), f"{set_name}: names differ from the table"
    for name, (kind, value, _) in found.items():
        # A motor's voltage constant is converted from its printed rpm/V.
        tol = table.PRINTED if name.endswith(".ke") else EXACT
        if kind == "Boolean":
            assert value is want[name], name
        else:
            assert math.isclose(value, want[name], rel_tol=tol, abs_tol=1e-300), f"{name}: {value} against the table's {want[name]}"


@pytest.mark.parametrize("identifier,car,set_name", CASES)
def test_every_value_sets_a_parameter_in_its_unit_and_range(identifier, car, set_name):
    with zipfile.ZipFile(ssp_of(identifier, car)) as z:
        found = parse(z.read(f"resources/{set_name}.ssv"))
    fmus = variables(identifier, car)
    for name, (kind, value, unit) in found.items():
        component, variable = name.split(".", 1)
        v = fmus[component][variable]
        # A parameter, or an input whose start value the set gives (R_load).
        assert (v.causality == "parameter" and v.variability in ("fixed", "tunable")) or v.causality == "input", name
        assert kind == v.type, name
        if kind == "Boolean":
            continue
        assert unit == v.unit, f"{name}: unit {unit}, declared {v.unit}"
        assert v.min is None or float(v.min) <= value, f"{name} = {value} below min {v.min}"
        assert v.max is None or value <= float(v.max), f"{name} = {value} above max {v.max}"

