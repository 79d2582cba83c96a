"""The examples under examples/, run with small arguments: outputs exist and
hold sane values (finite, passive), the road generator meets ISO 8608, and
the co-simulation master reproduces a linear reference."""
import re
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
sys.path.insert(0, str(EXAMPLES))

import cosim  # noqa: E402
import road  # noqa: E402
import vehicles  # noqa: E402

PRESENT = cosim.available()
FIRST = PRESENT[0] if PRESENT else None
needs_fmu = pytest.mark.skipif(not PRESENT, reason="no absorber FMU in dist/")


# ---------------------------------------------------------------- presets
def test_the_examples_and_the_fmu_take_the_car_presets_from_one_table(tmp_path):
    """src/vehicle/presets.rs is the one table of car presets: build-fmu
    writes it to dist/vehicles.json, which the examples read, and the
    QuarterCar FMU's start values are its paper 002 car. A changed table
    changes the examples' car."""
    from fmpy import read_model_description
    start = {v.name: float(v.start) for v in read_model_description(str(cosim.fmu_file("QuarterCar"))).modelVariables
             if v.start is not None and v.name in ("m_s", "m_u", "k_s", "k_t", "c_t")}
    car = vehicles.quarter_car("002").info
    assert {k: car[k] for k in start} == start
    table = vehicles.presets()
    table["quarter_cars"]["002"]["m_s"] = 123.0
    (tmp_path / "vehicles.json").write_text(__import__("json").dumps(table))
    assert vehicles.quarter_car("002", dist=tmp_path).info["m_s"] == 123.0


# ---------------------------------------------------------------- road
@pytest.mark.parametrize("cls,speed_kmh", [("A", 20), ("B", 60), ("C", 90), ("D", 120)])
def test_road_psd_matches_iso_8608_within_10_percent(cls, speed_kmh):
    u, gq, h = road.kmh(speed_kmh), road.roughness(cls), 1e-3
    z = road.profile(gq, u, 200.0, h, seed=3)
    slope, level = road.psd_check(z, h, gq, u)
    assert slope == pytest.approx(-2.0, rel=0.10)
    assert level == pytest.approx(1.0, rel=0.10)


def test_road_level_is_wrong_by_the_known_factor_if_gq_is_doubled():
    # The level check must be able to fail: a profile for 2·G_q is 2× off.
    u, gq, h = road.kmh(60), road.roughness("C"), 1e-3
    _, level = road.psd_check(road.profile(2 * gq, u, 100.0, h, seed=1), h, gq, u)
    assert level == pytest.approx(2.0, rel=0.10)


def test_rear_wheel_delay_keeps_the_psd_and_delays_the_profile():
    u, gq, h = road.kmh(60), road.roughness("C"), 1e-3
    z = road.profile(gq, u, 100.0, h, seed=2)
    tau = 2.6 / u
    pade = road.delayed(z, tau, h, "pade")
    slope, level = road.psd_check(pade, h, gq, u)
    assert slope == pytest.approx(-2.0, rel=0.10) and level == pytest.approx(1.0, rel=0.10)
    exact = road.delayed(z, tau, h, "exact")
    k = int(round(tau / h))
    assert np.array_equal(exact[k:], z[:-k]) and not exact[:k].any()
    # The Padé all-pass tracks the exact delay at low frequency: profiles correlate.
    assert np.corrcoef(pade[k:], exact[k:])[0, 1] > 0.9


def test_road_is_reproducible_by_seed():
    a = road.profile(64e-6, 20.0, 5.0, 1e-3, seed=7)
    assert np.array_equal(a, road.profile(64e-6, 20.0, 5.0, 1e-3, seed=7))
    assert not np.array_equal(a, road.profile(64e-6, 20.0, 5.0, 1e-3, seed=8))


