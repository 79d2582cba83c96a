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
needs_car = pytest.mark.skipif(not (cosim.DIST / "QuarterCar.fmu").exists(), reason="QuarterCar.fmu not built")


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
#: The strict ISO 8608 check: the PSD fitted over the standard's band
#: 0.011–2.83 cycles/m (road.psd_check), the mean over several seeds: for
#: road.py's port 4 seeds of 10 km sampled every 0.1 m, for the FMU's own
#: road 6 seeds of 2 km every 0.125 m (its z_r at 100 m/s in steps of 1.25 ms).
SEEDS, LENGTH, DS = 4, 10_000.0, 0.1
FMU_SEEDS, FMU_LENGTH, FMU_DS = 6, 2_000.0, 0.125
LEVEL_TOL, SLOPE_TOL, POWER_TOL = 0.05, 0.1, 0.05


def iso_check(gq, w, profiles, ds=DS):
    """(slope, level, power) of road.psd_check against G_d(n0) = gq and
    waviness w: the mean over `profiles`, each sampled every ds [m]."""
    return tuple(np.mean([road.psd_check(z, ds, gq, w) for z in profiles], axis=0))


def port_roads(speed_kmh, made_with, first_seed=0, delay=None):
    """SEEDS roads of road.py made with made_with = (G_d(n0), waviness) from
    seed first_seed on, LENGTH each, as a car at speed_kmh samples them
    every DS (road.profile); delay: wheelbase [m] of a Padé-delayed rear
    track."""
    u = road.kmh(speed_kmh)
    for seed in range(first_seed, first_seed + SEEDS):
        z = road.profile(made_with[0], u, LENGTH / u, DS / u, seed, made_with[1])
        yield z if delay is None else road.delayed(z, delay / u, DS / u)


def fmu_roads(made_with, first_seed=0):
    """FMU_SEEDS roads the QuarterCar FMU generates with made_with =
    (G_q, waviness): its z_r after initialisation and at each step's end,
    FMU_LENGTH at 100 m/s sampled every FMU_DS."""
    speed = 100.0
    for seed in range(first_seed, first_seed + FMU_SEEDS):
        car = cosim.Instance(cosim.DIST / "QuarterCar.fmu", {"G_q": made_with[0], "waviness": made_with[1],
                             "speed": speed, "road_seed": seed}, ("F_absorber",), ("z_r",), "car")
        z = [car.last[0]] + [car._step((0.0,), FMU_DS / speed)[0] for _ in range(int(round(FMU_LENGTH / FMU_DS)))]
        car.free()
        yield np.array(z)


def meets_iso(slope, level, power, w=2.0):
    return abs(slope + w) <= SLOPE_TOL and abs(level - 1) <= LEVEL_TOL and abs(power - 1) <= POWER_TOL


@pytest.mark.parametrize("cls,speed_kmh,w,first_seed", [("A", 36, 2.0, 0), ("B", 60, 2.0, 4), ("C", 90, 2.0, 8),
                                                        ("D", 120, 2.5, 12), ("C", 60, 1.5, 16)])
def test_road_psd_meets_iso_8608_level_within_5_percent_and_slope_within_0_1(cls, speed_kmh, w, first_seed):
    """road.py's port: level G_d(n0), slope −w and power ∫G_d dn over
    0.011–2.83 cycles/m."""
    gq = road.roughness(cls)
    slope, level, power = iso_check(gq, w, port_roads(speed_kmh, (gq, w), first_seed))
    print(f"class {cls}, w = {w}, {speed_kmh} km/h: slope {slope:.4f} (ISO {-w}), level {level:.4f}, power {power:.4f} x ISO")
    assert meets_iso(slope, level, power, w), (slope, level, power)


def test_the_iso_check_fails_a_road_of_1_2_times_the_level_or_another_waviness():
    """The check can fail: a road made with 1.2·G_d(n0), or with w = 2.3,
    does not pass as G_d(n0) and w = 2."""
    gq = road.roughness("C")
    slope, level, power = iso_check(gq, 2.0, port_roads(60, (1.2 * gq, 2.0)))  # measured level 1.1942
    assert level == pytest.approx(1.2, abs=0.012) and not meets_iso(slope, level, power), (slope, level, power)
    slope, level, power = iso_check(gq, 2.0, port_roads(60, (gq, 2.3)))  # measured slope -2.2965
    assert slope == pytest.approx(-2.3, abs=0.007) and not meets_iso(slope, level, power), (slope, level, power)


