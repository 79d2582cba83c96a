#!/usr/bin/env bash
# FMI cross-check files of every FMU (cross-check/<id>/ for Co-Simulation,
# cross-check/me/<id>/ for Model Exchange, format of the FMI cross-check
# rules) and the check of a platform's binaries against them, with a plain
# C host (tests/c/crosscheck.c; for Model Exchange it integrates with its
# own ROS2, tests/c/me_host.h).
#
#   bash scripts/cross-check.sh generate
#       builds the host with gcc, writes <id>_in.csv and <id>_ref.opt, and
#       <id>_ref.csv from the linux64 binary of every dist/*.fmu, for each
#       interface.
#   bash scripts/cross-check.sh check PLATFORM [LIB]
#       PLATFORM is a name of build-fmu's platform table (`cargo run -q
#       --release -p build-fmu -- --platforms`: linux64, win64 under Wine,
#       aarch64-linux under qemu), which gives its C compiler, archive
#       folder and binary, and how to run it. Runs every
#       model of cross-check/ and cross-check/me/ on that binary and
#       compares with <id>_ref.csv.
#       LIB: use this bare library (ehsa.dll / libehsa.so) for every model
#       instead of the FMUs' binaries (model descriptions from dist/<id>.fmu).
#
# Per model it prints max|Δ|/max|y| (worst output column, Δ against the
# reference, max|y| of that column in the reference) and whether the output
# is bit-identical (same "%.17g" text). FAIL if any column exceeds
# CROSS_CHECK_TOL, or if a model's binary for PLATFORM is missing; exit
# status 1 if any model failed.
set -euo pipefail
cd "$(dirname "$0")/.."

# The tolerance: max|Δ| / max|y| allowed per output column. Bit-identical
# results are the goal; this is the one setting to loosen or tighten.
CROSS_CHECK_TOL="${CROSS_CHECK_TOL:-1e-9}"

# The input of every model: a sum of two sines starting from rest (mean zero
# over the run, both signs), its peak scaled per model so that no model hits
# a limit. An absorber is driven in v with R_load stepping from 30 to 10 Ohm
# halfway; the QuarterCar in F_absorber and the FullCar in its front-left
# absorber's force F_FL, each on its generated road.
START=0.0 STOP=1.0 STEP=0.002 RELTOL=1e-6
drive() {  # ID: the driven input and its peak (a little above the signal's actual peak)
  case "$1" in
    BallScrewEHSA | CableEHSA) echo "v 0.1" ;;  # 10 Ohm: I_gen stays below I_max = 1.38 A
    QuarterCar) echo "F_absorber 800" ;;       # N
    FullCar) echo "F_FL 800" ;;                # N
    *) echo "v 0.45" ;;                        # m/s
  esac
}
write_input() {  # ID FILE: drive = s (0.65 sin 8πt + 0.35 sin 22πt), decimal to 10 digits; names quoted
  local name peak
  read -r name peak <<<"$(drive "$1")"
  awk -v s="$peak" -v name="$name" -v t0="$START" -v t1="$STOP" -v h="$STEP" 'BEGIN {
    pi = atan2(0, -1); n = int((t1 - t0) / h + 0.5)
    load = name == "v"
    print "\"time\",\"" name "\"" (load ? ",\"R_load\"" : "")
    for (k = 0; k <= n; k++) {
      t = t0 + k * h
      printf "%.10g,%.10g", t, s * (0.65 * sin(8 * pi * t) + 0.35 * sin(22 * pi * t))
      if (load) printf ",%d", (t < t0 + (t1 - t0) / 2 - h / 2) ? 30 : 10
      printf "\n"
    }
  }' >"$2"
}

usage() { awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0"; exit 2; }
mode="${1:-}"
lib_override=""
case "$mode" in
  generate) [ $# -eq 1 ] || usage; platform=linux64 ;;
  check) [ $# -ge 2 ] && [ $# -le 3 ] || usage; platform="$2" lib_override="${3:-}" ;;
  *) usage ;;
esac
[ -z "$lib_override" ] || [ -f "$lib_override" ] || { echo "no such library: $lib_override" >&2; exit 1; }