def test_road_example_prints_the_iso_check_and_plots(tmp_path, capsys):
    road.main(["--duration", "60", "--out", str(tmp_path)])
    lines = [l for l in capsys.readouterr().out.splitlines() if l.startswith("class")]
    assert len(lines) == 4
    for line in lines:
        slope = float(line.split("slope ")[1].split()[0])
        level = float(line.split("level ")[1].split()[0])
        assert abs(slope + 2) < 0.2 and abs(level - 1) < 0.1
    assert (tmp_path / "road_psd.png").stat().st_size > 10_000


# ---------------------------------------------------------------- master
def _finite_and_passive(s):
    assert all(np.isfinite(v) for v in s.values())
    assert s["P_mech_W"] > 0 and s["P_elec_W"] > 0   # the absorber takes power from the car
    assert s["E_elec_J"] <= s["E_mech_J"]            # and, from rest, never gives back more than it took


@pytest.mark.skipif("RackPinionEHSA" not in PRESENT, reason="RackPinionEHSA not built")
def test_cosimulation_matches_a_linear_reference():
    """Rack-pinion at 94 Ω is a damper c_eq plus an inerter m_eq (L/R ≪ h):
    the co-simulation must match the exact linear quarter car."""
    import quarter_car
    res = quarter_car.run("RackPinionEHSA", "002", "C", 60.0, 94.0, duration=6.0)
    ab = cosim.Absorber("RackPinionEHSA")
    G, eta, ke, kt, Ri = (ab.start(n) for n in ("G", "eta_g", "ke", "kt", "R_i"))
    m_eq = ab.get("m_eq")[0]
    ab.free()
    assert res.inertia[0] == pytest.approx(m_eq, rel=0.01)
    c_eq = G * G * ke * kt / (eta * (94.0 + Ri))
    ref_car = vehicles.quarter_car("002", passive_damping=c_eq)
    h = res.t[1] - res.t[0]  # the example's step (its SSP package's)
    Ad, _, Bz, Bzd = cosim.discretise(ref_car, h, [m_eq])
    z = res.z_r[:, 0]
    z_all = np.concatenate([[0.0], z])
    X, qd = np.zeros(4), np.empty(len(z))
    for k in range(len(z)):
        X = Ad @ X + Bz[:, 0] * 0.5 * (z_all[k] + z_all[k + 1]) + Bzd[:, 0] * (z_all[k + 1] - z_all[k]) / h
        qd[k] = X[2]
    sel = res.t >= 1.0
    acc_ref = np.sqrt(np.mean((np.diff(qd, prepend=0.0) / h)[sel] ** 2))
    s = res.summary()
    assert s["acc_rms_mps2"] == pytest.approx(acc_ref, rel=0.03)
    _finite_and_passive(s)


# ---------------------------------------------------------------- QuarterCar FMU
needs_car = pytest.mark.skipif(not (cosim.DIST / "QuarterCar.fmu").exists(), reason="QuarterCar.fmu not built")


@needs_car
@pytest.mark.parametrize("preset", ["002", "twizy", "focus"])
def test_the_quarter_car_fmu_is_the_python_vehicle_open_loop(preset):
    """The FMU against the exact ZOH vehicle of cosim.py (scipy's expm, a
    separate implementation) on its own generated road and a random force,
    with an absorber inertia in the mass matrix and the lagged estimate
    removed as the FMU documents: the states agree to 1e-10."""
    h, n, m_c, f_static = 1e-3, 3000, 60.0, -300.0
    veh = vehicles.quarter_car(preset)
    info = veh.info
    gq, u, seed = road.roughness("D"), road.kmh(80), 3
    car = cosim.Car({**{k: info[k] for k in ("m_s", "m_u", "k_s", "k_t", "c_t", "c_p")},
                     "G_q": gq, "speed": u, "road_seed": seed, "m_absorber": m_c, "F_static": f_static})
    force = f_static + 400.0 * np.random.default_rng(1).standard_normal(n)
    out = np.array([list(car.step(f, h)) for f in force])
    car.free()
    z = road.profile(gq, u, n * h, h, seed)
    Ad, Bf, Bz, Bzd = cosim.discretise(veh, h, [m_c])
    X, v, ref = np.zeros(4), [0.0, 0.0], np.empty((n, 5))
    for k in range(n):
        lagged = (v[-2] - v[-3]) / h if k >= 2 else 0.0
        f = 0.0 if k == 0 else force[k] - f_static - m_c * lagged
        X = Ad @ X + Bf[:, 0] * f + Bz[:, 0] * 0.5 * (z[k] + z[k + 1]) + Bzd[:, 0] * (z[k + 1] - z[k]) / h
        v.append(X[2] - X[3])
        ref[k] = [X[2] - X[3], X[0], X[1], X[2], X[3]]
    got = out[:, :5]  # v_piston, z_body, z_wheel, v_body, v_wheel
    scale = np.max(np.abs(ref), axis=0)
    assert np.max(np.abs(got - ref) / scale) < 1e-10
    assert np.max(np.abs(out[:, 5] - z[1:])) < 1e-15 * max(1.0, np.max(np.abs(z)))  # road.py's road
    assert np.max(np.abs(ref[:, 0])) > 0.05  # the road and the force moved it


