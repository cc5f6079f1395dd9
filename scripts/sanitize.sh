#!/usr/bin/env bash
# Builds the unit tests with clang's AddressSanitizer and UndefinedBehaviorSanitizer (a
# workspace of its own beside the normal one) and runs every one of them. Exit status: non-zero
# if a test failed or a sanitizer reported anything.
set -eo pipefail
source "$(dirname "$0")/common.sh"
install_packages
build_sanitized_workspace rc_unit_tests
export ROS_HOME="$SANITIZE_WS/ros_home"
bin="$SANITIZE_WS/devel/lib/reflection_classifier"
failed=()
count=0
cd "$REPO"  # the unit tests' working directory, as catkin runs them
for test in "$bin"/test_*; do
  name=$(basename "$test")
  count=$((count + 1))
  log="$SANITIZE_WS/$name.log"
  start=$(date +%s)
  if "$test" >"$log" 2>&1; then
    echo "== sanitized $name: passed ($(grep -c '^\[       OK \]' "$log") tests, $(($(date +%s) - start)) s)"
  else
    echo "== sanitized $name: FAILED, see $log"
    grep -E "ERROR: AddressSanitizer|runtime error|ERROR: LeakSanitizer|\[  FAILED  \]" "$log" | head -5
    failed+=("$name")
  fi
done
echo "== sanitizer build: $count unit test programs, ${#failed[@]} failed ${failed[*]}"
[ "${#failed[@]}" -eq 0 ]
