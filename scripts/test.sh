#!/usr/bin/env bash
# Installs what is missing; checks that docs/EVALUATION.md is what scripts/make_evaluation.py
# makes of its inputs and that no file tells the project's history (scripts/check_history_words.sh);
# builds, and runs every unit test and rostest, ending with the runner's summary; then the unit
# tests again in the ASan/UBSan build (scripts/sanitize.sh) and a smoke pass of every fuzz target
# (scripts/fuzz.sh, RC_FUZZ_SECONDS each, default 15).
# Exit status: non-zero if a check or any test failed or a sanitizer or fuzzer found anything.
set -eo pipefail
source "$(dirname "$0")/common.sh"

# Prints each failing or erroring test case under $1 with the first lines of its message.
report_failing_results() {
  /usr/bin/python3 - "$1" <<'PY'
import pathlib, sys, xml.etree.ElementTree as ET
for path in sorted(pathlib.Path(sys.argv[1]).rglob("*.xml")):
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as error:
        print(f"== unreadable result {path}: {error}")
        continue
    for case in root.iter("testcase"):
        for problem in list(case.findall("failure")) + list(case.findall("error")):
            text = (problem.get("message") or "") + "\n" + (problem.text or "")
            lines = [line for line in text.splitlines() if line.strip()][:12]
            print(f"== FAILED {path.parent.name}/{path.name}: {case.get('classname')}.{case.get('name')}")
            print("\n".join("   " + line for line in lines))
PY
}
install_packages
/usr/bin/python3 "$REPO/scripts/make_evaluation.py" --check || evaluation_status=$?
bash "$REPO/scripts/check_history_words.sh" || history_status=$?
# Neither check needs the build: both report first, then either fails the run.
if [ "${evaluation_status:-0}" -ne 0 ] || [ "${history_status:-0}" -ne 0 ]; then
  echo "== docs/EVALUATION.md check (status ${evaluation_status:-0}) or history words check" \
    "(status ${history_status:-0}) failed" >&2
  exit 1
fi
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
# catkin_test_results exits non-zero on any failure; its status is kept, not acted on, so that
# the sanitizer and fuzz stages still run and report what they find.
catkin_test_results "$WS/build/test_results" --verbose > "$WS/test_results.txt" 2>&1
results_status=$?
tail -40 "$WS/test_results.txt"
set -e
sanitize_status=0
bash "$REPO/scripts/sanitize.sh" || sanitize_status=$?
fuzz_status=0
bash "$REPO/scripts/fuzz.sh" "${RC_FUZZ_SECONDS:-15}" || fuzz_status=$?
echo "== status: run_tests $run_status, test results $results_status, sanitizer $sanitize_status, fuzz $fuzz_status"
if [ "$run_status" -ne 0 ]; then
  echo "== catkin_make run_tests failed (status $run_status): see $WS/run_tests.log" >&2
  exit "$run_status"
fi
if [ "$results_status" -ne 0 ]; then
  # Named again here because a CI log is often read from its end, after the sanitizer output.
  report_failing_results "$WS/build/test_results"
  echo "== catkin_test_results found failing tests (status $results_status)" >&2
  exit "$results_status"
fi
if [ "$sanitize_status" -ne 0 ] || [ "$fuzz_status" -ne 0 ]; then
  echo "== sanitizer build (status $sanitize_status) or fuzz smoke pass (status $fuzz_status) failed" >&2
  exit 1
fi
