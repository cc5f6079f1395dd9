#!/usr/bin/env bash
# Installs what is missing, builds, and runs the demo headless: the emulator serving a world
# (default museum, 120 s) through driver, pre-filter, post-filter and mapper, with a live summary once a second and
# the classified layers written to demo_output/ (or OUTPUT_DIR).
# Usage: scripts/demo.sh [world name or world file] [seconds] [output dir]
set -eo pipefail
source "$(dirname "$0")/common.sh"
WORLD=${1:-museum}
SECONDS_TO_RUN=${2:-120}
if [[ $WORLD == *.yaml ]]; then WORLD_FILE=$(realpath "$WORLD"); else WORLD_FILE=$REPO/worlds/$WORLD.yaml; fi
OUTPUT_DIR=$(realpath -m "${3:-$REPO/demo_output}")
install_packages
build_workspace
export ROS_HOME="$WS/ros_home" ROS_IP=127.0.0.1 ROS_MASTER_URI=http://127.0.0.1:11411
mkdir -p "$OUTPUT_DIR"
roscore -p 11411 >"$WS/demo_roscore.log" 2>&1 &
CORE=$!
trap 'kill $LAUNCH $CORE 2>/dev/null; wait 2>/dev/null' EXIT
for _ in $(seq 50); do rosparam list >/dev/null 2>&1 && break; sleep 0.2; done
# The world's first sensor pose, so that the mapper's map lines up with the emulator's.
INITIAL=$("$WS/devel/lib/reflection_classifier/emulate_bag" --initial-pose "$WORLD_FILE")
roslaunch reflection_classifier demo.launch world_file:="$WORLD_FILE" port:=10945 initial_pose:="$INITIAL" \
  map_prefix:="$OUTPUT_DIR/map" >"$WS/demo_launch.log" 2>&1 &
LAUNCH=$!
echo "== world '$WORLD' for $SECONDS_TO_RUN s (launch log: $WS/demo_launch.log)"
"$WS/devel/lib/reflection_classifier/demo_monitor" _duration:="$SECONDS_TO_RUN" \
  _output_dir:="$OUTPUT_DIR" _world:="$WORLD_FILE"
