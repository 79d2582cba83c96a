#!/usr/bin/env bash
# Every benchmark figure of docs/speed.md, in one go (not part of the test
# command: it takes a few minutes and its timings depend on the machine):
#   bash scripts/bench.sh
# builds the FMUs and the PythonFMU peer, times the inner loop with the
# ehsa-bench host and splits the force error into integration and
# co-simulation parts (bench/results.json), counts instructions under
# callgrind for the sine and the road input (bench/instructions.json), times
# both through fmpy (bench/fmpy_results.json), measures what Model Exchange
# costs on the coupled pairs (bench/me_cost.json) and prints the tables of
# docs/speed.md.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-.venv/bin/python}
cargo run --release -q -p build-fmu
"$(dirname "$PY")/pythonfmu" build -f bench/peer/RackPinionPythonFMU.py -d dist/peer >/dev/null
cargo run --release -q -p ehsa-bench -- --runs 9
bash scripts/callgrind.sh 2000
"$PY" bench/fmpy_bench.py
"$PY" bench/me_cost.py
"$PY" bench/table.py
