#!/usr/bin/env bash
# Builds the unit tests with clang's AddressSanitizer and UndefinedBehaviorSanitizer (a
# workspace of its own beside the normal one) and runs every one of them, one per core at a
# time, each in a temporary directory of its own. Exit status: non-zero if a test failed or a
# sanitizer reported anything (every finding is fatal in this build).
set -eo pipefail
source "$(dirname "$0")/common.sh"
install_packages
build_sanitized_workspace rc_unit_tests
export ROS_HOME="$SANITIZE_WS/ros_home"
logs="$SANITIZE_WS/unit_test_logs"
rm -rf "$logs"
mkdir -p "$logs"
export logs
run_one() {
  local test=$1 name
  name=$(basename "$test")
  mkdir -p "$logs/tmp_$name"
  local start
  start=$(date +%s)
  if TEST_TMPDIR="$logs/tmp_$name" "$test" >"$logs/$name.log" 2>&1; then
    echo "== sanitized $name: passed ($(grep -c '^\[       OK \]' "$logs/$name.log") tests, $(($(date +%s) - start)) s)"
  else
    echo "== sanitized $name: FAILED, see $logs/$name.log"
    grep -E "ERROR: AddressSanitizer|runtime error|ERROR: LeakSanitizer|\[  FAILED  \]" \
      "$logs/$name.log" | head -5
    touch "$logs/$name.failed"
  fi
}
export -f run_one
cd "$REPO"  # the unit tests' working directory, as catkin runs them
start=$(date +%s)
# The longest first (test_postfilter takes about 8 minutes here), so that the rest run beside it.
bin="$SANITIZE_WS/devel/lib/reflection_classifier"
{ ls "$bin/test_postfilter" "$bin/test_tsd_grid"; ls "$bin"/test_* | grep -v -e /test_postfilter$ -e /test_tsd_grid$; } |
  xargs -P "$(nproc)" -I{} bash -c 'run_one {}'
failed=$(find "$logs" -name '*.failed' -printf '%f ' | sed 's/\.failed//g')
count=$(find "$logs" -name '*.log' | wc -l)
echo "== sanitizer build: $count unit test programs in $(($(date +%s) - start)) s, failed: ${failed:-none}"
[ -z "$failed" ]
