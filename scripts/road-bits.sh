#!/usr/bin/env bash
# The vehicles' own road on every platform: the heights tests/road_bits.rs
# wrote on linux64 (target/tmp/road-bits/, by `cargo test`) against those it
# wrote on each other platform (target/tmp/road-bits-<platform>/, by
# scripts/cross-test.sh), byte for byte. Called by scripts/test.sh once both
# have run.
#   bash scripts/road-bits.sh [PLATFORM ...]   (default: every platform but the host's)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/cross-env.sh
TARGET_DIR=$(cargo metadata --format-version 1 --no-deps | python3 -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')
native="$TARGET_DIR/tmp/road-bits"
platforms=("$@")
[ ${#platforms[@]} -gt 0 ] || mapfile -t platforms < <(cross_platforms)
shopt -s nullglob
files=("$native"/*.txt)
[ ${#files[@]} -gt 0 ] || { echo "no road in $native: run cargo test --release --test road_bits" >&2; exit 1; }
for name in "${platforms[@]}"; do
  echo "== the vehicles' road on $name against linux64's (tests/road_bits.rs)"
  for file in "${files[@]}"; do
    model=$(basename "$file" .txt)
    other="$TARGET_DIR/tmp/road-bits-$name/$model.txt"
    [ -f "$other" ] || { echo "no $name road of $model ($other): run scripts/cross-test.sh $name" >&2; exit 1; }
    cmp "$file" "$other" || { echo "   $model: not bit-identical" >&2; exit 1; }
    echo "   $model: bit-identical ($(wc -l <"$file") samples of every wheel's road)"
  done
done
