#!/usr/bin/env bash
# Mutation testing with cargo-mutants (pinned below, installed on first
# use): each scoped folder's mutants built with the `mutants` profile
# (Cargo.toml) and tested by the tests that own that code. A mutant no test
# catches must be listed in tests/mutants/equivalent.txt with the reason it
# cannot change behaviour; any other survivor fails the run.
#
#   bash scripts/mutants.sh                 every scoped folder (hours on 2 cores)
#   bash scripts/mutants.sh src/solver      one folder
#
# Not part of scripts/test.sh: a scoped run takes from an hour (src/solver)
# to several (src/fmi) on the 2-core CI machine. Results per folder in
# target/mutants/<folder>/mutants.out (cargo-mutants' own layout).
set -euo pipefail
cd "$(dirname "$0")/.."

VERSION=27.0.0
if [ "$(cargo mutants --version 2>/dev/null)" != "cargo-mutants $VERSION" ]; then
  cargo install -q --locked cargo-mutants --version "$VERSION"
fi

# Folder → the package and the tests that own it (cargo arguments, used
# for the build and the run alike, so that a mutant rebuilds only those).
scope() {
  case "$1" in
    src/physics | src/solver | src/vehicle) echo "-p ehsa -C --lib -C --test=cross_check_replay" ;;
    src/fmi) echo "-p ehsa -C --test=state_table -C --test=state_table3 -C --test=refusals -C --test=fmu_state -C --test=partial_step -C --test=guard -C --test=exports -C --lib" ;;
    build-fmu/src/ssp) echo "-p build-fmu -C --bins" ;;
    *) echo "no scope for $1 (src/physics, src/solver, src/vehicle, src/fmi, build-fmu/src/ssp)" >&2; return 1 ;;
  esac
}

FOLDERS=("$@")
[ ${#FOLDERS[@]} -gt 0 ] || FOLDERS=(src/physics src/solver src/vehicle src/fmi build-fmu/src/ssp)
EQUIVALENT=tests/mutants/equivalent.txt
status=0
for folder in "${FOLDERS[@]}"; do
  args=$(scope "$folder")
  out="target/mutants/${folder//\//_}"
  mkdir -p "$out"
  echo "== cargo mutants over $folder ($args)"
  # shellcheck disable=SC2086 # the scope's words are separate arguments
  cargo mutants $args -f "$folder/*.rs" -o "$out" -j 2 --profile mutants --no-shuffle || true
  python3 scripts/mutants_report.py "$out/mutants.out" "$EQUIVALENT" "$folder" || status=1
done
exit "$status"
