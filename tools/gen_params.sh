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
table=$("$OFFLINE" --print-params-markdown)
/usr/bin/python3 - "$ROOT/README.md" "$table" <<'PY'
import re, sys
path, table = sys.argv[1], sys.argv[2]
text = open(path).read()
head = "| name | type | default | unit | range | meaning |\n|---|---|---|---|---|---|\n"
new = "<!-- params:begin -->\n" + head + table.strip() + "\n<!-- params:end -->"
text, n = re.subn(r"<!-- params:begin -->.*?<!-- params:end -->", new, text, flags=re.S)
if n != 1:
    sys.exit("README.md has no params:begin/params:end block")
open(path, "w").write(text)
PY
gmapping=$("$OFFLINE" --print-gmapping-markdown)
/usr/bin/python3 - "$ROOT/README.md" "$gmapping" <<'PY'
import re, sys
path, table = sys.argv[1], sys.argv[2]
text = open(path).read()
head = "| GMapping | minor | note |\n|---|---|---|\n"
new = "<!-- gmapping:begin -->\n" + head + table.strip() + "\n<!-- gmapping:end -->"
text, n = re.subn(r"<!-- gmapping:begin -->.*?<!-- gmapping:end -->", new, text, flags=re.S)
if n != 1:
    sys.exit("README.md has no gmapping:begin/gmapping:end block")
open(path, "w").write(text)
PY
msg "regenerated minor/config/slam.yaml and the README parameter and GMapping tables"
