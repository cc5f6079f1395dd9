#!/usr/bin/env bash
# The TsdMapper beside hector_mapping on the real UTM-30LX-EW recording, per scan.
#
#   bash bench/hector_side_by_side.sh [ROUNDS]        (default 5 rounds)
#
# Needs ../shared/anchors/hector_mapping (hector_mapping's BSD source, built here OUTSIDE the
# repository in ${RC_HECTOR_WS:-<repo>_hector_ws}, a catkin workspace that links that folder) and
# ../shared/data/b0_deutsches_museum_tiny.bag; skips (exit 0) when either is absent.
#
# Each round, in alternating order:
#   ours    bench_tsd: TsdMapperCore::addScan on the recording's 222 scans (first echoes, 2.5 cm
#           cells), the scans already in memory; its counters median_ms and p95_ms.
#   hector  hector_mapping with output_timing on, at 2.5 cm with 3 levels and at 5 cm with 2,
#           the bag played at the recorded rate on a private roscore (port 11341, or the next
#           free one; RC_HECTOR_PORT) through first_echo_relay (the first echoes as a
#           sensor_msgs/LaserScan, plus the laser mount as a static transform). Its log lines
#           "HectorSLAM Iter took: X milliseconds" give one time per scan.
# Printed: every run with the load average, then per configuration the median over the rounds
# of each round's median and 95th percentile, and the ratios ours/hector.
#
# RC_HECTOR_OUT=FILE.json also writes them as JSON (its folder must exist): per configuration
# (ours_2.5cm, 2.5cm_3lv, 5cm_2lv) median_ms and p95_ms (medians over the rounds), rounds, the
# fewest scans a round timed and every run with its load average; per hector configuration the
# ratios ours/hector; the date (UTC), the load at start and end, and what each side's time
# includes. scripts/make_evaluation.py reads docs/results/benchmarks/hector_side_by_side.json:
#
#   RC_HECTOR_OUT=docs/results/benchmarks/hector_side_by_side.json bash bench/hector_side_by_side.sh
#
# The project's workspace is ${RC_WORKSPACE:-<repo>_ws} (bench_tsd and the relay are built there
# unless RC_NO_BUILD=1). Builds run with -j2 (RC_JOBS).
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH

ROUNDS=${1:-5}
REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
WS=${RC_WORKSPACE:-${REPO}_ws}
HECTOR_SRC=${RC_HECTOR_SRC:-$REPO/../shared/anchors/hector_mapping}
HECTOR_WS=${RC_HECTOR_WS:-${REPO}_hector_ws}
BAG=${RC_HECTOR_BAG:-$REPO/../shared/data/b0_deutsches_museum_tiny.bag}
TOPIC=horizontal_laser_2d
JOBS=${RC_JOBS:-2}
PORT=${RC_HECTOR_PORT:-11341}
OUT=${RC_HECTOR_OUT:-}

say() { echo "hector_side_by_side: $*"; }
load() { cut -d' ' -f1-3 /proc/loadavg; }

if [ ! -d "$HECTOR_SRC" ]; then
  say "SKIPPED: no hector_mapping source at $HECTOR_SRC (../shared/anchors/hector_mapping)"
  exit 0
fi
if [ ! -f "$BAG" ]; then
  say "SKIPPED: no recording at $BAG"
  exit 0
fi
if [ -n "$OUT" ]; then
  [ -d "$(dirname "$OUT")" ] || { say "RC_HECTOR_OUT=$OUT: no folder $(dirname "$OUT")"; exit 1; }
  OUT=$(cd "$(dirname "$OUT")" && pwd)/$(basename "$OUT")
