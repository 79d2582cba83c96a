"""Independent importers: libcosim (C++ master on FMI Library) and the Rust
`fmi` crate (its run is written by `cargo test`) give the same outputs as
fmpy for the same sinusoidal run, to 1e-9 relative; FMI Library logs no
warning or error about our model descriptions. The run drives and reads
each FMU's own variables (support.Interface): an absorber's v -> F, P_elec,
the quarter car's F_absorber -> v_piston, travel."""
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from support import DIST, ROOT, Sim, sinusoid

FMUS = sorted(DIST.glob("*.fmu"))
STEPS = 500
H = 1e-3
RUST_RUNS = Path(os.environ.get("EHSA_IMPORTER_RUNS", ROOT / "target" / "tmp" / "importer-runs"))


def fmpy_run(identifier):
    v, _, _ = sinusoid(0.01, 2.0)
    sim = Sim(identifier)
    io = sim.io
    out = []
    for k in range(STEPS):
        sim.slave.setReal([sim.vr[io.drive]], [io.drive_scale * v(k * H)])
        sim.slave.doStep(k * H, H)
        out.append(sim.get(*io.outputs[:2]))
    return np.array(out)


def libcosim_run(fmu):
    r = subprocess.run([sys.executable, str(Path(__file__).with_name("libcosim_run.py")), str(fmu), str(STEPS)],
                       capture_output=True, text=True, cwd=Path(__file__).parent, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    result = next(line for line in r.stdout.splitlines() if line.startswith("RESULT "))
    log = [line for line in (r.stdout + r.stderr).splitlines() if not line.startswith("RESULT ")]
    return np.array([[float.fromhex(x) for x in row] for row in json.loads(result[7:])]), log


def rel_diff(a, b):
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


@pytest.mark.parametrize("fmu", FMUS, ids=lambda p: p.stem)
def test_libcosim_matches_fmpy_and_fmi_library_does_not_complain(fmu):
    expected = fmpy_run(fmu.stem)
    got, log = libcosim_run(fmu)
    assert got.shape == expected.shape
    assert rel_diff(got, expected) <= 1e-9
    complaints = [line for line in log if re.search(r"\[(warning|error|fatal)\]|WARNING|ERROR", line, re.I)]
    assert complaints == [], complaints
    assert any("FMI Library" in line for line in log), "the log level must show FMI Library's messages"


@pytest.mark.parametrize("fmu", FMUS, ids=lambda p: p.stem)
def test_the_rust_fmi_crate_run_matches_fmpy(fmu):
    path = RUST_RUNS / f"{fmu.stem}.txt"
    if not path.exists():
        assert "EHSA_IMPORTER_RUNS" not in os.environ, f"{path} missing although scripts/test.sh ran cargo test first"
        pytest.skip(f"{path} missing: `cargo test --release -p ehsa-importers --test rust_importer` writes it (scripts/test.sh runs it first)")
    assert path.stat().st_mtime >= fmu.stat().st_mtime, "the Rust importer run is older than the FMU: rerun cargo test"
    rust = np.loadtxt(path)
    expected = fmpy_run(fmu.stem)
    assert rust.shape == expected.shape
    assert rel_diff(rust, expected) <= 1e-9
