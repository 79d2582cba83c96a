"""The SSP archives of dist/ssp (build-fmu's ssp/): two per absorber, the
QuarterCar driving one instance of it and the FullCar four, one per corner,
with named parameter sets. Each passes scripts/ssp_check.py; each set runs
alike in two independent SSP masters, fmpy and libcosim, and does what it
says (a rougher road harvests more, a faster car too, a lighter car moves
differently, a design changes the absorber's force); its derived values are
what examples/ measures; a master that applies no set runs a stable system
from the FMUs' own defaults; and broken archives are refused by the check
with a one-line reason."""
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
#: How long each set runs in both masters [s], per car (the full car's
#: five FMUs at 0.1 ms make its runs the longest of the suite).
SET_SECONDS = {"QuarterCar": 2.0, "FullCar": 1.0}



def _absorbers() -> list[str]:
    """The absorber FMUs in dist (those with the inputs v and R_load), in name order."""
    found = []
    for fmu in sorted(DIST.glob("*.fmu")):
        inputs = {v.name for v in read_model_description(str(fmu)).modelVariables if v.causality == "input"}
        if {"v", "R_load"} <= inputs:
            found.append(fmu.stem)
    return found


ABSORBERS = _absorbers()
#: The car FMUs the packages put absorbers on, and their absorbers' components.
CARS = {"QuarterCar": ("absorber",), "FullCar": ("absorber_FL", "absorber_FR", "absorber_RL", "absorber_RR")}
#: Each car's first travel (the front left's on the full car).
TRAVEL = {"QuarterCar": "QuarterCar.travel", "FullCar": "FullCar.travel_FL"}
PACKAGES = [(a, car) for car in CARS for a in ABSORBERS]


def ssp_of(identifier: str, car: str = "QuarterCar") -> Path:
    return SSP_DIR / f"{identifier.removesuffix('EHSA')}{car}.ssp"


def package_id(case) -> str:
    return f"{case[0]}-{case[1]}"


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
def runs(identifier: str, set_name: str, seconds: float, car: str = "QuarterCar"):
    """(fmpy, libcosim) results of one set, libcosim running meanwhile in its own process."""
    ssp = ssp_of(identifier, car)
    lc = ss.start_libcosim(ssp, set_name, seconds)
    fm = ss.run_fmpy(ssp, set_name, seconds)
    return fm, lc.result()


def rel(a: float, b: float) -> float:
    return abs(a - b) / abs(b)


def harvested(result: dict, car: str) -> float:
    """E_elec at the end of a run [J], summed over the package's absorbers."""
    return sum(result[f"{c}.E_elec"][-1] for c in CARS[car])


def agreement(identifier: str, set_name: str, seconds: float, car: str = "QuarterCar") -> tuple[float, float]:
    """(largest relative difference of an absorber's E_elec at the end,
    largest force difference over the last rows / that force's RMS) between
    fmpy and libcosim, over the package's absorbers."""
    fm, lc = runs(identifier, set_name, seconds, car)
    e = max(rel(fm[f"{c}.E_elec"][-1], lc[f"{c}.E_elec"][-1]) for c in CARS[car])
    f = max(np.max(np.abs(fm[f"{c}.F"][-LAST_ROWS:] - lc[f"{c}.F"][-LAST_ROWS:])) / np.sqrt(np.mean(lc[f"{c}.F"] ** 2))
            for c in CARS[car])
    return e, f


def why_they_differ(identifier: str, set_name: str, seconds: float, car: str = "QuarterCar") -> str:
    """On a disagreement: each master against our own Jacobi master handing
    the FMUs that master's step sequence. Both 0 means the archive is
    applied alike and the difference is the step sizes alone."""
    fm, lc = runs(identifier, set_name, seconds, car)
    ssp = ssp_of(identifier, car)
    own = {tool: ss.run_jacobi(ssp, set_name, seconds, steps=tool) for tool in ("fmpy", "libcosim")}
    d = {tool: max(np.max(np.abs(r[k] - own[tool][k])) for k in r if k != "time") for tool, r in (("fmpy", fm), ("libcosim", lc))}
    return (f"fmpy vs a Jacobi master with fmpy's steps (h every step): max |diff| {d['fmpy']:.3g}; libcosim vs one with "
            f"libcosim's (h_k = t_(k+1) - t_k, t = k*h_ns/1e9): {d['libcosim']:.3g}. If both are 0, the masters apply the archive "
            "alike and the difference is what the absorber makes of step sizes a few ulps apart")