@needs_car
@pytest.mark.skipif("RackPinionEHSA" not in PRESENT, reason="RackPinionEHSA not built")
def test_the_quarter_car_example_is_the_python_vehicle_closed_loop():
    """quarter_car.run (the FMU pair) and cosim.simulate (the Python vehicle)
    with the same coupling agree to 1e-9 of the RMS power: the rack-pinion's
    step is exact, so nothing in it amplifies the vehicles' 1e-13 difference."""
    import quarter_car
    res = quarter_car.run("RackPinionEHSA", "002", "C", 60.0, None, duration=3.0, h=1e-3, settle=0.5)
    ab = cosim.Absorber("RackPinionEHSA")
    z = road.profile(road.roughness("C"), road.kmh(60), 3.0, 1e-3, 0)
    ref = cosim.simulate(vehicles.quarter_car("002"), [ab], z[None, :], 1e-3, settle=0.5, coupling="jacobi")
    ab.free()
    p, p_ref = res.P_elec[:, 0], ref.P_elec[:, 0]
    assert np.max(np.abs(p - p_ref)) < 1e-9 * np.sqrt(np.mean(p_ref ** 2))
    assert res.inertia[0] == ref.inertia[0] and res.inertia[0] > 100  # the 119 kg inertia, carried by the car


# ---------------------------------------------------------------- examples
@needs_fmu
def test_quarter_car_example_writes_plots_and_sane_numbers(tmp_path, capsys):
    import quarter_car
    res = quarter_car.main(["--absorber", FIRST, "--duration", "2", "--out", str(tmp_path)])
    for name in ("timeseries", "force_velocity", "power_hist"):
        assert (tmp_path / f"quarter_car_{name}.png").stat().st_size > 10_000
    printed = capsys.readouterr().out
    assert "mean harvested power" in printed and "RMS body acceleration" in printed
    _finite_and_passive(res.summary())


@needs_fmu
def test_quarter_car_takes_a_load_callable():
    import quarter_car
    res = quarter_car.run(FIRST, duration=1.0, r_load=lambda t, qd, v: 10.0 if t < 0.5 else 100.0)
    assert set(np.unique(res.R_load)) == {10.0, 100.0}


@needs_fmu
def test_presets_for_twizy_and_focus_run():
    import quarter_car
    for preset in ("twizy", "focus"):
        _finite_and_passive(quarter_car.run(FIRST, preset, duration=1.5, settle=0.5).summary())


@needs_fmu
def test_sweep_runs_on_a_local_dask_cluster(tmp_path):
    import sweep
    df = sweep.main(["--absorbers", FIRST, "--classes", "A", "C", "--speeds", "50", "--loads", "30",
                     "--duration", "1.5", "--out", str(tmp_path)])
    table = pd.read_csv(tmp_path / "sweep.csv")
    assert len(table) == 2 and table.error.isna().all()
    assert np.isfinite(table.P_elec_W).all() and (table.P_elec_W > 0).all()
    p = table.set_index("road_class").P_elec_W
    # Same seeded road scaled by √G_q: power grows with roughness (×16 for a linear absorber).
    assert p["C"] > 4 * p["A"]
    assert (tmp_path / "sweep_heatmap.png").stat().st_size > 10_000
    assert len(df) == 2


