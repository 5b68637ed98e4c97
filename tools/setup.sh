#!/usr/bin/env bash
# One set-up entry point: install what is missing, make the catkin workspace
# under build/ws (ignored by git), and build the package in it.
#   tools/setup.sh            install + build
#   tools/setup.sh --no-build install only
set -euo pipefail
. "$(dirname "$0")/common.sh"

# Debian 12 package names, and the ros-noetic / Ubuntu 20.04 equivalents.
DEBIAN_PKGS=(
  ros-core-dev rosbash rosout catkin python3-rospy python3-roslaunch
  python3-rostest python3-rostopic python3-rosnode python3-rosbag python3-roslz4
  libsensor-msgs-dev libnav-msgs-dev libgeometry-msgs-dev libvisualization-msgs-dev
  python3-sensor-msgs python3-nav-msgs python3-geometry-msgs python3-std-srvs
  python3-rosgraph-msgs python3-diagnostic-msgs python3-visualization-msgs
  libtf2-ros-dev python3-tf2-ros librosbag-dev libdiagnostic-updater-dev libstd-srvs-dev
  libeigen3-dev libyaml-cpp-dev libceres-dev libgtest-dev rviz catkin-lint clang-format cppcheck
  python3-numpy python3-yaml python3-pytest python3-matplotlib xvfb imagemagick
  g++ cmake make
)
NOETIC_PKGS=(
  ros-noetic-ros-core ros-noetic-rosbash ros-noetic-rosout ros-noetic-catkin
  ros-noetic-rospy ros-noetic-roslaunch ros-noetic-rostest ros-noetic-rostopic
  ros-noetic-rosnode ros-noetic-rosbag ros-noetic-roslz4
  ros-noetic-sensor-msgs ros-noetic-nav-msgs ros-noetic-geometry-msgs
  ros-noetic-visualization-msgs ros-noetic-std-srvs ros-noetic-rosgraph-msgs
  ros-noetic-diagnostic-msgs ros-noetic-tf2-ros ros-noetic-diagnostic-updater ros-noetic-rviz
  libeigen3-dev libyaml-cpp-dev libceres-dev libgtest-dev python3-catkin-lint clang-format cppcheck
  python3-numpy python3-yaml python3-pytest python3-matplotlib xvfb imagemagick
  g++ cmake make
)

installed() {
  dpkg-query -W -f='${Status}\n' "$1" 2>/dev/null | grep -q '^install ok installed'
}

install_missing() {
  local pkgs missing=()
  if [ "$ROS_FLAVOUR" = noetic ]; then pkgs=("${NOETIC_PKGS[@]}"); else pkgs=("${DEBIAN_PKGS[@]}"); fi
  for p in "${pkgs[@]}"; do installed "$p" || missing+=("$p"); done
  if [ ${#missing[@]} -eq 0 ]; then
    msg "system packages: all present"
    return
  fi
  msg "installing ${#missing[@]} missing packages: ${missing[*]}"
  command -v apt-get >/dev/null || die "apt-get not found; install by hand: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  # A fresh machine has no package lists yet; refresh once, then install.
  as_root apt-get update -qq || msg "apt-get update failed; trying with the lists we have"
  as_root apt-get install -y -qq --no-install-recommends "${missing[@]}" \
    || die "apt-get install failed for: ${missing[*]}"
}

make_workspace() {
  mkdir -p "$WS/src"
  if [ ! -e "$WS/src/minor" ]; then
    ln -s "$ROOT/minor" "$WS/src/minor"
  fi
  if [ ! -e "$WS/src/CMakeLists.txt" ]; then
    local toplevel
    toplevel=$(ls /usr/share/catkin/cmake/toplevel.cmake /opt/ros/noetic/share/catkin/cmake/toplevel.cmake 2>/dev/null | head -n1 || true)
    [ -n "$toplevel" ] || die "catkin's toplevel.cmake not found; is catkin installed?"
    ln -s "$toplevel" "$WS/src/CMakeLists.txt"
  fi
}

build() {
  source_ros
  msg "building in $WS"
  (cd "$WS" && catkin_make -DPYTHON_EXECUTABLE=/usr/bin/python3 \
      -DCMAKE_BUILD_TYPE="${CMAKE_BUILD_TYPE:-Release}" \
      -DCATKIN_ENABLE_TESTING=ON "$@" -j"$(nproc)") \
    > "$WS/build.log" 2>&1 || { tail -n 60 "$WS/build.log" >&2; die "build failed (full log: $WS/build.log)"; }
  msg "build ok"
}

install_missing
[ "${1:-}" = "--no-build" ] && exit 0
make_workspace
build "${@:1}"
