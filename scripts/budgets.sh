#!/usr/bin/env bash
# Instruction budgets (docs/speed.md, "Budgets"), after build-fmu: every
# absorber FMU of dist/ (FMI 2.0) and dist/fmi3 under callgrind, checked
# against bench/budgets.json; with --record, the figures written there and
# the speed tables of README.md and docs/speed.md rewritten from them.
#   bash scripts/budgets.sh [--record]
# The test command checks them in `cargo test` (bench/tests/budgets.rs).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo run --release -q -p ehsa-bench -- budget "$@"
