"""The SSP archives of dist/ssp (build-fmu's ssp.rs): one per absorber, the
QuarterCar driving it, with named parameter sets. Each passes
scripts/ssp_check.py; each set runs alike in two independent SSP masters,
fmpy and libcosim, and does what it says (a rougher road harvests more, a
lighter car moves differently, a design changes the absorber's force); its
derived values are what examples/ measures; and broken archives are refused
by the check with a one-line reason."""
import subprocess
import sys
import zipfile
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.ssp.ssd import read_ssv

import ssp_support as ss
from support import DIST, ROOT

SSP_DIR = DIST / "ssp"
CHECK = ROOT / "scripts" / "ssp_check.py"
EXAMPLES = ROOT / "examples"
#: fmpy and libcosim must agree to this (relative; for F, of its RMS).
AGREE = 1e-6
#: Rows at the end of a run whose forces are compared.
LAST_ROWS = 100
SET_SECONDS = 2.0


def _absorbers() -> list[str]:
    """The absorber FMUs in dist (those with the inputs v and R_load), in name order."""
    found = []
    for fmu in sorted(DIST.glob("*.fmu")):
        inputs = {v.name for v in read_model_description(str(fmu)).modelVariables if v.causality == "input"}
        if {"v", "R_load"} <= inputs:
            found.append(fmu.stem)
    return found


ABSORBERS = _absorbers()


def ssp_of(identifier: str) -> Path:
    return SSP_DIR / f"{identifier.removesuffix('EHSA')}QuarterCar.ssp"


def sets_of(ssp: Path) -> list[str]:
    with zipfile.ZipFile(ssp) as z:
        stems = [n[:-4] for n in z.namelist() if n.endswith(".ssd") and "/" not in n]
    return ["Default" if s == "SystemStructure" else s for s in stems]


def values(ssp: Path, member: str) -> dict:
    """name → value (float or bool) of an .ssv of the archive."""
    out = {}
    for p in read_ssv(str(ssp), member).parameters:
        out[p.name] = ss.xs_boolean(p.value) if p.type == "Boolean" else float(p.value)
    return out


@lru_cache(maxsize=None)
def runs(identifier: str, set_name: str, seconds: float):
    """(fmpy, libcosim) results of one set, libcosim running meanwhile in its own process."""
    ssp = ssp_of(identifier)
    lc = ss.start_libcosim(ssp, set_name, seconds)
    fm = ss.run_fmpy(ssp, set_name, seconds)
    return fm, lc.result()


def rel(a: float, b: float) -> float:
    return abs(a - b) / abs(b)


def agreement(identifier: str, set_name: str, seconds: float) -> tuple[float, float]:
    """(relative difference of E_elec at the end, largest force difference
    over the last rows / RMS force) between fmpy and libcosim."""
    fm, lc = runs(identifier, set_name, seconds)
    e = rel(fm["absorber.E_elec"][-1], lc["absorber.E_elec"][-1])
    f = np.max(np.abs(fm["absorber.F"][-LAST_ROWS:] - lc["absorber.F"][-LAST_ROWS:])) / np.sqrt(np.mean(lc["absorber.F"] ** 2))
    return e, f


def why_they_differ(identifier: str, set_name: str, seconds: float) -> str:
    """On a disagreement: each master against our own Jacobi master handing
    the FMUs that master's step sequence. Both 0 means the archive is
    applied alike and the difference is the step sizes alone."""
    fm, lc = runs(identifier, set_name, seconds)
    ssp = ssp_of(identifier)
    own = {tool: ss.run_jacobi(ssp, set_name, seconds, steps=tool) for tool in ("fmpy", "libcosim")}
    d = {tool: max(np.max(np.abs(r[k] - own[tool][k])) for k in r if k != "time") for tool, r in (("fmpy", fm), ("libcosim", lc))}
    return (f"fmpy vs a Jacobi master with fmpy's steps (h every step): max |diff| {d['fmpy']:.3g}; libcosim vs one with "
            f"libcosim's (h_k = t_(k+1) - t_k, t = k*h_ns/1e9): {d['libcosim']:.3g}. If both are 0, the masters apply the archive "
            "alike and the difference is what the absorber makes of step sizes a few ulps apart")


def check(*paths) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(CHECK), *map(str, paths)], capture_output=True, text=True, timeout=300)


