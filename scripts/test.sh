#!/usr/bin/env bash
# Installs what is missing, builds, and runs every unit test and rostest, ending with the
# runner's summary. Exit status: non-zero if any test failed.
set -eo pipefail
source "$(dirname "$0")/common.sh"
install_packages
build_workspace
cd "$WS"
# ROS_HOME and logs stay inside the workspace; tests talk only to 127.0.0.1.
export ROS_HOME="$WS/ros_home" ROS_IP=127.0.0.1 ROS_MASTER_URI=http://127.0.0.1:11311
# Every test target first: a test that does not compile fails the run here.
catkin_make tests -j"$(nproc)" -DPYTHON_EXECUTABLE=/usr/bin/python3
rm -rf "$WS/build/test_results"
set +e
catkin_make run_tests -j1 -DPYTHON_EXECUTABLE=/usr/bin/python3 2>&1 | tee "$WS/run_tests.log" | \
  grep -E "^\[ *(RUN|OK|FAILED|PASSED) |^\[ROSTEST\]|Summary|SUMMARY|Ran [0-9]+ test|FAILURE|ERROR|precision|rate|error|f: "
run_status=${PIPESTATUS[0]}
set -e
catkin_test_results "$WS/build/test_results" --verbose | tail -40
if [ "$run_status" -ne 0 ]; then
  echo "== catkin_make run_tests failed (status $run_status): see $WS/run_tests.log" >&2
  exit "$run_status"
fi