source scripts/cross-env.sh
source scripts/fmu-roles.sh
platform_info "$platform"
cc=$P_CC exe=crosscheck$P_EXE dist=dist/$P_ARCHIVE ext=${P_LIB#.} dir=$P_FMI2 run=("${P_RUN[@]}")
command -v "$cc" >/dev/null || { echo "$cc not found" >&2; exit 1; }

# The host, built once per platform (rebuilt when a source is newer).
cache="target/cross-check/$platform"
mkdir -p "$cache/out"
host="$cache/$exe"
if [ ! -x "$host" ] || [ tests/c/crosscheck.c -nt "$host" ] || [ tests/c/fmu_lib.h -nt "$host" ] || [ tests/c/me_host.h -nt "$host" ]; then
  libs=()
  [ "$P_EXE" = .exe ] || libs=(-ldl -lm)
  "$cc" -std=c11 -D_GNU_SOURCE -O1 -Wall -Wextra -Werror -o "$host" tests/c/crosscheck.c "${libs[@]}"
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# Real inputs and outputs of a modelDescription.xml as NAME=VR (the XML is
# our own writer's: one ScalarVariable start tag per line, type on the next).
variables() {
  awk 'function attr(k) { return match($0, " " k "=\"[^\"]*\"") ? substr($0, RSTART + length(k) + 3, RLENGTH - length(k) - 4) : "" }
    /<ScalarVariable / { name = attr("name"); vr = attr("valueReference"); c = attr("causality"); next }
    /<Real[ \/>]/ && (c == "input" || c == "output") { print name "=" vr }
    { c = "" }' "$1"
}

# Unpacks model ID's FMU for this platform into $work/ID; sets lib, guid,
# vars, or why it cannot.
unpack() {
  local id="$1" fmu="$dist/$1.fmu"
  [ -z "$lib_override" ] || fmu="dist/$1.fmu"
  [ -f "$fmu" ] || { why="missing $fmu"; return 1; }
  rm -rf "${work:?}/$id"; mkdir -p "$work/$id"
  unzip -q -o "$fmu" -d "$work/$id"
  lib="$work/$id/binaries/$dir/$id.$ext"
  [ -z "$lib_override" ] || lib="$lib_override"
  [ -f "$lib" ] || { why="missing binaries/$dir/$id.$ext in $fmu"; return 1; }
  guid="$(sed -n 's/.* guid="\([^"]*\)".*/\1/p' "$work/$id/modelDescription.xml" | head -1)"
  mapfile -t vars < <(variables "$work/$id/modelDescription.xml")
  read -r -a me_layout <<<"$(me_roles "$work/$id/modelDescription.xml")"
}

simulate() {  # ID IN OPT OUT [me]
  local l="$lib" interface=()
  [ "$P_EXE" != .exe ] || l="$(to_winpath "$lib")"
  [ "${5:-}" != me ] || interface=(--me "${me_layout[@]}")
  "${run[@]}" "$host" "${interface[@]}" "$l" "$guid" "$2" "$3" "$4" "${vars[@]}" || { why="the host failed (its message above)"; return 1; }
}

# The folder of model ID's references for INTERFACE (cs or me).
refs() { if [ "$2" = me ]; then echo "cross-check/me/$1"; else echo "cross-check/$1"; fi; }

if [ "$mode" = generate ]; then
  shopt -s nullglob
  fmus=(dist/*.fmu)
  [ ${#fmus[@]} -gt 0 ] || { echo "no dist/*.fmu: build first (cargo run --release -p build-fmu)" >&2; exit 1; }
  for fmu in "${fmus[@]}"; do
    id="$(basename "$fmu" .fmu)"
    unpack "$id" || { echo "$id: $why" >&2; exit 1; }
    for interface in cs me; do
      ref="$(refs "$id" "$interface")"
      mkdir -p "$ref"
      write_input "$id" "$ref/${id}_in.csv"
      printf 'StartTime, %s\nStopTime, %s\nStepSize, %s\nRelTol, %s\n' "$START" "$STOP" "$STEP" "$RELTOL" >"$ref/${id}_ref.opt"
      simulate "$id" "$ref/${id}_in.csv" "$ref/${id}_ref.opt" "$ref/${id}_ref.csv" "$interface" || { echo "$id: $why" >&2; exit 1; }
      echo "wrote $ref/: $(($(wc -l <"$ref/${id}_ref.csv") - 1)) steps, $(head -1 "$ref/${id}_ref.csv" | tr ',' '\n' | tail -n +2 | wc -l) outputs"
    done
  done
  exit 0
fi

echo "== cross-check on $platform (tolerance max|Δ|/max|y| <= $CROSS_CHECK_TOL per column)"
[ -d cross-check ] || { echo "no cross-check/: run 'generate' first" >&2; exit 1; }
failed=0 n=0
for ref in cross-check/*/ cross-check/me/*/; do
  id="$(basename "$ref")" ref="${ref%/}" interface=cs
  [ -f "$ref/${id}_ref.csv" ] || continue
  [ "$ref" = "$(refs "$id" me)" ] && interface=me
  n=$((n + 1))
  out="$cache/out/${id}_${interface}_out.csv"
  rm -f "$out"
  if ! unpack "$id" || ! simulate "$id" "$ref/${id}_in.csv" "$ref/${id}_ref.opt" "$out" "$interface"; then
    echo "   $id ($interface): FAIL: $why"; failed=$((failed + 1)); continue
  fi
  if cmp -s "$ref/${id}_ref.csv" "$out"; then same="bit-identical"; else same="not bit-identical"; fi
  # prints "REL WORST_COLUMN MAXDELTA REL_FULL" or "ERROR why"
  verdict="$(awk -F, -v tol="$CROSS_CHECK_TOL" '
    NR == FNR { ref[FNR] = $0; nref = FNR; next }
    FNR == 1 { if ($0 != ref[1]) { print "ERROR outputs differ from the reference header (regenerate?)"; bad = 1; exit }
               nc = NF; for (j = 1; j <= nc; j++) { name[j] = $j; gsub(/^"|"$/, "", name[j]) }; next }
    { if (FNR > nref) { print "ERROR more rows than the reference"; bad = 1; exit }
      split(ref[FNR], r, ",")
      for (j = 1; j <= nc; j++) {
        d = $j - r[j]; if (d < 0) d = -d; y = r[j] < 0 ? -r[j] : r[j]
        if (d > dmax[j]) dmax[j] = d; if (y > ymax[j]) ymax[j] = y
      }
      rows = FNR }
    END { if (bad) exit
      if (rows != nref) { print "ERROR " rows - 1 " rows, the reference has " nref - 1; exit }
      if (dmax[1] > 0) { print "ERROR the time column differs"; exit }
      worst = 0; wj = 2
      for (j = 2; j <= nc; j++) {
        rel = dmax[j] == 0 ? 0 : (ymax[j] > 0 ? dmax[j] / ymax[j] : 1e308)
        if (rel > worst) { worst = rel; wj = j }
      }
      if (worst == 0) { print "0 - 0 0"; exit }
      printf "%.3g %s %.3g %.17g\n", worst, name[wj], dmax[wj], worst }' "$ref/${id}_ref.csv" "$out")"
  case "$verdict" in
    ERROR*) echo "   $id ($interface): FAIL: ${verdict#ERROR }"; failed=$((failed + 1)); continue ;;
  esac
  read -r rel col dmax rel_full <<<"$verdict"
  if awk -v a="$rel_full" -v b="$CROSS_CHECK_TOL" 'BEGIN { exit !(a <= b) }'; then status=PASS; else status=FAIL; failed=$((failed + 1)); fi
  printf '   %-15s %-3s %-8s max|Δ|/max|y| = %-9s (worst %s, max|Δ| = %s)  %-17s %s\n' "$id" "$interface" "$platform" "$rel" "$col" "$dmax" "$same" "$status"
done
[ "$n" -gt 0 ] || { echo "no cross-check/*/<id>_ref.csv: run 'generate' first" >&2; exit 1; }
echo "== $platform: $((n - failed)) of $n models passed (outputs in $cache/out/)"
[ "$failed" -eq 0 ]