def check(*paths) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(CHECK), *map(str, paths)], capture_output=True, text=True, timeout=300)


def test_every_absorber_has_its_two_ssps_and_no_other_is_left():
    assert ABSORBERS, f"no absorber FMU in {DIST}"
    missing = [str(ssp_of(a, car)) for a, car in PACKAGES if not ssp_of(a, car).exists()]
    assert missing == [], f"missing (run build-fmu): {missing}"
    assert sorted(SSP_DIR.glob("*.ssp")) == sorted(ssp_of(a, car) for a, car in PACKAGES)


def test_every_ssp_passes_the_check():
    paths = sorted(ssp_of(a, car) for a, car in PACKAGES)
    r = check(*paths)
    assert r.returncode == 0, r.stdout + r.stderr
    assert r.stdout.splitlines() == [f"OK {p}" for p in paths]


@pytest.mark.parametrize("case", PACKAGES, ids=package_id)
def test_the_default_set_runs_alike_in_fmpy_and_libcosim(case):
    identifier, car = case
    seconds = SET_SECONDS[car]  # the runs of the other sets' test, shared
    fm, lc = runs(identifier, "Default", seconds, car)
    assert len(fm["time"]) == len(lc["time"]) == ss.steps_of(seconds, ss.base_step(ssp_of(identifier, car)))
    assert all(r[f"{c}.E_elec"][-1] > 0 for r in (fm, lc) for c in CARS[car]), "the road must drive every absorber"
    e, f = agreement(identifier, "Default", seconds, car)
    if e > AGREE or f > AGREE:
        pytest.fail(f"E_elec differs by {e:.3g} (relative), F at the end by {f:.3g} of its RMS: "
                    + why_they_differ(identifier, "Default", seconds, car))


@pytest.mark.parametrize("case", PACKAGES, ids=package_id)
def test_every_other_set_runs_alike_in_both_and_does_what_it_says(case):
    identifier, car = case
    ssp = ssp_of(identifier, car)
    sets = sets_of(ssp)
    assert {"Default", "RoadA", "RoadB", "RoadD", "CarTwizy", "CarFocus"} <= set(sets)
    assert ("DesignFocus" in sets) == ("DesignTwizy" in sets) == (identifier in ("BallScrewEHSA", "CableEHSA"))
    assert ({"Speed30", "Speed120"} <= set(sets)) == (car == "FullCar")
    bad = []
    for s in sets:
        e, f = agreement(identifier, s, SET_SECONDS[car], car)
        if e > AGREE or f > AGREE:
            bad.append(f"{s}: E_elec {e:.3g}, F {f:.3g}; {why_they_differ(identifier, s, SET_SECONDS[car], car)}")
    assert bad == []
    # Both masters agree, so what one shows of a set's effect holds for both.
    energy = {s: harvested(runs(identifier, s, SET_SECONDS[car], car)[0], car) for s in sets}
    assert energy["RoadA"] < energy["RoadB"] < energy["Default"] < energy["RoadD"]
    assert energy["RoadD"] > 32 * energy["RoadA"], "harvested power scales with G_q (64× from class A to D)"
    if car == "FullCar":
        assert energy["Speed30"] < energy["Default"] < energy["Speed120"], "a faster car meets more of the road"
    travel = {s: runs(identifier, s, SET_SECONDS[car], car)[0][TRAVEL[car]] for s in sets}
    assert np.max(np.abs(travel["CarTwizy"] - travel["Default"])) > 0.1 * np.max(np.abs(travel["Default"]))
    for design, preset in (("DesignFocus", "CarFocus"), ("DesignTwizy", "CarTwizy")):
        if design in sets:
            for c in CARS[car]:
                f_design = runs(identifier, design, SET_SECONDS[car], car)[0][f"{c}.F"]
                f_car = runs(identifier, preset, SET_SECONDS[car], car)[0][f"{c}.F"]
                assert np.sqrt(np.mean((f_design - f_car) ** 2)) > 0.1 * np.sqrt(np.mean(f_car ** 2)), (design, c)


