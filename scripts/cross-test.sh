#!/usr/bin/env bash
# The FMUs' other platforms, run for real here: win64 under wine64, aarch64
# Linux under qemu-aarch64. Each part says when it starts. Per platform:
#  1. the Rust integration tests that load the library (FMU state, guard and
#     panics, concurrency, both fuzzers, partial steps, the vehicles' road),
#     built for the target (by `build-fmu --cargo`, in the folder where
#     build-fmu built that platform's library, whose std and dependencies
#     they reuse; apart from the native builds, so they build beside them)
#     and run under its emulator; the road's bits land in target/tmp/road-bits-<platform>/,
#     which scripts/road-bits.sh compares with linux64's;
#  2. the C hosts tests/c/cycle.c and cycle3.c, built with the platform's C
#     compiler, over every FMU's binary of that platform out of its FMI 2.0
#     and FMI 3.0 archives, Co-Simulation and Model Exchange;
#  3. the cross-check references (cross-check/, both interfaces)
#     reproduced by that binary, bit for bit (started first, beside 1 and 2);
#  4. win64 only: fmpy on a Windows Python simulating every FMU from
#     binaries/win64, bit for bit as fmpy on Linux does from linux64.
# (The fmi crate's importer, importers/, runs on the host only: what it
# would show of a platform's binary, parts 2 and 3 show bit for bit.)
# Called by scripts/test.sh once the FMUs are built, beside its native steps.
#   bash scripts/cross-test.sh [PLATFORM ...]   (default: every platform but the host's)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/cross-env.sh
source scripts/fmu-roles.sh

TARGET_DIR=$(cargo metadata --format-version 1 --no-deps | python3 -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')
TESTS=(--test fmu_state --test guard --test concurrency --test fuzz --test fuzz3 --test partial_step --test road_bits)
section() { echo "== [${SECONDS} s] $*"; }

run_platform() {
  local name=$1
  platform_info "$name"
  local dist="dist/$P_ARCHIVE" run=("${P_RUN[@]}")
  # The cross-check references (part 3) need only the archives: they run
  # from the start, one model after another on one core, beside the
  # tests' build; their output is shown when they end.
  local checks="$TARGET_DIR/cross-check-$name.log" checker
  section "$name: cross-check references (started, beside the parts below)"
  CROSS_CHECK_TOL=0 bash scripts/cross-check.sh check "$name" >"$checks" 2>&1 &
  checker=$!
  section "$name: Rust integration tests ($P_TRIPLE, under ${run[0]##*/})"
  local roads="$TARGET_DIR/tmp/road-bits-$name"
  rm -rf "$roads"
  # qemu-user emulates one process: a child a test starts needs the runner
  # too (wine starts a Windows program's children itself).
  local child=""
  [ "$name" = win64 ] || child="${run[*]}"
  EHSA_CHILD_RUNNER="$child" EHSA_ROAD_BITS="$roads" \
    cargo_for "$name" test --release -q -p ehsa "${TESTS[@]}"

  section "$name: C hosts tests/c/cycle.c and cycle3.c ($P_CC) over every FMU's $P_FMI2 and $P_FMI3 binaries"
  local work fmu id guid lib token me libs=()
  local host="$TARGET_DIR/cross-check/$name/cycle$P_EXE" host3="$TARGET_DIR/cross-check/$name/cycle3$P_EXE"
  work=$(mktemp -d)
  mkdir -p "$(dirname "$host")"
  [ "$P_EXE" = .exe ] || libs=(-ldl -lm)
  "$P_CC" -std=c11 -D_GNU_SOURCE -O1 -Wall -Wextra -Werror -o "$host" tests/c/cycle.c "${libs[@]}"
  "$P_CC" -std=c11 -D_GNU_SOURCE -O1 -Wall -Wextra -Werror -o "$host3" tests/c/cycle3.c "${libs[@]}"
  for fmu in "$dist"/*.fmu; do
    id=$(basename "$fmu" .fmu)
    unzip -q -o "$fmu" -d "$work/$id"
    guid=$(sed -n 's/.* guid="\([^"]*\)".*/\1/p' "$work/$id/modelDescription.xml" | head -1)
    lib="$work/$id/binaries/$P_FMI2/$id$P_LIB"
    [ "$name" != win64 ] || lib=$(to_winpath "$lib")
    me=$(me_roles "$work/$id/modelDescription.xml")
    "${run[@]}" "$host" "$lib" "$guid" 400 $(fmu_roles "$work/$id/modelDescription.xml") $me </dev/null
    unzip -q -o "dist/fmi3/$id.fmu" -d "$work/fmi3-$id"
    token=$(sed -n 's/.* instantiationToken="\([^"]*\)".*/\1/p' "$work/fmi3-$id/modelDescription.xml" | head -1)
    lib="$work/fmi3-$id/binaries/$P_FMI3/$id$P_LIB"
    [ "$name" != win64 ] || lib=$(to_winpath "$lib")
    "${run[@]}" "$host3" "$lib" "$token" 400 $(fmu_roles "$work/fmi3-$id/modelDescription.xml") $me </dev/null
    echo "   $id: full FMI 2.0 and FMI 3.0 cycles OK, Co-Simulation and Model Exchange"
  done
  rm -rf "$work"

  # The FMUs call the libm crate, not the platform's libm, so every
  # platform gives the same bits: asserted, not just within 1e-9.
  local checked=0
  wait "$checker" || checked=$?
  section "$name: cross-check references (ended, exit $checked)"
  cat "$checks"
  [ "$checked" -eq 0 ] || return 1

  if [ "$name" = win64 ]; then
    section "win64: fmpy on a Windows Python under wine against fmpy on Linux (scripts/wine-fmpy.sh)"
    bash scripts/wine-fmpy.sh
    "$(dirname "${WINE[0]}")/wineserver" -w  # leave no wine process behind
  fi
}

platforms=("$@")
[ ${#platforms[@]} -gt 0 ] || mapfile -t platforms < <(cross_platforms)
for p in "${platforms[@]}"; do run_platform "$p"; done
