#!/usr/bin/env bash
# Instructions per step, the stable figure on noisy shared machines.
#   bash scripts/callgrind.sh [N_STEPS]      (after build-fmu and the peer build, docs/speed.md)
# Runs `ehsa-bench steps` (every FMU in dist/ and dist/peer/) and `ehsa-bench
# floor` (every model with a compute floor) under callgrind, counting only
# inside `measured_steps` (--toggle-collect; 0.1 s of warm-up steps, loading
# and initialisation are outside it), divides by the steps and writes
# bench/instructions.json: one row per kind (fmu, floor), model, input (sine,
# iso8608: the ISO 8608 class C road of bench/src/signal.rs) and h = 0.1, 1,
# 10 ms, each with its "input". Every h covers the same simulated time,
# N_STEPS × 1 ms (2 s; 20 000 steps at 0.1 ms, 200 at 10 ms), so the rows
# compare per simulated second. The PythonFMU peer covers N_PEER × 1 ms.
# KEEP=1 keeps each profile as bench/callgrind.<kind>.<id>.<input>.<h>.out
# (git-ignored) for `callgrind_annotate --inclusive=yes FILE`: where the
# instructions go.
set -euo pipefail
cd "$(dirname "$0")/.."
N=${1:-2000}
N_PEER=${N_PEER:-200}   # the PythonFMU peer is ~1000x slower under valgrind
cargo build --release -q -p ehsa-bench
BIN=${CARGO_TARGET_DIR:-target}/release/ehsa-bench
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT

steps_for() {  # steps_for N_AT_1MS H: the steps that cover N_AT_1MS ms at step H
  case "$2" in 1e-4) echo $(($1 * 10));; 1e-3) echo "$1";; 1e-2) echo $(($1 / 10));; *) echo "bad h $2" >&2; return 1;; esac
}

count() {  # count NAME N ARGS...: instructions per step of one run
  local name=$1 n=$2; shift 2
  local file="$OUT/cg.$name"
  valgrind --tool=callgrind --toggle-collect='*measured_steps*' --callgrind-out-file="$file" \
    "$BIN" "$@" --n "$n" >/dev/null 2>"$file.log" || { cat "$file.log" >&2; return 1; }
  awk -v n="$n" '/^totals:/ {printf "%.1f", $2 / n}' "$file"
  if [ "${KEEP:-0}" = 1 ]; then cp "$file" "bench/callgrind.$name.out"; fi
}

INPUTS=(sine iso8608)
rows=()
while read -r kind what; do
  for input in "${INPUTS[@]}"; do
    for h in 1e-4 1e-3 1e-2; do
      if [ "$kind" = fmu ]; then
        id=$(basename "$what" .fmu)
        n=$(steps_for "$N" "$h"); case "$what" in */peer/*) n=$(steps_for "$N_PEER" "$h");; esac
        ir=$(count "fmu.$id.$input.$h" "$n" steps --fmu "$what" --h "$h" --input "$input")
      else
        id="$what"; n=$(steps_for "$N" "$h")
        ir=$(count "floor.$id.$input.$h" "$n" floor --model "$what" --h "$h" --input "$input")
      fi
      printf '%-6s %-22s %-8s h = %-5s %12s instructions/step\n' "$kind" "$id" "$input" "$h" "$ir"
      rows+=("{\"kind\": \"$kind\", \"identifier\": \"$id\", \"input\": \"$input\", \"h\": $h, \"steps\": $n, \"instructions_per_step\": $ir}")
    done
  done
done < <("$BIN" list)

{
  echo "{\"tool\": \"$(valgrind --version)\", \"inputs\": [\"sine\", \"iso8608\"], \"rows\": ["
  (IFS=$'\n'; echo "${rows[*]}" | sed '$!s/$/,/')
  echo "]}"
} > bench/instructions.json
echo "wrote bench/instructions.json"
