"""Held-out figures: each calibrated absorber fitted again on part of the
published figures its defaults were calibrated to (examples/heldout.py,
through the FMU with start values) predicts the others. The tolerance of
each prediction is twice its measured error (validation/report.md, section
"Held-out predictions"); the fitted figures are met as closely as the split
allows."""
import functools
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "examples"))
import cosim  # noqa: E402
import heldout  # noqa: E402


@functools.cache
def split(model: str) -> heldout.Heldout:
    return heldout.SPLITS[model]()


def needs(model: str):
    return pytest.mark.skipif(model not in cosim.available(), reason=f"{model} not built")


@needs("CableEHSA")
def test_cable_efficiency_from_table_2_at_2_and_10_ohm_predicts_25_and_100_ohm():
    """One parameter, η, on two rows: the two residuals are ±0.15 %, the
    rows' own spread (their per-row η 0.8024 and 0.8047)."""
    h = split("CableEHSA")
    fitted, (r25, r100) = [f.error for f in h.calibration], h.predicted
    print(f"eta {h.parameters['eta']:.5f}; fitted {fitted}; predicted 25 Ω {r25.error:+.4%}, 100 Ω {r100.error:+.4%}")
    assert max(map(abs, fitted)) < 2.9e-3  # measured ±1.48e-3
    assert abs(r25.error) < 3.0e-3  # measured +1.51e-3
    assert abs(r100.error) < 8.9e-3  # measured -4.46e-3


@needs("RackPinionEHSA")
def test_rack_pinion_from_30_and_42_ohm_predicts_both_figures_at_94_ohm():
    """G and η_g meet Fig. 13 at 30 Ω and Fig. 14 at 42 Ω exactly; at 94 Ω
    the damping is predicted within 1.1 % and the peak power within 4.2 %
    (the shipped defaults, fitted to all four, spread the misfit: +0.6 %
    and −2.2 % there)."""
    h = split("RackPinionEHSA")
    (c94, p94) = h.predicted
    print(f"G {h.parameters['G']:.1f} rad/m, eta_g {h.parameters['eta_g']:.4f}; "
          f"predicted c_eq(94) {c94.error:+.4%}, peak power(94) {p94.error:+.4%}")
    assert max(abs(f.error) for f in h.calibration) < 1e-10  # the iteration's: measured 3e-16
    assert abs(c94.error) < 2.1e-2  # measured +1.06e-2
    assert abs(p94.error) < 8.4e-2  # measured -4.24e-2


@needs("HydraulicEHSA")
def test_hydraulic_from_six_figures_predicts_the_100_ohm_extension_peaks():
    """Six parameters on six figures (1.655 Hz, the uniform 0.19 m/s power,
    the 10 Ω peaks at 0.62 and 0.23 Hz), met exactly; the 100 Ω peaks are
    predicted within 0.1 % and 0.4 %. The fit stays near the quasi-static
    solution of the same figures, its start."""
    h = split("HydraulicEHSA")
    p062, p023 = h.predicted
    start = heldout.hydraulic_quasi_static()
    moved = {k: h.parameters[k] / start[k] - 1 for k in start}
    print("from the quasi-static start:", ", ".join(f"{k} {m:+.2e}" for k, m in moved.items()),
          f"; predicted 0.62 Hz {p062.error:+.4%}, 0.23 Hz {p023.error:+.4%}")
    assert max(abs(f.error) for f in h.calibration) < 1e-10  # the fit's tolerance: measured 3.6e-12
    assert max(map(abs, moved.values())) < 3.4e-2  # measured at most 1.73e-2 (C_v2)
    assert abs(p062.error) < 2.0e-3  # measured +1.02e-3
    assert abs(p023.error) < 7.6e-3  # measured +3.82e-3