@needs_car
@pytest.mark.parametrize("cls,w,first_seed", [("C", 2.0, 0), ("A", 1.5, 6)])
def test_the_quarter_car_fmu_road_meets_iso_8608(cls, w, first_seed):
    """The FMU's own z_r, 6 seeds of 2 km: level within 5 %, slope within 0.1
    of −w, power within 5 %; and the same check fails the FMU's road made
    with 1.2·G_q (its power: a level 1.2 times the class's is caught)."""
    gq = road.roughness(cls)
    slope, level, power = iso_check(gq, w, fmu_roads((gq, w), first_seed), FMU_DS)
    print(f"FMU class {cls}, w = {w}: slope {slope:.4f} (ISO {-w}), level {level:.4f}, power {power:.4f} x ISO")
    assert meets_iso(slope, level, power, w), (slope, level, power)
    if cls == "C":
        slope, level, power = iso_check(gq, w, fmu_roads((1.2 * gq, w), first_seed), FMU_DS)
        print(f"FMU made with 1.2 G_q: slope {slope:.4f}, level {level:.4f}, power {power:.4f} x ISO")
        assert level > 1 + LEVEL_TOL and not meets_iso(slope, level, power, w), (slope, level, power)


def test_the_profile_variance_is_the_psd_integral_over_the_band():
    """Σ A_k²/2 of the cosines, and the variance of 40 km of samples, against
    ISO's ∫ G_d dn over the band."""
    for w in (1.5, 2.0, 3.0):
        closed = road.iso_band_power(road.N_LO, road.N_HI, 256e-6, w)
        assert road.Profile(256e-6, w, 5).variance() == pytest.approx(closed, rel=2.2e-3)  # measured at most -1.09e-3
    s = DS * np.arange(int(LENGTH / DS))
    measured = np.mean([np.var(road.Profile(256e-6, 2.0, seed).at(s)) for seed in range(SEEDS)])
    assert measured == pytest.approx(road.iso_band_power(road.N_LO, road.N_HI, 256e-6), rel=1.6e-2)  # measured +0.80 %


def test_rear_wheel_delay_keeps_the_psd_and_delays_the_profile():
    """The rear track is the front's a wheelbase later: exactly (the profile
    at s − wheelbase) or through eq. (31)'s Padé all-pass, which keeps the
    PSD and follows the exact delay at low frequency."""
    u, gq, h, wheelbase = road.kmh(60), road.roughness("C"), 1e-3, 2.5
    slope, level, power = iso_check(gq, 2.0, port_roads(60, (gq, 2.0), delay=wheelbase))
    assert meets_iso(slope, level, power), (slope, level, power)
    exact = road.vehicle_inputs(gq, u, 100.0, h, wheelbase, seed=2, delay="exact")
    pade = road.vehicle_inputs(gq, u, 100.0, h, wheelbase, seed=2, delay="pade")
    assert np.array_equal(exact[:2], pade[:2])
    k = int(round(wheelbase / (u * h)))  # 150 samples: the rear is where the front was
    assert np.max(np.abs(exact[2:, k:] - exact[:2, :-k])) < 1e-12
    assert np.corrcoef(pade[2, k:], exact[2, k:])[0, 1] > 0.9
    assert not np.allclose(exact[0], exact[1], atol=1e-3)  # the left and right tracks are other roads


def test_road_is_reproducible_by_seed():
    a = road.profile(64e-6, 20.0, 5.0, 1e-3, seed=7)
    assert np.array_equal(a, road.profile(64e-6, 20.0, 5.0, 1e-3, seed=7))
    assert not np.array_equal(a, road.profile(64e-6, 20.0, 5.0, 1e-3, seed=8))


def test_road_example_prints_the_iso_check_and_plots(tmp_path, capsys):
    road.main(["--duration", "60", "--out", str(tmp_path)])
    lines = [l for l in capsys.readouterr().out.splitlines() if l.startswith("class")]
    assert len(lines) == 4
    for line in lines:  # 1 km of each class: measured at most 0.041 in slope, 0.066 in level
        slope = float(line.split("slope ")[1].split()[0])
        level = float(line.split("level ")[1].split()[0])
        assert abs(slope + 2) < 0.082 and abs(level - 1) < 0.1
    assert (tmp_path / "road_psd.png").stat().st_size > 10_000


