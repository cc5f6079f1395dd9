#!/usr/bin/env bash
# The online chain on generated scenes: each seed's world file (evaluate_scenes --worlds-only)
# through scripts/demo.sh in real time (emulator, driver, pre-filter, post-filter and mapper
# sharing the two cores), then one table of the demo monitor's figures against the truth.
# Writes evaluation_output/online/<scene>/ (the demo's layers, maps, summary) and
# evaluation_output/online/online.csv. Usage: scripts/evaluate_online.sh [seeds, default 1001-1004]
set -eo pipefail
source "$(dirname "$0")/common.sh"
SEEDS=${1:-1001-1004}
build_workspace
OUT="$REPO/evaluation_output/online"
mkdir -p "$OUT"
CSV="$OUT/online.csv"
echo "scene,seconds,phantoms_kept,behind_glass_kept,valid_removed,trajectory_rms,surfaces_reported,surfaces_right,reflective_segments" >"$CSV"
"$WS/devel/lib/reflection_classifier/evaluate_scenes" --seeds "$SEEDS" --out "$OUT" --worlds-only |
  while read -r NAME SECONDS_OF_SCENE WORLD_FILE; do
    echo "== $NAME: $SECONDS_OF_SCENE s online"
    bash "$REPO/scripts/demo.sh" "$WORLD_FILE" $((SECONDS_OF_SCENE + 10)) "$OUT/$NAME" \
      >"$OUT/$NAME.log" 2>&1 || { echo "   demo failed, see $OUT/$NAME.log"; continue; }
    S="$OUT/$NAME/summary.yaml"
    value() { awk -v k="$1:" '$1 == k {print $2}' "$S"; }
    printf "%s,%s,%.5f,%.5f,%.5f,%.4f,%s,%s,%s\n" "$NAME" "$SECONDS_OF_SCENE" \
      "$(echo "1 - $(value postfilter_phantoms_removed)" | bc -l)" "$(value postfilter_behind_glass_kept)" \
      "$(echo "1 - $(value postfilter_valid_kept)" | bc -l)" "$(value mapper_trajectory_rms)" \
      "$(value surfaces_found)" "$(value surfaces_right)" "$(value reflective_segments)" | tee -a "$CSV"
  done
echo "wrote $CSV"
