"""The README's Python examples run as written (from the repository's
root, as a reader runs them) and print what they say: the fmpy
co-simulation its mean power, the Model Exchange pair its harvested power,
steps and events."""
import re
import subprocess
import sys

import pytest

from support import DIST, ROOT

BLOCKS = re.findall(r"```python\n(.*?)```", ROOT.joinpath("README.md").read_text(), re.S)


def test_the_readme_has_an_fmpy_and_a_model_exchange_example():
    assert len(BLOCKS) == 2 and "simulate_fmu" in BLOCKS[0] and "me_host" in BLOCKS[1]
    assert all(len(b.strip().splitlines()) <= 10 for b in BLOCKS)


@pytest.mark.parametrize("block,printed", [(0, r"^[0-9.e+-]+ W mean harvested$"),
                                           (1, r"^[0-9]+\.[0-9]{2} W harvested, [0-9]+ steps, [0-9]+ events$")],
                         ids=["fmpy", "model-exchange"])
def test_the_example_runs_and_prints_its_figure(block, printed):
    code = BLOCKS[block].replace('"dist/', f'"{DIST.as_posix()}/')
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    lines = r.stdout.strip().splitlines()
    assert lines and re.match(printed, lines[-1]), r.stdout[-2000:]
    assert float(lines[-1].split()[0]) > 1.0  # watts harvested, not a failed run's zero
