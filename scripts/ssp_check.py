#!/usr/bin/env python3
"""Check SSP 1.0 archives (dist/ssp/*.ssp) before anyone loads them.

    python scripts/ssp_check.py SSP...    prints `OK <file>` per sound archive,
                                          else one line per problem; exit 1 on any

A master reports a bad archive late and unclearly (fmpy a KeyError, libcosim
an assertion or a crash), so this step looks at what they rely on:
(a) every .ssd in the archive root validates against fmpy's bundled
    SystemStructureDescription.xsd, every .ssv against
    SystemStructureParameterValues.xsd (with the xmlschema package);
(b) every resource an .ssd refers to (component sources, parameter-binding
    sources) is in the archive;
(c) every component's FMU has a modelDescription.xml declaring each of its
    connectors with the same causality (input/output) and type (and unit,
    where both give one), and each parameter bound to it, with causality
    parameter or input and the same type;
(d) every connection joins declared connectors, from an output to an input;
(e) the parameter files of a set agree: the system-level one (full names
    `component.variable`) holds exactly what the component-level ones hold,
    and every file an .ssd binds names the same parameter set (a master
    that selects a set by its name applies all of it in one selection);
(f) every .ssd names its fixed-step master for the masters that choose
    their algorithm from annotations: OSP's FixedStepAlgorithm (libcosim)
    and OpenModelica's SimulationInformation with a FixedStepMaster
    (OMSimulator refuses a system without one), at the same step.

Importable: `check(path) -> list[str]` gives the problems of one archive.
"""
from __future__ import annotations

import io
import sys
import xml.etree.ElementTree as ET
import zipfile
from functools import lru_cache
from pathlib import Path, PurePosixPath

SSC = "http://ssp-standard.org/SSP1/SystemStructureCommon"
SSD = "http://ssp-standard.org/SSP1/SystemStructureDescription"
SSV = "http://ssp-standard.org/SSP1/SystemStructureParameterValues"
OSP = "http://opensimulationplatform.com/SSP/OSPAnnotations"
OMS = "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd"
NS = {"ssc": SSC, "ssd": SSD, "ssv": SSV}
#: SSP type elements (connectors and parameter values) and FMI type elements, by the type they name.
SSP_TYPES = ("Real", "Integer", "Boolean", "String", "Enumeration", "Binary")
FMI_TYPES = {"Real": "Real", "Float64": "Real", "Float32": "Real", "Integer": "Integer", "Int32": "Integer",
             "Int64": "Integer", "Int16": "Integer", "Int8": "Integer", "UInt32": "Integer", "UInt64": "Integer",
             "UInt16": "Integer", "UInt8": "Integer", "Boolean": "Boolean", "String": "String",
             "Enumeration": "Enumeration", "Binary": "Binary"}


class Problem(Exception):
    """A problem that stops the check of one member."""


@lru_cache(maxsize=None)
def schema(name: str):
    """fmpy's bundled SSP 1.0 schema `name` (the schema fmpy validates with)."""
    import fmpy
    import xmlschema

    return xmlschema.XMLSchema(str(Path(fmpy.__file__).parent / "ssp" / "schema" / name))


def parse(data: bytes) -> ET.Element:
    try:
        return ET.fromstring(data)
    except ET.ParseError as e:
        raise Problem(f"not well-formed XML: {e}") from None


def validate(root: ET.Element, xsd: str) -> list[str]:
    return [f"does not validate against {xsd}: {e.reason} (at {e.path})" for e in schema(xsd).iter_errors(root)]


def type_of(element: ET.Element, ns: str) -> tuple[str | None, str | None]:
    """(type, unit) of the SSP type child (`ssc:Real` of a connector,
    `ssv:Real` of a parameter) of `element`, (None, None) if it has none."""
    for t in SSP_TYPES:
        child = element.find(f"{{{ns}}}{t}")
        if child is not None:
            return t, child.get("unit")
    return None, None


def parameters(root: ET.Element) -> dict[str, tuple[str | None, str | None]]:
    """name → (type, value text) of an ssv:ParameterSet."""
    out = {}
    for p in root.iterfind("ssv:Parameters/ssv:Parameter", NS):
        t, _ = type_of(p, SSV)
        value = p.find(f"ssv:{t}", NS).get("value") if t else None
        out[p.get("name")] = (t, value)
    return out


