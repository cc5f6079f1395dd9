# Shared by scripts/demo.sh and scripts/test.sh: Debian packages, workspace, build.
# Debian's ROS 1 lives in /usr; a pyenv or venv Python first on PATH lacks catkin_pkg and rospy.
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# The workspace lies beside the repository, not inside: a workspace inside the package it links
# makes a directory loop that rosrun's find reports on every call.
WS=${RC_WORKSPACE:-${REPO}_ws}
# The clang ASan/UBSan build of the unit tests and fuzz targets (scripts/sanitize.sh, fuzz.sh).
SANITIZE_WS=${RC_SANITIZE_WORKSPACE:-${REPO}_ws_sanitize}

PACKAGES="build-essential cmake catkin python3-catkin-pkg ros-core-dev ros-message-generation
  ros-message-runtime libnodeletlib-dev libnodeletlib-tools libtf2-ros-dev libtf2-geometry-msgs-dev
  libtf2-eigen-dev libpcl-dev libpcl-conversions-dev libpcl-msgs-dev libopencv-dev liburdfdom-dev
  python3-rostest libdiagnostic-updater-dev python3-dynamic-reconfigure
  libdynamic-reconfigure-config-init-mutex-dev librosbag-dev python3-rosbag libbenchmark-dev
  libgtest-dev googletest libsensor-msgs-dev libnav-msgs-dev libvisualization-msgs-dev
  libgeometry-msgs-dev libstd-srvs-dev libyaml-cpp-dev libeigen3-dev rosbash
  ros-robot-state-publisher rviz librviz-dev xvfb python3-pil python3-yaml libtopic-tools-dev
  clang libclang-rt-14-dev python3-diagnostic-msgs python3-geometry-msgs"

install_packages() {
  local missing=""
  for p in $PACKAGES; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
  done
  if [ -n "$missing" ]; then
    echo "== installing:$missing"
    local sudo=""
    [ "$(id -u)" -ne 0 ] && sudo=sudo
    $sudo apt-get update
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends $missing
  fi
}

build_workspace() {
  mkdir -p "$WS/src"
  ln -sfn "$REPO" "$WS/src/reflection_classifier"
  echo "== building in $WS"
  (cd "$WS" && catkin_make -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 \
     -j"$(nproc)" "$@")
  # shellcheck disable=SC1091
  source "$WS/devel/setup.bash"
}

# The sanitizer workspace: clang, RC_SANITIZE, only the unit tests, the tools they run and the
# fuzz targets.
build_sanitized_workspace() {
  mkdir -p "$SANITIZE_WS/src"
  ln -sfn "$REPO" "$SANITIZE_WS/src/reflection_classifier"
  echo "== building the sanitizer build in $SANITIZE_WS"
  (cd "$SANITIZE_WS" && CC=clang CXX=clang++ catkin_make -DRC_SANITIZE=ON \
     -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPYTHON_EXECUTABLE=/usr/bin/python3 -j"$(nproc)" "$@")
}

# Every sanitizer finding ends the process with a report; leaks are findings too.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