fi
HECTOR_SRC=$(cd "$HECTOR_SRC" && pwd)
BAG=$(cd "$(dirname "$BAG")" && pwd)/$(basename "$BAG")
case "$(cd "$(dirname "$HECTOR_WS")" 2>/dev/null && pwd)/" in
  "$REPO"/*) say "RC_HECTOR_WS=$HECTOR_WS lies inside the repository; choose a folder outside"; exit 1 ;;
esac

# --- builds -------------------------------------------------------------------------------
HECTOR_BIN=$HECTOR_WS/devel/lib/hector_mapping/hector_mapping
if [ "${RC_NO_BUILD:-0}" != 1 ]; then
  mkdir -p "$HECTOR_WS/src"
  ln -sfn "$HECTOR_SRC" "$HECTOR_WS/src/hector_mapping"
  say "building hector_mapping in $HECTOR_WS (-j$JOBS)"
  (cd "$HECTOR_WS" && catkin_make -DCMAKE_BUILD_TYPE=Release \
     -DPYTHON_EXECUTABLE=/usr/bin/python3 -j"$JOBS" > "$HECTOR_WS/build.log" 2>&1) || {
    tail -30 "$HECTOR_WS/build.log"; say "hector_mapping did not build (log: $HECTOR_WS/build.log)"
    exit 1; }
  mkdir -p "$WS/src"
  ln -sfn "$REPO" "$WS/src/reflection_classifier"
  say "building bench_tsd and first_echo_relay in $WS (-j$JOBS)"
  (cd "$WS" && catkin_make -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 \
     -j"$JOBS" bench_tsd first_echo_relay > "$WS/bench_side_by_side_build.log" 2>&1) || {
    tail -30 "$WS/bench_side_by_side_build.log"
    say "the project did not build (log: $WS/bench_side_by_side_build.log)"; exit 1; }
fi
BENCH_TSD=$WS/devel/lib/reflection_classifier/bench_tsd
RELAY=$WS/devel/lib/reflection_classifier/first_echo_relay
for bin in "$HECTOR_BIN" "$BENCH_TSD" "$RELAY"; do
  [ -x "$bin" ] || { say "missing $bin"; exit 1; }
done

# --- a private roscore ---------------------------------------------------------------------
TMP=$(mktemp -d /tmp/hector_side_by_side.XXXXXX)
port_busy() { (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
while port_busy "$PORT"; do PORT=$((PORT + 1)); done
export ROS_MASTER_URI=http://127.0.0.1:$PORT ROS_IP=127.0.0.1 ROS_HOME=$TMP/ros ROS_LOG_DIR=$TMP/log
unset ROS_HOSTNAME
PIDS=()
cleanup() {
  local pid
  for ((i = ${#PIDS[@]} - 1; i >= 0; i--)); do
    pid=${PIDS[i]}
    kill -INT "$pid" 2>/dev/null || true
  done
  for pid in "${PIDS[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null || true
  done
  [ "${RC_KEEP_LOGS:-0}" = 1 ] && say "logs kept in $TMP" || rm -rf "$TMP"
}
trap cleanup EXIT
roscore -p "$PORT" > "$TMP/roscore.log" 2>&1 &
PIDS+=($!)
for _ in $(seq 100); do rosparam list > /dev/null 2>&1 && break; sleep 0.2; done
rosparam list > /dev/null 2>&1 || { cat "$TMP/roscore.log"; say "roscore on $PORT did not start"; exit 1; }
say "roscore on port $PORT"

SCANS=$(rosbag info -y -k topics "$BAG" | python3 -c "
import sys, yaml
for t in yaml.safe_load(sys.stdin):
    if t['topic'] == '$TOPIC': print(t['messages'])")
FRAME=$(python3 - "$BAG" "$TOPIC" <<'EOF'
import sys, rosbag
with rosbag.Bag(sys.argv[1]) as bag:
    for _, msg, _ in bag.read_messages(topics=[sys.argv[2]]):
        print(msg.header.frame_id); break
EOF
)
say "recording $(basename "$BAG"): $SCANS scans on $TOPIC, frame $FRAME"

"$RELAY" echoes:=$TOPIC scan:=scan _frame_id:="$FRAME" _parent_frame:=base_link \
  > "$TMP/relay.log" 2>&1 &
PIDS+=($!)

# hector_mapping's parameters: its mapping_default.launch, but the laser straight in base_link
# (the relay's static transform), no odom frame (pub_map_odom_transform false: the recording has
# no odometry, and waiting for it would stall every scan for 0.5 s), a queue that keeps every
# scan, and the map published once in the run (map_pub_period 30 s: the publisher thread copies
# the whole grid under the map mutex and would stall scans; our benchmark publishes nothing).
HECTOR_PARAMS=(_scan_topic:=scan _base_frame:=base_link _map_frame:=map _odom_frame:=odom
  _use_tf_scan_transformation:=true _use_tf_pose_start_estimate:=false
  _pub_map_odom_transform:=false _map_size:=2048 _map_start_x:=0.5 _map_start_y:=0.5
  _update_factor_free:=0.4 _update_factor_occupied:=0.9 _map_update_distance_thresh:=0.4
  _map_update_angle_thresh:=0.06 _laser_z_min_value:=-1.0 _laser_z_max_value:=1.0
  _laser_min_dist:=0.4 _laser_max_dist:=30.0 _scan_subscriber_queue_size:=1000
  _map_pub_period:=30.0 _output_timing:=true)

RESULTS=$TMP/results.txt
: > "$RESULTS"

run_ours() {
  local round=$1
  "$BENCH_TSD" --benchmark_format=json > "$TMP/bench_tsd.json" 2> "$TMP/bench_tsd.err" || {
    cat "$TMP/bench_tsd.err"; say "bench_tsd failed"; exit 1; }
  python3 - "$round" "$(load)" "$TMP/bench_tsd.json" <<'EOF' >> "$RESULTS"
import json, sys
b = json.load(open(sys.argv[3]))["benchmarks"][0]
if b.get("error_occurred"):
    sys.exit("bench_tsd: " + b.get("error_message", "error"))
print("ours_2.5cm", sys.argv[1], b["median_ms"], b["p95_ms"], int(b["iterations"]), sys.argv[2])
EOF
  tail -1 "$RESULTS" | awk '{printf "  round %s  %-24s median %7.3f ms  p95 %7.3f ms  (%d scans)  load %s %s %s\n", $2, "ours TsdMapper 2.5 cm", $3, $4, $5, $6, $7, $8}'
}

run_hector() {
  local round=$1 name=$2 res=$3 levels=$4
  local log=$TMP/hector_${name}_$round.log
  stdbuf -oL "$HECTOR_BIN" __name:=hector_mapping "${HECTOR_PARAMS[@]}" \
    _map_resolution:="$res" _map_multi_res_levels:="$levels" > "$log" 2>&1 &
  local pid=$!
  PIDS+=($pid)
  # Until hector listens to the relay's scans and has the laser mount.
  for _ in $(seq 100); do
    rostopic info /scan 2> /dev/null | sed -n '/Subscribers/,$p' | grep -q hector_mapping && break
    sleep 0.1
  done
  sleep 1
  local l0; l0=$(load)
  rosbag play -q -d 1 "$BAG" --topics "$TOPIC" > "$TMP/play.log" 2>&1
  for _ in $(seq 150); do
    [ "$(grep -c 'Iter took' "$log" || true)" -ge "$SCANS" ] && break
    sleep 0.1
  done
  local l1; l1=$(load)
  kill -INT "$pid" 2> /dev/null || true
  for _ in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
  kill -KILL "$pid" 2> /dev/null || true
  wait "$pid" 2> /dev/null || true
  unset 'PIDS[${#PIDS[@]}-1]'
  grep -o 'Iter took: [0-9.]*' "$log" | awk '{print $3}' > "$TMP/times.txt" || true
  python3 - "$name" "$round" "$l1" "$TMP/times.txt" <<'EOF' >> "$RESULTS"
import sys
name, round_, load, path = sys.argv[1:5]
t = sorted(float(x) for x in open(path) if x.strip())
if t:
    print(name, round_, t[len(t) // 2], t[min(len(t) - 1, len(t) * 95 // 100)], len(t), load)
else:
    print(name, round_, "nan nan 0", load)
EOF
  tail -1 "$RESULTS" | awk -v l0="$l0" '{printf "  round %s  %-22s median %7.3f ms  p95 %7.3f ms  (%d scans)  load %s %s %s (at start %s)\n", $2, "hector " $1, $3, $4, $5, $6, $7, $8, l0}'
  local n; n=$(wc -l < "$TMP/times.txt")
  [ "$n" -eq "$SCANS" ] || say "  hector $name timed $n of $SCANS scans (log: $log)"
}

LOAD_START=$(load)
say "$ROUNDS rounds; load at start $LOAD_START"
for round in $(seq "$ROUNDS"); do
  if [ $((round % 2)) -eq 1 ]; then
    run_ours "$round"
    run_hector "$round" 2.5cm_3lv 0.025 3
    run_hector "$round" 5cm_2lv 0.05 2
  else
    run_hector "$round" 5cm_2lv 0.05 2
    run_hector "$round" 2.5cm_3lv 0.025 3
    run_ours "$round"
  fi
done
LOAD_END=$(load)
say "load at end $LOAD_END"

# The summary, printed and (with RC_HECTOR_OUT) written as JSON. Arguments: the results file
# (lines "name round median p95 scans load1 load5 load15"), the JSON path or "", the recording,
# its scans, the rounds asked for, the load at start and at end.
python3 - "$RESULTS" "$OUT" "$(basename "$BAG")" "$SCANS" "$ROUNDS" "$LOAD_START" "$LOAD_END" <<'EOF'
import datetime, json, sys, statistics as st
results, out, recording, scans, rounds, load_start, load_end = sys.argv[1:8]
rows = {}
for line in open(results):
    f = line.split()
    rows.setdefault(f[0], []).append((float(f[2]), float(f[3]), int(f[4]), [float(x) for x in f[5:8]],
                                      int(f[1])))
def summary(name):
    r = [x for x in rows.get(name, []) if x[2] > 0]
    if not r: return None
    return st.median(x[0] for x in r), st.median(x[1] for x in r), len(r), min(x[2] for x in r)
print()
print("per scan, median over the rounds of each round's figure (ms):")
print("  %-28s %9s %9s %7s %12s" % ("configuration", "median", "p95", "rounds", "min scans"))
names = [("ours_2.5cm", "ours TsdMapper 2.5 cm"), ("2.5cm_3lv", "hector 2.5 cm, 3 levels"),
         ("5cm_2lv", "hector 5 cm, 2 levels")]
s = {k: summary(k) for k, _ in names}
for k, label in names:
    if s[k]:
        print("  %-28s %9.3f %9.3f %7d %12d" % (label, *s[k]))
    else:
        print("  %-28s no timings" % label)
ratios = {}
if s["ours_2.5cm"]:
    for k, label in names[1:]:
        if s[k]:
            ratios[k] = (s["ours_2.5cm"][0] / s[k][0], s["ours_2.5cm"][1] / s[k][1])
            print("  ratio ours/%-17s median %.2f   p95 %.2f" % (label, *ratios[k]))
if out:
    def configuration(k, label):
        entry = {"label": label, "median_ms": None, "p95_ms": None, "rounds": 0, "scans": 0}
        if s[k]:
            entry.update(zip(("median_ms", "p95_ms", "rounds", "scans"), s[k]))
        entry["runs"] = [{"round": x[4], "median_ms": x[0] if x[2] else None,
                          "p95_ms": x[1] if x[2] else None, "scans": x[2], "load_avg": x[3]}
                         for x in rows.get(k, [])]
        if k != "ours_2.5cm":
            r = ratios.get(k)
            entry["ours_over_hector"] = {"median": r[0] if r else None, "p95": r[1] if r else None}
        return entry
    doc = {
        "program": "bench/hector_side_by_side.sh",
        "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "recording": recording, "recording_scans": int(scans), "rounds": int(rounds),
        "load_avg_start": [float(x) for x in load_start.split()],
        "load_avg_end": [float(x) for x in load_end.split()],
        "figures": "per scan wall time in ms: median over the rounds of each round's median "
                   "and of its 95th percentile; scans: the fewest a round timed",
        "includes": {
            "ours": "bench_tsd: TsdMapperCore::addScan (registration and integration, 2.5 cm "
                    "cells) with the scans already in memory: no deserialization, conversion, "
                    "publishing or tf",
            "hector": "hector_mapping's output_timing \"Iter took\": scanCallback from the tf "
                      "lookup to the map update on every level; leaves out the LaserScan's "
                      "deserialization, queueing and the pose and tf publishing",
        },
        "configurations": {k: configuration(k, label) for k, label in names},
    }
    with open(out, "w") as handle:
        json.dump(doc, handle, indent=2)
        handle.write("\n")
    print("  written to %s" % out)
EOF
cat <<'EOF'

What each timer includes (both are wall time per scan, steady/Wall clock, on this loaded machine):
  ours    bench_tsd around TsdMapperCore::addScan only: registration of the scan against the TSD
          grid (from the constant-velocity prediction; no odometry) and, after 5 cm or 0.05 rad
          of motion, its integration at 2.5 cm cells; truncation 4 cells, max range 30 m. The
          scans are read from the bag and turned into first-echo RangeScans beforehand: no
          deserialization, no message conversion, no publishing, no tf.
  hector  HectorMappingRos::scanCallback from its start to the "Iter took" line: the tf wait and
          lookup of the laser mount, projectLaser to a point cloud, the cloud to its data
          container (0.4 to 30 m), the multi-resolution scan match and, after 0.4 m or 0.06 rad
          of motion, the map update on every level. Left out: deserialization of the LaserScan
          (the callback receives it decoded), queueing, and the pose and tf publishing after the
          timer.
EOF
