"""localization_node's two tables in docs/localization.md are the code's:

  * the parameter table between <!-- localization_params:begin/end -->, rows
    | `~name` | type | `default` | unit | range | meaning |, is
    `slam_offline --print-localization-markdown` (from localization_params.h, with
    the defaults as the node loads them),
  * the amcl -> minor table between <!-- amcl:begin/end --> is
    `slam_offline --print-amcl-markdown` (from src/node/amcl_names.cpp), and every
    minor name in it is a parameter the node reads (its own or mapping's).

tools/gen_params.sh writes both blocks; these fail when a parameter is declared
in the code but missing from the table, or its default differs. The last tests
check that the comparison catches such edits.
"""

import os
import re
import subprocess

import pytest

from offline_tool import SLAM_OFFLINE, needs_binary
from test_params_agree import mismatches, _value

HERE = os.path.dirname(os.path.realpath(__file__))
LOCALIZATION = os.path.abspath(os.path.join(HERE, "..", "..", "..", "docs", "localization.md"))
DOC = "docs/localization.md"
PARAM_ROW = re.compile(
    r"^\| `~([A-Za-z0-9_]+)` \| (bool|int|double|string) \| `([^`]*)` \| ([^|]*) \| ([^|]*) \| (.+) \|$")
AMCL_ROW = re.compile(r"^\| `([A-Za-z0-9_]+)` \| (?:`([a-z0-9_]+)`|none) \| (.+) \|$")


def block(text, name, where=DOC):
    begin, end = "<!-- %s:begin -->" % name, "<!-- %s:end -->" % name
    assert text.count(begin) == 1 and text.count(end) == 1 and text.index(begin) < text.index(end), \
        "%s needs one %s line followed by one %s line" % (where, begin, end)
    lines = text[text.index(begin) + len(begin):text.index(end)].strip().splitlines()
    # The header row and its separator, as gen_params.sh writes them.
    return [l for l in lines if not l.startswith("|---") and not l.startswith("| name |")
            and not l.startswith("| amcl |")]


def rows(text, name, pattern, where=DOC):
    """The groups of every row of block `name`; a malformed row fails."""
    out = []
    for line in block(text, name, where):
        m = pattern.match(line)
        assert m, "%s: malformed %s row: %r" % (where, name, line)
        out.append(m.groups())
    return out


def param_rows(text, where=DOC):
    """[(name, type, default, unit, range, meaning)]."""
    out = rows(text, "localization_params", PARAM_ROW, where)
    assert out, "%s: no parameter rows between the markers" % where
    return out


def amcl_rows(text, where=DOC):
    """[(amcl, minor or None, note)]."""
    return rows(text, "amcl", AMCL_ROW, where)


def defaults(rows):
    """[(name, value)], `unset` kept as the word (an unset start pose)."""
    return [(r[0], r[2] if r[2] == "unset" else _value(r[2])) for r in rows]


def run(*args):
    return subprocess.run([SLAM_OFFLINE] + list(args), stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, universal_newlines=True, check=True,
                          timeout=60).stdout


def code_param_rows():
    return param_rows("<!-- localization_params:begin -->\n%s<!-- localization_params:end -->"
                      % run("--print-localization-markdown"), "--print-localization-markdown")


def documented():
    with open(LOCALIZATION) as f:
        return f.read()


@needs_binary
def test_parameter_table_holds_every_declared_parameter_and_its_default():
    code, doc = code_param_rows(), param_rows(documented())
    assert len(code) > 20
    problems = mismatches(defaults(code), defaults(doc), DOC, "slam_offline "
                          "--print-localization-markdown")
    assert not problems, "\n".join(problems) + "\n(run tools/gen_params.sh)"
    assert doc == code, "a row's type, unit, range or meaning differs: run tools/gen_params.sh"


@needs_binary
def test_amcl_table_is_the_code_table():
    code = amcl_rows("<!-- amcl:begin -->\n%s<!-- amcl:end -->" % run("--print-amcl-markdown"),
                     "--print-amcl-markdown")
    assert len(code) > 30
    assert amcl_rows(documented()) == code, \
        "run tools/gen_params.sh to rewrite docs/localization.md's amcl table"


@needs_binary
def test_every_minor_name_in_the_amcl_table_is_read_by_the_node():
    mapping = {line.split(":", 1)[0] for line in run("--print-params").splitlines() if ":" in line}
    own = {r[0] for r in code_param_rows()}
    for amcl, minor_name, _ in amcl_rows(documented()):
        assert minor_name is None or minor_name in mapping | own, (amcl, minor_name)


# --- the comparison catches real mismatches -----------------------------------

SAMPLE = "\n".join([
    "# x", "<!-- localization_params:begin -->",
    "| name | type | default | unit | range | meaning |", "|---|---|---|---|---|---|",
    "| `~map` | string | `\"\"` | - | not empty | the map |",
    "| `~initial_pose_x` | double | `unset` | m | [-1000000, 1000000] or unset | start x |",
    "| `~localization_particles` | int | `2` | - | [1, 1000] | particles |",
    "| `~update_min_d` | double | `0.05` | m | [0, 10] | travel |",
    "<!-- localization_params:end -->",
    "<!-- amcl:begin -->", "| amcl | minor | note |", "|---|---|---|",
    "| `kld_err` | none | no KLD sampling |",
    "| `update_min_d` | `update_min_d` | the same |",
    "<!-- amcl:end -->", ""])


def test_sample_parses():
    rows = param_rows(SAMPLE, "sample")
    assert defaults(rows) == [("map", ""), ("initial_pose_x", "unset"),
                              ("localization_particles", 2), ("update_min_d", 0.05)]
    assert amcl_rows(SAMPLE, "sample") == [("kld_err", None, "no KLD sampling"),
                                           ("update_min_d", "update_min_d", "the same")]


@pytest.mark.parametrize("edit, expect", [
    (lambda t: t.replace("`2`", "`3`"), "localization_particles"),
    (lambda t: t.replace("`0.05`", "`0.2`"), "update_min_d"),
    (lambda t: t.replace("`unset`", "`0`"), "initial_pose_x"),
    (lambda t: "\n".join(l for l in t.splitlines() if "`~map`" not in l), "lacks map"),
])
def test_comparison_catches_a_missing_row_or_another_default(edit, expect):
    code = defaults(param_rows(SAMPLE, "sample"))
    assert mismatches(code, code, "copy") == []
    problems = mismatches(code, defaults(param_rows(edit(SAMPLE), "edited")), "copy")
    assert any(expect in p for p in problems), problems


def test_malformed_rows_and_missing_markers_fail():
    with pytest.raises(AssertionError):
        param_rows(SAMPLE.replace("| `~map` | string |", "| `~map` | text |"), "edited")
    with pytest.raises(AssertionError):
        param_rows(SAMPLE.replace("<!-- localization_params:end -->", ""), "edited")
    with pytest.raises(AssertionError):
        amcl_rows(SAMPLE.replace("| the same |", "the same |"), "edited")