def same_value(kind: str | None, a: str | None, b: str | None) -> bool:
    """Values equal as their type reads them (1.0 = 1e0, true = 1)."""
    try:
        if kind == "Real":
            return float(a) == float(b)
        if kind == "Integer":
            return int(a) == int(b)
        if kind == "Boolean":
            return (a.strip() in ("true", "1")) == (b.strip() in ("true", "1"))
    except (TypeError, ValueError):
        return False
    return a == b


def fmu_variables(data: bytes) -> dict[str, tuple[str, str | None, str | None]]:
    """name → (causality, type, unit) from an FMU's modelDescription.xml."""
    try:
        with zipfile.ZipFile(io.BytesIO(data)) as z:
            md = parse(z.read("modelDescription.xml"))
    except zipfile.BadZipFile:
        raise Problem("is not a zip archive") from None
    except KeyError:
        raise Problem("has no modelDescription.xml") from None
    out = {}
    if md.get("fmiVersion", "").startswith("3"):
        variables = md.find("ModelVariables")
        for v in variables if variables is not None else []:
            out[v.get("name")] = (v.get("causality", "local"), FMI_TYPES.get(v.tag), v.get("unit"))
    else:
        for v in md.iterfind("ModelVariables/ScalarVariable"):
            typed = next((c for c in v if c.tag in FMI_TYPES), None)
            t = FMI_TYPES.get(typed.tag) if typed is not None else None
            out[v.get("name")] = (v.get("causality", "local"), t, typed.get("unit") if typed is not None else None)
    return out


def resolve(member: str, reference: str) -> str:
    """A reference relative to the .ssd `member` as an archive member name."""
    parts = []
    for part in (PurePosixPath(member).parent / reference).parts:
        if part == "..":
            if parts:
                parts.pop()
        elif part != ".":
            parts.append(part)
    return "/".join(parts)


class Archive:
    """One archive's members, read once, and the problems found."""

    def __init__(self, path: Path, z: zipfile.ZipFile):
        self.path, self.z = path, z
        self.names = set(z.namelist())
        self.problems: list[str] = []
        self._xml: dict[str, ET.Element | None] = {}
        self._fmus: dict[str, dict | None] = {}

    def problem(self, member: str, text: str):
        self.problems.append(f"{self.path}: {member}: {text}")

    def xml(self, member: str, xsd: str) -> ET.Element | None:
        """The member parsed and validated, once; None (and its problems
        noted) if it is missing, not XML or not valid."""
        if member not in self._xml:
            self._xml[member] = None
            if member not in self.names:
                self.problem(member, "missing from the archive")
                return None
            try:
                root = parse(self.z.read(member))
            except Problem as e:
                self.problem(member, str(e))
                return None
            errors = validate(root, xsd)
            for e in errors:
                self.problem(member, e)
            self._xml[member] = None if errors else root
        return self._xml[member]

    def fmu(self, member: str) -> dict | None:
        if member not in self._fmus:
            self._fmus[member] = None
            try:
                self._fmus[member] = fmu_variables(self.z.read(member))
            except Problem as e:
                self.problem(member, str(e))
        return self._fmus[member]


def bindings(a: Archive, ssd: str, element: ET.Element, scope: str) -> list[tuple[str, dict, str | None]]:
    """(where, parameters, the set's name) of each ParameterBinding of
    `element` (inline or by source), names with the binding's prefix;
    `scope` names the element."""
    out = []
    for b in element.iterfind("ssd:ParameterBindings/ssd:ParameterBinding", NS):
        source = b.get("source")
        if source is not None:
            member = resolve(ssd, source)
            if member not in a.names:
                a.problem(ssd, f"parameter binding of {scope} refers to {source}, which is not in the archive")
                continue
            root = a.xml(member, "SystemStructureParameterValues.xsd")
            where = member
        else:
            root = b.find("ssd:ParameterValues/ssv:ParameterSet", NS)
            where = f"{ssd} (inline binding of {scope})"
        if root is not None:
            prefix = b.get("prefix", "")
            out.append((where, {prefix + k: v for k, v in parameters(root).items()}, root.get("name")))
    return out