@pytest.mark.parametrize("case", PACKAGES, ids=package_id)
def test_a_master_that_applies_no_set_runs_a_stable_system(case):
    """The FMUs' own defaults, no parameter set applied (our own Jacobi
    master at the package's step, 10 s): every output stays finite and
    physical (travel within 0.1 m, forces within 20 kN), every absorber
    harvests, and none harvests more than twice as much over the last 5 s
    as over the first 5 s (a growing oscillation would)."""
    identifier, car = case
    r = ss.run_jacobi(ssp_of(identifier, car), None, 10.0)
    assert all(np.all(np.isfinite(v)) for v in r.values())
    assert np.max(np.abs(r[TRAVEL[car]])) < 0.1
    for c in CARS[car]:
        e = r[f"{c}.E_elec"]
        half = len(e) // 2
        assert np.max(np.abs(r[f"{c}.F"])) < 2e4 and e[half - 1] > 0, c
        assert e[-1] - e[half - 1] < 2.0 * e[half - 1], (c, e[half - 1], e[-1])


#: The FullCar's parameters of a chassis in dist/vehicles.json: name → (key, index or None).
CHASSIS = {"m_body": ("m_body", None), "I_pitch": ("I_pitch", None), "I_roll": ("I_roll", None), "a": ("a", None),
           "b": ("b", None), "track_front": ("track", 0), "track_rear": ("track", 1), "m_u_front": ("m_u", 0),
           "m_u_rear": ("m_u", 1), "k_s_front": ("k_s", 0), "k_s_rear": ("k_s", 1), "k_t": ("k_t", None), "c_t": ("c_t", None)}


@pytest.mark.parametrize("case", PACKAGES, ids=package_id)
def test_the_sets_hold_what_examples_compute(case):
    """The car presets are examples/vehicles.py's to the bit (dist/vehicles.json:
    the quarter car's, the full car's chassis), with no passive damper and
    no anti-roll bar, and m_absorber and F_static, at every corner, what
    examples/cosim.py reads from the FMU: the absorber's calculated m_eq (0
    without one) and its force after initialisation."""
    sys.path.insert(0, str(EXAMPLES))
    import cosim
    import vehicles

    identifier, car = case
    ssp = ssp_of(identifier, car)
    names = None
    corners = [""] if car == "QuarterCar" else ["_FL", "_FR", "_RL", "_RR"]
    for s in sets_of(ssp):
        full = values(ssp, f"resources/{s}.ssv")
        own = values(ssp, f"resources/{s}_{car}.ssv")
        preset = {"CarTwizy": "twizy", "DesignTwizy": "twizy", "CarFocus": "focus", "DesignFocus": "focus"}.get(s, "002")
        if car == "QuarterCar":
            assert {k: own[k] for k in ("m_s", "m_u", "k_s", "k_t", "c_t", "c_p")} == vehicles.quarter_car(preset).info, s
        else:
            chassis = vehicles.presets()["full_cars"][preset]
            assert {k: own[k] for k in CHASSIS} == {k: chassis[j] if i is None else chassis[j][i] for k, (j, i) in CHASSIS.items()}, s
            assert [own[k] for k in ("c_p_front", "c_p_rear", "k_arb_front", "k_arb_rear")] == [0.0] * 4, s
        assert names is None or sorted(full) == names, f"{s} does not list the same parameters as Default"
        names = sorted(full)
        start = {k.removeprefix(f"{CARS[car][0]}."): v for k, v in full.items() if k.startswith(f"{CARS[car][0]}.")}
        assert all({k.split(".", 1)[1]: v for k, v in full.items() if k.startswith(f"{c}.")} == start for c in CARS[car]), s
        absorber = cosim.Absorber(identifier, start, dist=DIST)
        try:
            for corner in corners:
                assert full[f"{car}.F_static{corner}"] == absorber.get("F")[0], s
                assert full[f"{car}.m_absorber{corner}"] == absorber.inertia(), s
                assert (full[f"{car}.m_absorber{corner}"] > 10) == (identifier in ("RackPinionEHSA", "BallScrewEHSA")), s
        finally:
            absorber.free()
        assert full[f"{car}.G_q"] == {"RoadA": 16e-6, "RoadB": 64e-6, "RoadD": 1024e-6}.get(s, 256e-6)
        assert full[f"{car}.speed"] == {"Speed30": 30 / 3.6, "Speed120": 120 / 3.6}.get(s, 60 / 3.6)
        assert full[f"{car}.road_input"] is False and start.get("start_charged", False) is False


