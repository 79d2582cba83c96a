#!/usr/bin/env bash
# The one test command (README, .ci/run): installs what the tests need and
# builds every FMU for every platform; then, beside one another, the cross
# tests (scripts/cross-test.sh: the Rust tests and C hosts for win64 under
# wine and aarch64 Linux under qemu) and the host's steps: fmt and clippy,
# the Rust tests (incl. the fmi-crate importer and a bounded ABI fuzz run),
# the sixth-model check and the host checks (scripts/host-checks.sh: the
# cross-check references, the Python tests with fmpy, libcosim and fmutool,
# valgrind memcheck over a full FMI cycle of every FMU); last, the vehicles'
# road on every platform against linux64's (scripts/road-bits.sh).
set -euo pipefail
cd "$(dirname "$0")/.."

# Each part says when it starts (seconds since this script began), so that
# a run's log shows where the time goes.
section() { echo "== [${SECONDS} s] $*"; }

# It always runs everything: an argument that narrowed the run (a pytest -k,
# say) would still end in success. docs/tests.md shows how to run a part.
if [ $# -ne 0 ]; then
  echo "scripts/test.sh takes no arguments (got: $*); to run a part, see docs/tests.md" >&2
  exit 2
fi

# The cross toolchains (mingw, wine, qemu, aarch64 gcc, Debian's Rust with
# std sources) and libclang, which fmi-sys's bindgen needs for the Rust
# tests of importers/ (a dev-dependency: the FMU build does not need it).
section "cross toolchains and libclang (scripts/cross-toolchains.sh)"
bash scripts/cross-toolchains.sh

section "python venv (.venv) from requirements-test.txt"
if [ ! -x .venv/bin/python ]; then python3 -m venv .venv; fi
.venv/bin/python -m pip install -q --disable-pip-version-check -r requirements-test.txt

section "building every FMU, every platform"
cargo run --release -q -p build-fmu -- --require-all
# The build-fmu of this build, kept aside: the sixth-model check rebuilds
# target/release/build-fmu with its feature. The steps below run this copy.
TARGET_DIR=$(cargo metadata --format-version 1 --no-deps | .venv/bin/python -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')
mkdir -p "$TARGET_DIR/tmp"
cp "$TARGET_DIR/release/build-fmu" "$TARGET_DIR/tmp/build-fmu"
export EHSA_BUILD_FMU="$TARGET_DIR/tmp/build-fmu"

# The cross tests (scripts/cross-test.sh: their own compilation, in each
# platform's library folder, then wine and qemu) run beside everything
# below, from here on: the native steps leave a core idle in their
# single-threaded links, tests and Python, the cross tests while they wait
# on an emulator.
# Their output is kept and shown when they end.
CROSS_LOG="$TARGET_DIR/cross-test.log"
section "the cross tests start, beside the steps below"
# In a process group of their own (job control on for this one job), so
# that an early exit stops them all, emulators and builds included.
set -m
(
  status=0
  bash scripts/cross-test.sh || status=$?
  section "cross tests ended (exit $status)"
  exit "$status"
) >"$CROSS_LOG" 2>&1 &
cross=$!
set +m
trap 'kill -- -"$cross" 2>/dev/null || true' EXIT

# Everything is built with the one release profile of Cargo.toml, so the
# dependencies build-fmu compiled for itself serve clippy and the tests.

section "cargo fmt --check; clippy (every target; unsafe blocks documented; no platform libm, clippy.toml)"
cargo fmt --all --check
cargo clippy -q --workspace --all-targets --release -- -D warnings -W clippy::undocumented_unsafe_blocks -W unsafe_op_in_unsafe_fn

section "cargo test"
cargo test --workspace --release -q

section "a sixth absorber needs its file and its registry line only (scripts/sixth-model.sh)"
bash scripts/sixth-model.sh

section "the host checks (scripts/host-checks.sh)"
host=0
bash scripts/host-checks.sh || host=$?
section "host checks ended (exit $host)"
cross_status=0
wait "$cross" || cross_status=$?
trap - EXIT
echo "== win64 under wine, aarch64 Linux under qemu (scripts/cross-test.sh, run beside the steps above)"
cat "$CROSS_LOG"
roads=1
[ "$cross_status" -ne 0 ] || { bash scripts/road-bits.sh && roads=0; }
if [ "$host" -ne 0 ] || [ "$cross_status" -ne 0 ] || [ "$roads" -ne 0 ]; then
  echo "scripts/test.sh: FAILED (host checks: exit $host, cross tests: exit $cross_status, roads: exit $roads)" >&2
  exit 1
fi
echo "scripts/test.sh: every test passed in ${SECONDS} s"