def test_every_absorber_has_its_ssp_and_no_other_is_left():
    assert ABSORBERS, f"no absorber FMU in {DIST}"
    missing = [str(ssp_of(a)) for a in ABSORBERS if not ssp_of(a).exists()]
    assert missing == [], f"missing (run build-fmu): {missing}"
    assert sorted(SSP_DIR.glob("*.ssp")) == sorted(ssp_of(a) for a in ABSORBERS)


def test_every_ssp_passes_the_check():
    r = check(*(ssp_of(a) for a in ABSORBERS))
    assert r.returncode == 0, r.stdout + r.stderr
    assert r.stdout.splitlines() == [f"OK {ssp_of(a)}" for a in ABSORBERS]


@pytest.mark.parametrize("identifier", ABSORBERS)
def test_the_default_set_runs_ten_seconds_alike_in_fmpy_and_libcosim(identifier):
    fm, lc = runs(identifier, "Default", 10.0)
    assert len(fm["time"]) == len(lc["time"]) == ss.steps_of(10.0, ss.base_step(ssp_of(identifier)))
    assert fm["absorber.E_elec"][-1] > 0 and lc["absorber.E_elec"][-1] > 0, "the road must drive the absorber"
    e, f = agreement(identifier, "Default", 10.0)
    if e > AGREE or f > AGREE:
        pytest.fail(f"E_elec differs by {e:.3g} (relative), F at the end by {f:.3g} of its RMS: "
                    + why_they_differ(identifier, "Default", 10.0))


@pytest.mark.parametrize("identifier", ABSORBERS)
def test_every_other_set_runs_alike_in_both_and_does_what_it_says(identifier):
    ssp = ssp_of(identifier)
    sets = sets_of(ssp)
    assert {"Default", "RoadA", "RoadB", "RoadD", "CarTwizy", "CarFocus"} <= set(sets)
    assert ("DesignFocus" in sets) == ("DesignTwizy" in sets) == (identifier in ("BallScrewEHSA", "CableEHSA"))
    bad = []
    for s in sets:
        e, f = agreement(identifier, s, SET_SECONDS)
        if e > AGREE or f > AGREE:
            bad.append(f"{s}: E_elec {e:.3g}, F {f:.3g}; {why_they_differ(identifier, s, SET_SECONDS)}")
    assert bad == []
    # Both masters agree, so what one shows of a set's effect holds for both.
    energy = {s: runs(identifier, s, SET_SECONDS)[0]["absorber.E_elec"][-1] for s in sets}
    assert energy["RoadA"] < energy["RoadB"] < energy["Default"] < energy["RoadD"]
    assert energy["RoadD"] > 32 * energy["RoadA"], "harvested power scales with G_q (64× from class A to D)"
    travel = {s: runs(identifier, s, SET_SECONDS)[0]["QuarterCar.travel"] for s in sets}
    assert np.max(np.abs(travel["CarTwizy"] - travel["Default"])) > 0.1 * np.max(np.abs(travel["Default"]))
    for design, car in (("DesignFocus", "CarFocus"), ("DesignTwizy", "CarTwizy")):
        if design in sets:
            f_design = runs(identifier, design, SET_SECONDS)[0]["absorber.F"]
            f_car = runs(identifier, car, SET_SECONDS)[0]["absorber.F"]
            assert np.sqrt(np.mean((f_design - f_car) ** 2)) > 0.1 * np.sqrt(np.mean(f_car ** 2)), design


@pytest.mark.parametrize("identifier", ABSORBERS)
def test_the_sets_hold_what_examples_compute(identifier):
    """The car presets are examples/vehicles.py's to the bit, and m_absorber
    and F_static what examples/cosim.py reads from the FMU: the absorber's
    calculated m_eq (0 without one) and its force after initialisation."""
    sys.path.insert(0, str(EXAMPLES))
    import cosim
    import vehicles

    ssp = ssp_of(identifier)
    names = None
    for s in sets_of(ssp):
        full = values(ssp, f"resources/{s}.ssv")
        car = {k: values(ssp, f"resources/{s}_QuarterCar.ssv")[k] for k in ("m_s", "m_u", "k_s", "k_t", "c_t", "c_p")}
        preset = {"CarTwizy": "twizy", "DesignTwizy": "twizy", "CarFocus": "focus", "DesignFocus": "focus"}.get(s, "002")
        assert car == vehicles.quarter_car(preset).info, s
        assert names is None or sorted(full) == names, f"{s} does not list the same parameters as Default"
        names = sorted(full)
        start = {k.removeprefix("absorber."): v for k, v in full.items() if k.startswith("absorber.")}
        absorber = cosim.Absorber(identifier, start, dist=DIST)
        try:
            assert full["QuarterCar.F_static"] == absorber.get("F")[0], s
            assert full["QuarterCar.m_absorber"] == absorber.inertia(), s
            assert (full["QuarterCar.m_absorber"] > 10) == (identifier in ("RackPinionEHSA", "BallScrewEHSA")), s
        finally:
            absorber.free()
        assert full["QuarterCar.G_q"] == {"RoadA": 16e-6, "RoadB": 64e-6, "RoadD": 1024e-6}.get(s, 256e-6)
        assert full["QuarterCar.road_input"] is False and full.get("absorber.start_charged", False) is False