def master_steps(a: Archive, ssd: str, root: ET.Element, system: ET.Element):
    """The OSP and the OpenModelica fixed-step masters of an .ssd, at one step."""
    osp = [e.get("baseStepSize") for e in root.findall("ssd:DefaultExperiment/ssd:Annotations/ssc:Annotation", NS)
           if e.get("type") == "com.opensimulationplatform" for e in e.iter(f"{{{OSP}}}FixedStepAlgorithm")]
    oms = [e.get("stepSize") for e in system.findall("ssd:Annotations/ssc:Annotation", NS)
           if e.get("type") == "org.openmodelica" for e in e.iter(f"{{{OMS}}}FixedStepMaster")]
    if len(osp) != 1:
        a.problem(ssd, f"{len(osp)} OSP FixedStepAlgorithm annotations in its DefaultExperiment, not 1 (libcosim's step)")
    if len(oms) != 1:
        a.problem(ssd, f"{len(oms)} org.openmodelica FixedStepMaster annotations on its system, not 1 "
                       "(OMSimulator refuses a system without its SimulationInformation)")
    if len(osp) == len(oms) == 1:
        try:
            if float(osp[0]) != float(oms[0]) or not float(osp[0]) > 0:
                a.problem(ssd, f"the OSP step {osp[0]} s and the OpenModelica step {oms[0]} s differ or are not positive")
        except (TypeError, ValueError):
            a.problem(ssd, f"a master's step is not a number: OSP {osp[0]}, OpenModelica {oms[0]}")


def check_ssd(a: Archive, ssd: str):
    root = a.xml(ssd, "SystemStructureDescription.xsd")
    if root is None:
        return
    system = root.find("ssd:System", NS)
    declared: dict[tuple[str | None, str], str] = {}  # (element or None for the system, connector) → kind
    for k in system.iterfind("ssd:Connectors/ssd:Connector", NS):
        declared[(None, k.get("name"))] = k.get("kind")
    component_params: dict[str, dict] = {}
    set_names: dict[str, str | None] = {}  # parameter file → the name of the set it holds
    master_steps(a, ssd, root, system)
    components = system.findall("ssd:Elements/ssd:Component", NS)
    for c in components:
        name, source = c.get("name"), c.get("source")
        member = resolve(ssd, source)
        variables = None
        if member not in a.names:
            a.problem(ssd, f"component {name}: its source {source} is not in the archive")
        else:
            variables = a.fmu(member)
        for k in c.iterfind("ssd:Connectors/ssd:Connector", NS):
            cname, kind = k.get("name"), k.get("kind")
            declared[(name, cname)] = kind
            t, unit = type_of(k, SSC)
            if t is None:
                a.problem(ssd, f"connector {name}.{cname} has no type (libcosim requires one)")
            if variables is None:
                continue
            if cname not in variables:
                a.problem(ssd, f"connector {name}.{cname}: {source} has no variable {cname}")
                continue
            causality, vtype, vunit = variables[cname]
            if kind in ("input", "output", "parameter", "calculatedParameter") and causality != kind:
                a.problem(ssd, f"connector {name}.{cname} has kind {kind}, but {cname} of {source} has causality {causality}")
            if t is not None and vtype != t:
                a.problem(ssd, f"connector {name}.{cname} has type {t}, but {cname} of {source} has type {vtype}")
            if unit and vunit and unit != vunit:
                a.problem(ssd, f"connector {name}.{cname} is in {unit}, but {cname} of {source} is in {vunit}")
        merged: dict = {}
        for where, params, set_name in bindings(a, ssd, c, f"component {name}"):
            set_names[where] = set_name
            if variables is not None:
                for pname, (ptype, _) in params.items():
                    bound_problem(a, where, pname, ptype, name, source, variables)
            merged.update(params)
        component_params[name] = merged
    system_params: dict = {}
    fmus = {}  # component → (source, its variables, None if its FMU is missing or unreadable)
    for c in components:
        member = resolve(ssd, c.get("source"))
        fmus[c.get("name")] = (c.get("source"), a.fmu(member) if member in a.names else None)
    for where, params, set_name in bindings(a, ssd, system, f"system {system.get('name')}"):
        set_names[where] = set_name
        for pname, (ptype, _) in params.items():
            comp, _, var = pname.partition(".")
            if comp not in fmus:
                a.problem(where, f"parameter {pname} names no component of {ssd}")
            elif fmus[comp][1] is not None:
                bound_problem(a, where, var, ptype, comp, fmus[comp][0], fmus[comp][1])
        system_params.update(params)
    for con in system.iterfind("ssd:Connections/ssd:Connection", NS):
        ends = [(con.get("startElement"), con.get("startConnector")), (con.get("endElement"), con.get("endConnector"))]
        text = " → ".join(f"{e}.{k}" if e else k for e, k in ends)
        kinds = []
        for e, k in ends:
            if (e, k) not in declared:
                a.problem(ssd, f"connection {text}: {e + '.' if e else ''}{k} is not a declared connector")
            kinds.append(declared.get((e, k)))
        # A system's own input feeds its elements (an output of the inside), and the other way round.
        start_ok = kinds[0] in ("output", "calculatedParameter") if ends[0][0] else kinds[0] in ("input", "parameter")
        end_ok = kinds[1] == "input" if ends[1][0] else kinds[1] == "output"
        if None not in kinds and not (start_ok and end_ok):
            a.problem(ssd, f"connection {text} goes from {kinds[0]} to {kinds[1]}, not from an output to an input")
    if len(set(set_names.values())) > 1:
        named = ", ".join(f"{w} {n!r}" for w, n in sorted(set_names.items(), key=lambda x: str(x)))
        a.problem(ssd, f"its parameter files name {len(set(set_names.values()))} sets, not one: {named}")
    flat = {f"{c}.{k}": v for c, params in component_params.items() for k, v in params.items()}
    if system_params and flat:
        for name in sorted(set(system_params) | set(flat)):
            if name not in flat:
                a.problem(ssd, f"{name} is bound at system level but not in the component-level parameter files")
            elif name not in system_params:
                a.problem(ssd, f"{name} is bound in the component-level parameter files but not at system level")
            elif system_params[name][0] != flat[name][0] or not same_value(flat[name][0], system_params[name][1], flat[name][1]):
                a.problem(ssd, f"{name} is {system_params[name][1]} ({system_params[name][0]}) at system level, "
                               f"{flat[name][1]} ({flat[name][0]}) in its component's parameter file")


