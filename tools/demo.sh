#!/usr/bin/env bash
# Quick-start command 1: install what is missing, build, then run PF-TinySLAM
# headless on the built-in simulated TurtleBot3 world and write the map and a
# scored report. Extra arguments go to demo.launch (e.g. world:=room particles:=30).
set -euo pipefail
. "$(dirname "$0")/common.sh"

bash "$ROOT/tools/setup.sh"
source_ros
OUT="${MINOR_DEMO_OUT:-$ROOT/output/demo-$(date +%Y%m%d-%H%M%S)}"
mkdir -p "$OUT"
export ROS_HOME="$OUT/ros"
msg "running the demo; output in $OUT"
# A private master port, so that a roscore the user already runs is left alone.
export ROS_MASTER_URI="http://localhost:${MINOR_DEMO_PORT:-11399}"
roslaunch --screen -p "${ROS_MASTER_URI##*:}" minor demo.launch out:="$OUT" "$@" 2>&1 \
  | grep -v -E "^\s*$|TF_REPEATED_DATA|at line [0-9]+ in" | tee "$OUT/demo.log" | grep -E "minor demo|^[A-Z].*  |scores|error|ERROR" || true
test -f "$OUT/scores.json" || die "the demo did not finish; see $OUT/demo.log"
msg "map: $OUT/map.png ($OUT/map.yaml + map.pgm for map_server)"
msg "report: $OUT/report.md"
echo "$OUT"
