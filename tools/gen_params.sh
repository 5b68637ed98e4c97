#!/usr/bin/env bash
# Regenerates minor/config/slam.yaml and the README's parameter table from the
# defaults compiled into the node (slam_params.h), so the three never drift, and
# the README's GMapping -> minor table from src/node/gmapping_names.cpp.
set -euo pipefail
. "$(dirname "$0")/common.sh"
OFFLINE="$WS/devel/lib/minor/slam_offline"
[ -x "$OFFLINE" ] || bash "$ROOT/tools/setup.sh"
{
  echo "# PF-TinySLAM defaults for a TurtleBot3 burger with an LDS-01 (360 beams, 3.5 m)."
  echo "# Exactly the node's built-in defaults (tools/gen_params.sh writes this file; a test"
  echo "# checks that it, the code and the README agree)."
  "$OFFLINE" --print-params
} > "$ROOT/minor/config/slam.yaml"
# Replaces the README's <!-- NAME:begin --> ... <!-- NAME:end --> block with a table.
replace_block() {  # NAME HEADER-ROW TABLE
  /usr/bin/python3 - "$ROOT/README.md" "$1" "$2" "$3" <<'PY'
import re, sys
path, name, header, table = sys.argv[1:5]
text = open(path).read()
cols = header.count("|") - 1
head = header + "\n" + "|---" * cols + "|\n"
new = "<!-- %s:begin -->\n" % name + head + table.strip() + "\n<!-- %s:end -->" % name
text, n = re.subn(r"<!-- %s:begin -->.*?<!-- %s:end -->" % (name, name), new, text, flags=re.S)
if n != 1:
    sys.exit("README.md has no %s:begin/%s:end block" % (name, name))
open(path, "w").write(text)
PY
}
replace_block params "| name | type | default | unit | range | meaning |" \
  "$("$OFFLINE" --print-params-markdown)"
replace_block gmapping "| GMapping | minor | note |" "$("$OFFLINE" --print-gmapping-markdown)"
msg "regenerated minor/config/slam.yaml and the README parameter and GMapping tables"
