#!/usr/bin/env bash
# Builds the fuzz targets (fuzz/, libFuzzer with ASan and UBSan) and runs each for SECONDS
# (default 600), starting from seeds the project's encoder and emulator write and keeping what
# each run finds in a corpus beside the sanitizer workspace. Prints each target's executions.
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]
# Exit status: non-zero if any target found a crash, leak, time-out or sanitizer report; the
# input is left in $SANITIZE_WS/fuzz/artifacts.
set -eo pipefail
source "$(dirname "$0")/common.sh"
seconds=${1:-600}
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(fuzz_scip_reply fuzz_emulator_commands fuzz_world fuzz_params
  fuzz_scan_path)
install_packages
build_sanitized_workspace rc_fuzz
bin="$SANITIZE_WS/devel/lib/reflection_classifier"
dir="$SANITIZE_WS/fuzz"
mkdir -p "$dir/artifacts"
rm -rf "$dir/seeds"
"$bin/make_seeds" "$dir/seeds"
status=0
for target in "${targets[@]}"; do
  name=${target#fuzz_}
  mkdir -p "$dir/corpus/$name"
  log="$dir/$target.log"
  # -max_len fits two full scans of the scan path; -timeout catches a hang; -rss_limit_mb a
  # runaway allocation.
  if "$bin/$target" "$dir/corpus/$name" "$dir/seeds/$name" -max_total_time="$seconds" \
       -max_len=65536 -timeout=30 -rss_limit_mb=2048 -print_final_stats=1 \
       -artifact_prefix="$dir/artifacts/$target-" >"$log" 2>&1; then
    result=clean
  else
    result="FOUND SOMETHING, see $log"
    status=1
  fi
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  echo "== $target: $result, $runs executions in $seconds s, corpus $(ls "$dir/corpus/$name" | wc -l) inputs"
done
exit $status