# ---------------------------------------------------------------- broken archives

def rewrite(src: Path, dst: Path, edit) -> Path:
    """A copy of the archive `src` with `edit(name, bytes)` applied to each
    member (None leaves it out)."""
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zout:
        for name in zin.namelist():
            data = edit(name, zin.read(name))
            if data is not None:
                zout.writestr(name, data)
    return dst


def first() -> str:
    assert ABSORBERS, f"no absorber FMU in {DIST}"
    return ABSORBERS[0]


BROKEN = {
    "broken_ssd_xml": (lambda n, d: d[: len(d) // 2] if n == "SystemStructure.ssd" else d,
                       ["SystemStructure.ssd: not well-formed XML"]),
    "connector_the_fmu_lacks": (lambda n, d: d.replace(b'name="travel"', b'name="travel_mm"') if n == "SystemStructure.ssd" else d,
                                ["SystemStructure.ssd: connector QuarterCar.travel_mm", "has no variable travel_mm"]),
    "absorber_fmu_removed": (lambda n, d: None if n.endswith("EHSA.fmu") else d,
                             ["component absorber: its source resources/", "EHSA.fmu is not in the archive"]),
    "ssv_names_an_unknown_parameter": (lambda n, d: d.replace(b'"R_load"', b'"R_laod"') if n == "resources/Default_absorber.ssv" else d,
                                       ["resources/Default_absorber.ssv: parameter R_laod of component absorber", "has no such variable"]),
}


@pytest.mark.parametrize("case", sorted(BROKEN))
def test_the_check_refuses_a_broken_archive_with_its_reason(case, tmp_path):
    edit, expected = BROKEN[case]
    bad = rewrite(ssp_of(first()), tmp_path / f"{case}.ssp", edit)
    r = check(bad)
    out = r.stdout + r.stderr
    assert r.returncode == 1, out
    assert "Traceback" not in out and "OK " not in out, out
    lines = [line for line in r.stdout.splitlines() if all(e in line for e in expected)]
    assert lines and all(line.startswith(f"{bad}: ") for line in lines), out


def test_the_check_refuses_what_is_no_archive(tmp_path):
    junk = tmp_path / "junk.ssp"
    junk.write_bytes(b"not a zip")
    r = check(junk, tmp_path / "absent.ssp")
    assert r.returncode == 1 and "Traceback" not in r.stdout + r.stderr
    assert r.stdout.splitlines() == [f"{junk}: not a zip archive (File is not a zip file)", f"{tmp_path / 'absent.ssp'}: no such file"]


# ---------------------------------------------------------------- the Python example
@pytest.mark.parametrize("identifier", ABSORBERS)
def test_the_default_set_is_the_quarter_car_example(identifier):
    """The example's figure, harvested power on class C at 60 km/h
    (examples/quarter_car.py: paper 002 car, the absorber's own R_load, mean
    after 1 s), and its whole power trace, come out the same through the
    SSP in fmpy and in libcosim, within 1e-6."""
    sys.path.insert(0, str(EXAMPLES))
    import quarter_car

    res = quarter_car.run(identifier, "002", "C", 60.0, None, duration=10.0, seed=0, dist=DIST)
    example = res.summary()["P_elec_W"]
    for tool, r in zip(("fmpy", "libcosim"), runs(identifier, "Default", 10.0)):
        p = r["absorber.P_elec"]
        assert len(p) == len(res.P_elec), tool
        assert rel(np.mean(p[r["time"] >= res.settle]), example) <= AGREE, tool
        assert np.max(np.abs(p - res.P_elec[:, 0])) <= AGREE * np.sqrt(np.mean(p ** 2)), tool
    assert example > 0.5
