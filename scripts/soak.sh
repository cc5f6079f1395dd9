#!/usr/bin/env bash
# The demo chain under faults for MINUTES (default 30): the emulator drops the connection every
# 3 minutes, breaks one data line in 60000 (about one scan in 200) and holds every 500th scan
# back by 300 ms. Samples the manager's RSS and CPU and every stage's output rate; writes
# soak_output/soak.csv, soak.yaml (totals, losses, recoveries) and soak.png. Not part of the tests.
#
#   scripts/soak.sh [MINUTES] [WORLD]
set -eo pipefail
source "$(dirname "$0")/common.sh"
minutes=${1:-30}
world=${2:-museum}
install_packages
build_workspace
out="$REPO/soak_output"
mkdir -p "$out"
export ROS_HOME="$WS/ros_home" ROS_IP=127.0.0.1 ROS_MASTER_URI=http://127.0.0.1:11347
initial_pose=$("$WS/devel/lib/reflection_classifier/emulate_bag" --initial-pose "$REPO/worlds/$world.yaml")
roscore -p 11347 >"$out/roscore.log" 2>&1 &
core=$!
trap 'kill $launch $core 2>/dev/null; wait 2>/dev/null' EXIT
sleep 3
roslaunch reflection_classifier soak.launch world:="$world" initial_pose:="$initial_pose" \
  corrupt_every_lines:=60000 >"$out/launch.log" 2>&1 &
launch=$!
echo "== soak: $minutes min on $world with faults; rows in $out/soak.csv"
/usr/bin/python3 "$REPO/scripts/soak_monitor.py" $((minutes * 60)) "$out/soak"
