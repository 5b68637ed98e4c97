#!/usr/bin/env bash
# Regenerates minor/config/slam.yaml and the parameter table of docs/ros_api.md
# from the defaults compiled into the node (slam_params.h), so the three never
# drift, the GMapping -> minor table of docs/migrating.md from
# src/node/gmapping_names.cpp, and localization_node's parameter table and
# amcl -> minor table of docs/localization.md from localization_params.h and
# src/node/amcl_names.cpp.
set -euo pipefail
. "$(dirname "$0")/common.sh"
OFFLINE="$WS/devel/lib/minor/slam_offline"
[ -x "$OFFLINE" ] || bash "$ROOT/tools/setup.sh"
{
  echo "# PF-TinySLAM defaults for a TurtleBot3 burger with an LDS-01 (360 beams, 3.5 m)."
  echo "# Exactly the node's built-in defaults (tools/gen_params.sh writes this file; a test"
  echo "# checks that it, the code and the table in docs/ros_api.md agree)."
  "$OFFLINE" --print-params
} > "$ROOT/minor/config/slam.yaml"
# Replaces the <!-- NAME:begin --> ... <!-- NAME:end --> block of FILE (relative
# to the repository root) with a table: the header row, its separator, the rows.
replace_block() {  # FILE NAME HEADER-ROW TABLE
  /usr/bin/python3 - "$ROOT/$1" "$2" "$3" "$4" <<'PY'
import os, re, sys
path, name, header, table = sys.argv[1:5]
where = os.path.relpath(path)
if not os.path.isfile(path):
    sys.exit("%s does not exist" % where)
text = open(path).read()
cols = header.count("|") - 1
head = header + "\n" + "|---" * cols + "|\n"
new = "<!-- %s:begin -->\n" % name + head + table.strip() + "\n<!-- %s:end -->" % name
text, n = re.subn(r"<!-- %s:begin -->.*?<!-- %s:end -->" % (name, name), new, text, flags=re.S)
if n != 1:
    sys.exit("%s has no %s:begin/%s:end block" % (where, name, name))
open(path, "w").write(text)
PY
}
replace_block docs/ros_api.md params "| name | type | default | unit | range | meaning |" \
  "$("$OFFLINE" --print-params-markdown)"
replace_block docs/migrating.md gmapping "| GMapping | minor | note |" \
  "$("$OFFLINE" --print-gmapping-markdown)"
replace_block docs/localization.md localization_params \
  "| name | type | default | unit | range | meaning |" \
  "$("$OFFLINE" --print-localization-markdown)"
# --print-amcl-markdown writes its own header row and separator: the block's are used.
replace_block docs/localization.md amcl "| amcl | minor | note |" \
  "$("$OFFLINE" --print-amcl-markdown | tail -n +3)"
msg "regenerated minor/config/slam.yaml, the parameter table (docs/ros_api.md), the GMapping table (docs/migrating.md) and localization's parameter and amcl tables (docs/localization.md)"
