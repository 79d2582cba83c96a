#!/usr/bin/env bash
# The one test command (README, .ci/run): installs what the tests need,
# builds every FMU for every platform, then runs the Rust tests (incl. the
# fmi-crate importer and a bounded ABI fuzz run), the same tests and C hosts
# for win64 under wine and aarch64 Linux under qemu, the cross-check
# references, the Python tests (fmpy, libcosim, fmutool) and valgrind
# memcheck over a full FMI cycle of every FMU.
set -euo pipefail
cd "$(dirname "$0")/.."

# It always runs everything: an argument that narrowed the run (a pytest -k,
# say) would still end in success. docs/tests.md shows how to run a part.
if [ $# -ne 0 ]; then
  echo "scripts/test.sh takes no arguments (got: $*); to run a part, see docs/tests.md" >&2
  exit 2
fi

# The cross toolchains (mingw, wine, qemu, aarch64 gcc, Debian's Rust with
# std sources) and libclang, which fmi-sys's bindgen needs for the Rust
# tests (a dev-dependency: the FMU build itself does not need it).
bash scripts/cross-toolchains.sh

echo "== python venv (.venv) from requirements-test.txt"
if [ ! -x .venv/bin/python ]; then python3 -m venv .venv; fi
.venv/bin/python -m pip install -q --disable-pip-version-check -r requirements-test.txt

echo "== building every FMU, every platform"
cargo run --release -q -p build-fmu -- --require-all

echo "== cargo fmt --check; clippy (every target; unsafe blocks documented; no platform libm, clippy.toml)"
cargo fmt --all --check
cargo clippy -q --workspace --all-targets --release -- -D warnings -W clippy::undocumented_unsafe_blocks -W unsafe_op_in_unsafe_fn

echo "== cargo test"
# Without the FMUs' whole-program LTO (see scripts/cross-test.sh): the
# packaged libraries are build-fmu's, and the results are the same bits.
CARGO_PROFILE_RELEASE_LTO=false CARGO_PROFILE_RELEASE_CODEGEN_UNITS=16 cargo test --workspace --release -q

echo "== a sixth absorber needs its file and its registry line only (scripts/sixth-model.sh)"
bash scripts/sixth-model.sh

echo "== win64 under wine, aarch64 Linux under qemu (scripts/cross-test.sh)"
bash scripts/cross-test.sh

echo "== cross-check references on linux64"
CROSS_CHECK_TOL=0 bash scripts/cross-check.sh check linux64

echo "== pytest"
# Where `cargo test` left the Rust importer's runs (honours CARGO_TARGET_DIR);
# with this set, test_libcosim.py fails rather than skips if they are missing.
TARGET_DIR=$(cargo metadata --format-version 1 --no-deps | .venv/bin/python -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')
export EHSA_IMPORTER_RUNS="$TARGET_DIR/tmp/importer-runs"
# Every test is expected to run here: a skipped one fails the run (conftest.py).
EHSA_NO_SKIPS=1 .venv/bin/python -m pytest -q tests/python

echo "== valgrind memcheck (scripts/valgrind.sh)"
bash scripts/valgrind.sh
