"""The GMapping -> minor table of docs/migrating.md is the one in the code
(`slam_offline --print-gmapping-markdown`, from src/node/gmapping_names.cpp), and
every minor name in it is a parameter that `slam_offline --print-params` knows.
tools/gen_params.sh writes the block; these fail when either drifts."""

import os
import re
import subprocess

import pytest

from offline_tool import SLAM_OFFLINE, needs_binary

HERE = os.path.dirname(os.path.realpath(__file__))
MIGRATING = os.path.abspath(os.path.join(HERE, "..", "..", "..", "docs", "migrating.md"))
BEGIN, END = "<!-- gmapping:begin -->", "<!-- gmapping:end -->"
ROW = re.compile(r"^\| `([A-Za-z_]+)` \| (?:`([a-z0-9_]+)`|none) \| (.+) \|$")


def table_rows(text):
    """[(gmapping, minor or None, note)] between the markers; a malformed row fails."""
    assert text.count(BEGIN) == 1 and text.count(END) == 1, \
        "docs/migrating.md needs one gmapping block"
    block = text[text.index(BEGIN) + len(BEGIN):text.index(END)]
    rows = []
    for line in block.strip().splitlines():
        if line.startswith("| GMapping |") or line.startswith("|---"):
            continue
        m = ROW.match(line)
        assert m, "malformed GMapping row: %r" % line
        rows.append((m.group(1), m.group(2), m.group(3)))
    return rows


def code_rows():
    out = subprocess.run([SLAM_OFFLINE, "--print-gmapping-markdown"], stdout=subprocess.PIPE,
                         universal_newlines=True, check=True).stdout
    return table_rows("%s\n%s\n%s" % (BEGIN, out, END))


@needs_binary
def test_migrating_table_is_the_code_table():
    with open(MIGRATING) as f:
        documented = table_rows(f.read())
    assert documented == code_rows(), "run tools/gen_params.sh to rewrite docs/migrating.md's table"


@needs_binary
def test_every_minor_name_is_a_parameter():
    out = subprocess.run([SLAM_OFFLINE, "--print-params"], stdout=subprocess.PIPE,
                         universal_newlines=True, check=True).stdout
    known = {line.split(":", 1)[0] for line in out.splitlines() if ":" in line}
    rows = code_rows()
    assert len(rows) > 30
    for gmapping, minor_name, _ in rows:
        assert minor_name is None or minor_name in known, (gmapping, minor_name)


@needs_binary
def test_slam_offline_names_the_equivalent(tmp_path):
    res = subprocess.run([SLAM_OFFLINE, "--print-params", "_delta:=0.05", "_xmin:=-10"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
    assert res.returncode == 2
    assert "unknown parameter 'delta': GMapping's 'delta' is minor's 'resolution'" in res.stderr
    assert "GMapping's 'xmin' has no equivalent in minor" in res.stderr


def test_the_comparison_catches_an_edit():
    text = "%s\n| GMapping | minor | note |\n|---|---|---|\n| `delta` | `resolution` | x |\n%s" % (
        BEGIN, END)
    assert table_rows(text) == [("delta", "resolution", "x")]
    assert table_rows(text.replace("`resolution`", "none")) == [("delta", None, "x")]
    with pytest.raises(AssertionError):
        table_rows(text.replace("| x |", "x |"))
    with pytest.raises(AssertionError):
        table_rows(text.replace(END, ""))