def bound_problem(a: Archive, where: str, var: str, ptype: str | None, comp: str, source: str, variables: dict):
    if var not in variables:
        a.problem(where, f"parameter {var} of component {comp}: {source} has no such variable")
        return
    causality, vtype, _ = variables[var]
    if causality not in ("parameter", "input"):
        a.problem(where, f"parameter {var} of component {comp}: {var} of {source} has causality {causality}, "
                         "not parameter or input")
    if ptype != vtype:
        a.problem(where, f"parameter {var} of component {comp} has type {ptype}, but {var} of {source} has type {vtype}")


def check(path) -> list[str]:
    """Every problem of the archive at `path` (empty if none)."""
    path = Path(path)
    try:
        with zipfile.ZipFile(path) as z:
            a = Archive(path, z)
            root_ssds = sorted(n for n in a.names if n.endswith(".ssd") and "/" not in n)
            if "SystemStructure.ssd" not in a.names:
                a.problem("SystemStructure.ssd", "missing from the archive (every SSP has one)")
            for ssd in root_ssds:
                check_ssd(a, ssd)
            for ssv in sorted(n for n in a.names if n.endswith(".ssv")):
                a.xml(ssv, "SystemStructureParameterValues.xsd")
            return a.problems
    except FileNotFoundError:
        return [f"{path}: no such file"]
    except zipfile.BadZipFile as e:
        return [f"{path}: not a zip archive ({e})"]
    except OSError as e:
        return [f"{path}: cannot read: {e}"]


def main(argv: list[str]) -> int:
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if argv else 2
    failed = False
    for arg in argv:
        try:
            problems = check(arg)
        except Exception as e:  # noqa: BLE001 - one line, never a traceback
            problems = [f"{arg}: cannot be checked: {type(e).__name__}: {e}"]
        for p in problems:
            print(p)
        if not problems:
            print(f"OK {arg}")
        failed |= bool(problems)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