# ---------------------------------------------------------------- master
def _finite_and_passive(s):
    assert all(np.isfinite(v) for v in s.values())
    assert s["P_mech_W"] > 0 and s["P_elec_W"] > 0   # the absorber takes power from the car
    assert s["E_elec_J"] <= s["E_mech_J"]            # and, from rest, never gives back more than it took


@pytest.mark.skipif("RackPinionEHSA" not in PRESENT, reason="RackPinionEHSA not built")
def test_cosimulation_matches_a_linear_reference():
    """Rack-pinion at 94 Ω is a damper c_eq plus an inerter m_eq (L/R ≪ h):
    the co-simulation (the car carrying the absorber's m_eq) must match the
    exact linear quarter car with both, on road.py's road."""
    import quarter_car
    res = quarter_car.run("RackPinionEHSA", "002", "C", 60.0, 94.0, duration=6.0)
    ab = cosim.Absorber("RackPinionEHSA")
    G, eta, ke, kt, Ri = (ab.start(n) for n in ("G", "eta_g", "ke", "kt", "R_i"))
    m_eq = ab.get("m_eq")[0]
    ab.free()
    assert res.inertia[0] == m_eq and m_eq > 100
    c_eq = G * G * ke * kt / (eta * (94.0 + Ri))
    ref_car = vehicles.quarter_car("002", passive_damping=c_eq)
    h = res.t[1] - res.t[0]  # the example's step (its SSP package's)
    Ad, _, Bz, Bzd = cosim.discretise(ref_car, h, [m_eq])
    z_all = road.profile(road.roughness("C"), road.kmh(60), 6.0, h, 0)
    z = z_all[1:]
    X, qd = cosim.at_rest_on(ref_car, z_all[:1]), np.empty(len(z))
    for k in range(len(z)):
        X = Ad @ X + Bz[:, 0] * 0.5 * (z_all[k] + z_all[k + 1]) + Bzd[:, 0] * (z_all[k + 1] - z_all[k]) / h
        qd[k] = X[2]
    sel = res.t >= 1.0
    acc_ref = np.sqrt(np.mean((np.diff(qd, prepend=0.0) / h)[sel] ** 2))
    s = res.summary()
    assert s["acc_rms_mps2"] == pytest.approx(acc_ref, rel=3.1e-3)  # measured -0.154 %
    _finite_and_passive(s)


# ---------------------------------------------------------------- QuarterCar FMU


@needs_car
@pytest.mark.parametrize("preset", ["002", "twizy", "focus"])
def test_the_quarter_car_fmu_is_the_python_vehicle_open_loop(preset):
    """The FMU against the exact ZOH vehicle of cosim.py (scipy's expm, a
    separate implementation) on road.py's road and a random force, with an
    absorber inertia in the mass matrix and a preload: the states agree to
    1e-10."""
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
    X, ref = cosim.at_rest_on(veh, [z[0]]), np.empty((n, 5))
    for k in range(n):
        f = 0.0 if k == 0 else force[k] - f_static  # the first step takes the absorber at rest
        X = Ad @ X + Bf[:, 0] * f + Bz[:, 0] * 0.5 * (z[k] + z[k + 1]) + Bzd[:, 0] * (z[k + 1] - z[k]) / h
        ref[k] = [X[2] - X[3], X[0], X[1], X[2], X[3]]
    got = out[:, :5]  # v_piston, z_body, z_wheel, v_body, v_wheel
    scale = np.max(np.abs(ref), axis=0)
    assert np.max(np.abs(got - ref) / scale) < 1e-10
    assert np.max(np.abs(out[:, 5] - z[1:])) < 1e-15 * max(1.0, np.max(np.abs(z)))  # road.py's road
    assert np.max(np.abs(ref[:, 0])) > 0.05  # the road and the force moved it


@needs_car
@pytest.mark.parametrize("cls,speed_kmh,w,seed,h,seconds", [("C", 60, 2.0, 0, 1e-3, 10.0), ("D", 80, 2.5, 3, 1e-4, 2.0),
                                                         ("A", 108, 1.5, 12345, 2e-3, 40.0), ("E", 50, 3.0, 2 ** 40, 1e-3, 10.0)])
