#!/usr/bin/env bash
# Adding an absorber is its file, its module line and its registry line. The
# test-only sixth absorber (src/absorber/viscous.rs, feature sixth-model) is
# registered that way and nowhere else; this builds it as an FMU and shows
# that build-fmu, the Rust tests, the bench's floor, the Python tests and
# the examples all pick it up. Called by scripts/test.sh (after the venv
# and `cargo test`, whose compiled dependencies it reuses).
set -euo pipefail
cd "$(dirname "$0")/.."
# Its FMUs go to their own folder; dist/ stays as the main build left it.
# (The library in target/fmu/linux64/ and target/release/build-fmu are rebuilt with
# the feature: the next build-fmu run relinks them, and scripts/test.sh runs
# a copy of the main build-fmu.)
OUT="$PWD/target/sixth/dist"

echo "-- build-fmu with the sixth model (host platform)"
cargo run --release -q -p build-fmu --features sixth-model -- --host-only --out "$OUT"
test -f "$OUT/ViscousTestEHSA.fmu" || { echo "no ViscousTestEHSA.fmu in $OUT" >&2; exit 1; }

echo "-- Rust: the registry serves it; the state table holds for it; the bench has its floor"
# One build of the library with the feature serves both packages (the bench's floor test is in its binary).
# The sixth model is never packaged in dist/ nor documented in docs/speed.md, so it has no instruction
# budgets and no row in the integration-error table: the checks of those two files are skipped.
cargo test --release -q -p ehsa -p ehsa-bench --features ehsa/sixth-model --test sixth_model --test state_table --test state_table3 --bins \
  -- --skip the_budget_file_covers_every_case --skip the_integration_error_of_every_scenario_is_below_1e_3_and_documented

echo "-- Python: the tests over every FMU in dist, and the examples"
export EHSA_DIST="$OUT"
.venv/bin/python -m pytest -q -k ViscousTestEHSA tests/python/test_smoke.py tests/python/test_fmi_features.py tests/python/test_misuse.py
.venv/bin/python -m pytest -q tests/python/check_sixth_model.py