@needs_fmu
def test_semi_active_example(tmp_path):
    import semi_active
    rows = semi_active.main(["--absorber", FIRST, "--duration", "1.5", "--fixed", "30", "100",
                             "--switch", "30", "300", "--out", str(tmp_path)])
    assert (tmp_path / "semi_active.png").stat().st_size > 10_000
    assert [r[1] for r in rows] == ["fixed", "fixed", "skyhook"]
    for _, _, s in rows:
        _finite_and_passive(s)
    assert 0 < rows[-1][2]["switch_fraction"] < 1    # the law really switches


@needs_fmu
def test_validation_report_lists_every_fmu(tmp_path):
    import validate_papers
    validate_papers.main(["--out", str(tmp_path)])
    text = (tmp_path / "report.md").read_text()
    for m in cosim.MODELS:
        assert (f"## {m}" in text) == (m in PRESENT and m in validate_papers.CHECKS)
    absent = [m for m in cosim.MODELS if m not in PRESENT]
    assert f"Not built: {', '.join(absent) or 'none'}." in text
    for png in tmp_path.glob("*.png"):
        assert png.stat().st_size > 10_000
    if "RackPinionEHSA" in PRESENT:
        row = next(l for l in text.splitlines() if l.startswith("| equivalent damping at 30 Ω"))
        assert abs(float(row.split("|")[4].strip(" %"))) < 2.0   # 5000 N·s/m, paper 001 Fig. 13
    # Each figure the model cannot reach names the test that asserts why, and that test exists.
    tests = Path(__file__).parent
    for row in (l for l in text.splitlines() if l.startswith("|") and "not reproducible" in l):
        assert "::test_" in row or "(same test)" in row, row
    for file, name in re.findall(r"(test_\w+\.py)::(test_\w+)", text):
        assert f"def {name}(" in (tests / file).read_text(), (file, name)


@pytest.mark.skipif(not {"BallScrewEHSA", "CableEHSA"} <= set(PRESENT), reason="BallScrewEHSA/CableEHSA not built")
def test_vehicle_study_small(tmp_path):
    import vehicle_study
    cells = vehicle_study.main(["--duration", "1.5", "--speeds", "60", "--out", str(tmp_path)])
    text = (tmp_path / "vehicle_study.md").read_text()
    assert "CD-EHSA power over BS-EHSA" in text and (tmp_path / "vehicle_study.png").exists()
    for cell in cells.values():
        assert np.isfinite(cell["P_scaled_W"]) and cell["P_scaled_W"] > 0
        if cell["P_direct_W"] is not None:   # scaling from class C is exact for these absorbers
            assert cell["P_direct_W"] == pytest.approx(cell["P_scaled_W"], rel=0.01)


def test_vehicle_study_says_not_built(tmp_path, monkeypatch):
    """Run as if no FMU were built (whatever dist/ holds), so it never skips."""
    import vehicle_study
    monkeypatch.setattr(cosim, "available", lambda dist=None: [])
    assert vehicle_study.main(["--out", str(tmp_path)]) is None
    text = (tmp_path / "vehicle_study.md").read_text()
    assert "BallScrewEHSA" in text and "CableEHSA" in text and "not built" in text, text


@pytest.mark.parametrize("absorber", PRESENT)
def test_every_absorber_drives_the_quarter_car(absorber):
    """From rest (quarter_car.ROAD_START: the pneumatic receiver at ambient)."""
    import quarter_car
    res = quarter_car.run(absorber, "002", "C", 60.0, None, duration=2.0, settle=0.5)
    s = res.summary()
    _finite_and_passive(s)
    assert 0.05 < s["acc_rms_mps2"] < 20 and s["v_peak_mps"] < 5   # a damped car, not a divergent loop