def test_the_quarter_car_fmu_road_is_road_py(cls, speed_kmh, w, seed, h, seconds):
    """The FMU's generated z_r (at initialisation and at the end of each
    step) is road.py's profile: the two differ by no more than one rounding
    of each cosine's frequency, over the distance driven, and of each cosine
    (the FMU's exp, pow and cos are libm's, road.py's the C library's)."""
    gq, u = road.roughness(cls), road.kmh(speed_kmh)
    car = cosim.Car({"G_q": gq, "waviness": w, "speed": u, "road_seed": seed})
    n = int(round(seconds / h))
    fmu = np.concatenate([[car.get("z_r")[0]], [car.step(0.0, h)[5] for _ in range(n)]])
    car.free()
    z = road.profile(gq, u, seconds, h, seed, w)
    p = road.Profile(gq, w, seed)
    s = u * road.on_grid(h * np.arange(n + 1))
    eps = np.finfo(float).eps
    one_rounding = eps * (s * np.sum(2 * np.pi * p.n * p.amplitude) + np.sum(p.amplitude))
    err = np.abs(fmu - z)
    print(f"class {cls}, w = {w}, {u * seconds:.0f} m: max |z_FMU - z_road.py| = {err.max():.3g} m "
          f"({err.max() / np.abs(z).max():.3g} of the peak, {np.max(err / one_rounding):.3f} of one rounding)")
    assert np.all(err <= one_rounding)
    assert np.std(z) == pytest.approx(np.sqrt(p.variance()), rel=0.5)  # a road of this roughness was compared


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


@pytest.mark.parametrize("identifier", ["CableEHSA", "PneumaticEHSA"])
def test_the_coupling_error_shrinks_in_proportion_to_the_step(identifier):
    """docs/models/quarter_car.md §6 (examples/coupling_study.py), on the two
    absorbers whose coupling errors are largest, 2 s: Jacobi at 0.2, 0.1 and
    0.05 ms against Gauss–Seidel at 10 µs. The errors of the mean harvested
    power and of the RMS body acceleration shrink at each halving of the
    step, by a factor between 1.5 and 2.5 (first order; measured 1.87 to 2.40):
    the road is the same at every step, so the study converges."""
    if identifier not in PRESENT:
        pytest.skip(f"{identifier} not built")
    import coupling_study
    steps = (2e-4, 1e-4, 5e-5)
    r = coupling_study.study(identifier, seconds=2.0, steps=steps)
    for quantity in ("P_elec", "acc_rms"):
        errors = [abs(r[h][quantity]) for h in steps]
        ratios = [a / b for a, b in zip(errors, errors[1:])]
        print(identifier, quantity, [f"{e:.3g}" for e in errors], [f"{q:.3f}" for q in ratios])
        assert all(1.5 < q < 2.5 for q in ratios), (quantity, errors)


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
        assert abs(float(row.split("|")[4].strip(" %"))) < 1.0   # 5000 N·s/m, paper 001 Fig. 13: the report's -0.5 %
    # Each figure the model cannot reach names the test that asserts why, and that test exists.
    tests = Path(__file__).parent
    for row in (l for l in text.splitlines() if l.startswith("|") and "not reproducible" in l):
        assert "::test_" in row or "(same test)" in row, row
    for file, name in re.findall(r"(test_\w+\.py)::(test_\w+)", text):
        assert f"def {name}(" in (tests / file).read_text(), (file, name)


@pytest.mark.skipif(not {"BallScrewEHSA", "CableEHSA"} <= set(PRESENT), reason="BallScrewEHSA/CableEHSA not built")
def test_vehicle_study_small(tmp_path):
    import vehicle_study
    cells = vehicle_study.main(["--duration", "1.5", "--speeds", "60", "--no-coupling", "--out", str(tmp_path)])
    text = (tmp_path / "vehicle_study.md").read_text()
    assert "CD-EHSA power over BS-EHSA" in text and (tmp_path / "vehicle_study.png").exists()
    for cell in cells.values():
        assert np.isfinite(cell["P_scaled_W"]) and cell["P_scaled_W"] > 0
        assert np.isfinite(cell["P_quarter_W"]) and cell["P_quarter_W"] > 0
        if cell["P_direct_W"] is not None:   # scaling from class C is exact for these absorbers
            assert cell["P_direct_W"] == pytest.approx(cell["P_scaled_W"], rel=5e-10)  # measured at most 2.2e-10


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
