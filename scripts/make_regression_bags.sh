#!/usr/bin/env bash
# Regenerates the regression bags in test/bags/ with the project's own emulate_bag (deterministic:
# same world, seed and options give the same bag). Every K-th scan of a drive is written, with
# odometry (odom->base_link, drifting) but no truth tf: in the replay the mapper provides
# map->odom. After a change that moves the metrics on purpose, rerun the regression rostests and
# update test/bags/*.yaml from their printed values.
set -eo pipefail
source "$(dirname "$0")/common.sh"
EMULATE=$WS/devel/lib/reflection_classifier/emulate_bag
[ -x "$EMULATE" ] || { echo "build first: bash scripts/test.sh or build_workspace" >&2; exit 1; }
make_bag() {  # world scans every
  "$EMULATE" "$REPO/worlds/$1.yaml" "$REPO/test/bags/$1.bag" --scans "$2" --every "$3" \
    --no-truth-tf --bz2
}
make_bag drive_by_mirror 1000 8
make_bag drive_by 1000 8
make_bag museum 3700 8
ls -l "$REPO"/test/bags/*.bag
