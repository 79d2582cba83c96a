#!/usr/bin/env bash
# Memcheck over a full cycle on every built FMU: instantiate -> simulate
# (held and ramped inputs) -> FMU state get/set/serialize/deserialize and a
# refused corrupted buffer -> derivatives -> terminate -> free, twice per
# model, then a Model Exchange cycle (event iterations, an integration
# through the state calls, FMU state in continuous-time mode, refused
# misuse), from a plain C host (tests/c/cycle.c), then the same through the
# FMI 3.0 interface of dist/fmi3/*.fmu (tests/c/cycle3.c, which adds the
# adjoint derivative and a refused call of an interface not offered).
# Fails on any invalid access and on any definite, indirect or possible leak
# ("still reachable" blocks are the Rust runtime's process-lifetime
# allocations, not leaks).
#   bash scripts/valgrind.sh [STEPS]   (default 400 steps per round)
set -euo pipefail
cd "$(dirname "$0")/.."
steps="${1:-400}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
gcc -std=c11 -D_GNU_SOURCE -O1 -g -Wall -Wextra -o "$work/cycle" tests/c/cycle.c -ldl -lm
gcc -std=c11 -D_GNU_SOURCE -O1 -g -Wall -Wextra -o "$work/cycle3" tests/c/cycle3.c -ldl -lm
shopt -s nullglob
source scripts/fmu-roles.sh
fmus=(dist/*.fmu)
[ ${#fmus[@]} -gt 0 ] || { echo "no dist/*.fmu: build first (cargo run --release -p build-fmu)"; exit 1; }
memcheck() {
  valgrind -q --tool=memcheck --leak-check=full --show-leak-kinds=definite,indirect,possible \
    --errors-for-leak-kinds=definite,indirect,possible --error-exitcode=99 "$@"
}
for fmu in "${fmus[@]}"; do
  id="$(basename "$fmu" .fmu)"
  mkdir -p "$work/$id" "$work/fmi3/$id"
  unzip -q -o "$fmu" -d "$work/$id"
  guid="$(sed -n 's/.* guid="\([^"]*\)".*/\1/p' "$work/$id/modelDescription.xml" | head -1)"
  echo "== valgrind memcheck: $id (FMI 2.0)"
  me="$(me_roles "$work/$id/modelDescription.xml")"
  memcheck "$work/cycle" "$work/$id/binaries/linux64/$id.so" "$guid" "$steps" $(fmu_roles "$work/$id/modelDescription.xml") $me
  unzip -q -o "dist/fmi3/$id.fmu" -d "$work/fmi3/$id"
  token="$(sed -n 's/.* instantiationToken="\([^"]*\)".*/\1/p' "$work/fmi3/$id/modelDescription.xml" | head -1)"
  echo "== valgrind memcheck: $id (FMI 3.0)"
  memcheck "$work/cycle3" "$work/fmi3/$id/binaries/x86_64-linux/$id.so" "$token" "$steps" $(fmu_roles "$work/fmi3/$id/modelDescription.xml") $me
  echo "   $id: no invalid access, no leak"
done