@pytest.mark.parametrize("identifier", [a for a in ABSORBERS if a in ("BallScrewEHSA", "CableEHSA")])
@pytest.mark.parametrize("design,preset", [("DesignTwizy", "twizy"), ("DesignFocus", "focus")])
def test_the_full_car_package_is_the_python_full_car(identifier, design, preset):
    """A Table 5 design set of the FullCar package (libcosim, 1 s) against the
    Python vehicle of examples/cosim.py driving four absorber FMUs with the
    set's parameters, exchanging once per step as the package's master does
    (cosim.simulate, Jacobi), on road.py's two tracks with the rears a
    wheelbase behind: every absorber's harvested energy and force agree to
    5e-11 and 1.5e-9 of its peak (a vehicle of its own, with scipy's expm,
    and its own road)."""
    sys.path.insert(0, str(EXAMPLES))
    import cosim
    import road
    import vehicles

    ssp = ssp_of(identifier, "FullCar")
    seconds, h = SET_SECONDS["FullCar"], ss.base_step(ssp, design)
    lc = runs(identifier, design, seconds, "FullCar")[1]
    full = values(ssp, f"resources/{design}.ssv")
    start = {k.removeprefix("absorber_FL."): v for k, v in full.items() if k.startswith("absorber_FL.")}
    r_load = start.pop("R_load")
    veh = vehicles.full_car(preset)
    z = road.vehicle_inputs(full["FullCar.G_q"], full["FullCar.speed"], seconds, h, veh.wheelbase, 0, delay="exact")
    absorbers = [cosim.Absorber(identifier, start, dist=DIST, name=c, extra_outputs=("E_elec",)) for c in CARS["FullCar"]]
    try:
        res = cosim.simulate(veh, absorbers, z, h, r_load=r_load, coupling="jacobi")
    finally:
        for a in absorbers:
            a.free()
    # Measured at most 2.5e-11 (energies) and 7.3e-10 of the peak (forces),
    # both the cable's front left with the Twizy design.
    for i, c in enumerate(CARS["FullCar"]):
        e_py = res.extra[f"{identifier}[{i}].E_elec"]
        assert rel(lc[f"{c}.E_elec"][-1], e_py[-1]) < 5e-11, c
        assert np.max(np.abs(lc[f"{c}.F"] - res.F[:, i])) < 1.5e-9 * np.max(np.abs(res.F[:, i])), c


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
    "a_file_of_a_set_named_otherwise": (lambda n, d: d.replace(b'name="Default"', b'name="Default_absorber"')
                                        if n == "resources/Default_absorber.ssv" else d,
                                        ["SystemStructure.ssd: its parameter files name 2 sets, not one",
                                         "resources/Default_absorber.ssv 'Default_absorber'"]),
    "no_openmodelica_master": (lambda n, d: d.replace(b'type="org.openmodelica"', b'type="org.example"') if n == "RoadA.ssd" else d,
                               ["RoadA.ssd: 0 org.openmodelica FixedStepMaster annotations on its system, not 1"]),
    "masters_at_two_steps": (lambda n, d: d.replace(b'stepSize="0.0001"', b'stepSize="0.001"') if n == "SystemStructure.ssd" else d,
                             ["SystemStructure.ssd: the OSP step 0.0001 s and the OpenModelica step 0.001 s differ"]),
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

    seconds = SET_SECONDS["QuarterCar"]
    res = quarter_car.run(identifier, "002", "C", 60.0, None, duration=seconds, seed=0, dist=DIST)
    example = res.summary()["P_elec_W"]
    for tool, r in zip(("fmpy", "libcosim"), runs(identifier, "Default", seconds)):
        p = r["absorber.P_elec"]
        assert len(p) == len(res.P_elec), tool
        assert rel(np.mean(p[r["time"] >= res.settle]), example) <= AGREE, tool
        assert np.max(np.abs(p - res.P_elec[:, 0])) <= AGREE * np.sqrt(np.mean(p ** 2)), tool
    assert example > 0.5
