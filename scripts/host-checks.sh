#!/usr/bin/env bash
# The checks of the host platform's FMUs that run beside the cross tests
# (scripts/test.sh starts both at once: these are Python on two workers and
# valgrind, the cross tests mostly compilation and emulators): the
# cross-check references on linux64, the Python tests (fmpy, libcosim,
# fmutool) and valgrind memcheck. After `cargo test`, whose Rust importer
# runs the Python tests read.
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== cross-check references on linux64"
CROSS_CHECK_TOL=0 bash scripts/cross-check.sh check linux64

echo "== pytest"
# Where `cargo test` left the Rust importer's runs (honours CARGO_TARGET_DIR);
# with this set, test_libcosim.py fails rather than skips if they are missing.
TARGET_DIR=$(cargo metadata --format-version 1 --no-deps | .venv/bin/python -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')
export EHSA_IMPORTER_RUNS="$TARGET_DIR/tmp/importer-runs"
# Every test is expected to run here: a skipped one fails the run (conftest.py).
# On two workers, each file's tests on one (their results shared within a file).
EHSA_NO_SKIPS=1 .venv/bin/python -m pytest -q -n 2 --dist loadfile --durations=15 tests/python

echo "== valgrind memcheck (scripts/valgrind.sh)"
bash scripts/valgrind.sh
