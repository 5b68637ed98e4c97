"""The parameter defaults agree in three places (no ROS master):

  * the code: `slam_offline --print-params` (name: value lines, from visitParams),
  * the shipped minor/config/slam.yaml (exactly the defaults, name: value per line),
  * the parameter table of docs/ros_api.md between <!-- params:begin --> and
    <!-- params:end -->, rows | `~name` | type | `default` | unit | range | meaning |
    (tools/gen_params.sh writes it)

Same names, same values (numbers compared numerically). The last tests check
that the comparison itself catches a real mismatch, on edited temporary copies.
"""

import math
import os
import re
import subprocess

import pytest
import yaml

from offline_tool import SLAM_OFFLINE, needs_binary

HERE = os.path.dirname(os.path.realpath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
CONFIG = os.path.join(REPO, "minor", "config", "slam.yaml")
ROS_API = os.path.join(REPO, "docs", "ros_api.md")
ROS_API_NAME = "docs/ros_api.md"
BEGIN, END = "<!-- params:begin -->", "<!-- params:end -->"
ROW = re.compile(r"^\s*\|\s*`~([A-Za-z0-9_]+)`\s*\|\s*([A-Za-z0-9_]+)\s*\|\s*`([^`]*)`\s*\|")
TYPES = {"bool": (bool,), "int": (int,), "double": (int, float), "string": (str,)}


def _value(text):
    """A scalar as YAML reads it: 0.05 -> float, 10 -> int, true -> bool, map -> str."""
    v = yaml.safe_load(text) if text.strip() else ""
    if isinstance(v, str):
        try:
            return float(v)   # YAML 1.1 reads 5e-2 as a string; C++ streams may print it
        except ValueError:
            pass
    return "" if v is None else v


def parse_name_value(text, where):
    """Ordered [(name, value)] of `name: value` lines; comments and blanks skipped."""
    out = []
    for number, line in enumerate(text.splitlines(), 1):
        stripped = line.split(" #", 1)[0].rstrip()
        if not stripped.strip() or stripped.lstrip().startswith("#") or stripped.strip() == "---":
            continue
        name, sep, value = stripped.partition(":")
        assert sep and name.strip() and not line[0].isspace(), \
            "%s:%d: not a 'name: value' line: %r" % (where, number, line)
        out.append((name.strip(), _value(value)))
    return out


def parse_table(text, where=ROS_API):
    """Ordered [(name, value, type)] of the table rows between the markers."""
    lines = text.splitlines()
    begins = [i for i, l in enumerate(lines) if BEGIN in l]
    ends = [i for i, l in enumerate(lines) if END in l]
    assert len(begins) == 1 and len(ends) == 1 and begins[0] < ends[0], \
        "%s: needs one %s line followed by one %s line" % (where, BEGIN, END)
    rows = []
    for line in lines[begins[0] + 1:ends[0]]:
        m = ROW.match(line)
        if m:
            rows.append((m.group(1), _value(m.group(3)), m.group(2)))
        elif line.strip().startswith("| `"):
            raise AssertionError("%s: malformed parameter row: %r" % (where, line))
    assert rows, "%s: no parameter rows between the markers" % where
    return rows


def same_value(a, b):
    if isinstance(a, bool) or isinstance(b, bool):
        return isinstance(a, bool) and isinstance(b, bool) and a == b
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return math.isclose(float(a), float(b), rel_tol=1e-9, abs_tol=1e-12)
    return str(a) == str(b)


def mismatches(reference, other, other_name, reference_name="code"):
    """Differences of [(name, value)] `other` from `reference`, as readable strings."""
    problems = []
    ref, oth = dict(reference), dict(other)
    for seq, label in ((reference, reference_name), (other, other_name)):
        names = [n for n, _ in seq]
        dups = sorted({n for n in names if names.count(n) > 1})
        if dups:
            problems.append("%s lists %s more than once" % (label, ", ".join(dups)))
    for name in ref:
        if name not in oth:
            problems.append("%s lacks %s (%s: %r)" % (other_name, name, reference_name, ref[name]))
        elif not same_value(ref[name], oth[name]):
            problems.append("%s: %s is %r, %s: %r"
                            % (other_name, name, oth[name], reference_name, ref[name]))
    for name in oth:
        if name not in ref:
            problems.append("%s has %s, which %s does not have" % (other_name, name, reference_name))
    return problems


def read(path, hint):
    if not os.path.isfile(path):
        pytest.fail("%s does not exist; %s" % (path, hint))
    with open(path) as f:
        return f.read()


@pytest.fixture(scope="module")
def code_defaults():
    res = subprocess.run([SLAM_OFFLINE, "--print-params"], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, universal_newlines=True, timeout=60)
    assert res.returncode == 0, res.stderr
    params = parse_name_value(res.stdout, "slam_offline --print-params")
    assert len(params) > 20, res.stdout
    return params


def config_params(path=None):
    path = path or CONFIG
    return parse_name_value(read(path, "it must hold the defaults: slam_offline --print-params"),
                            path)


def table_rows(path=None):
    path = path or ROS_API
    return parse_table(read(path, "its parameter table comes from "
                                  "slam_offline --print-params-markdown"), path)


@needs_binary
def test_config_holds_the_code_defaults(code_defaults):
    problems = mismatches(code_defaults, config_params(), "config/slam.yaml",
                          "slam_offline --print-params")
    assert not problems, "\n".join(problems)


@needs_binary
def test_ros_api_table_holds_the_code_defaults(code_defaults):
    rows = table_rows()
    problems = mismatches(code_defaults, [(n, v) for n, v, _ in rows], ROS_API_NAME,
                          "slam_offline --print-params")
    assert not problems, "\n".join(problems)


def test_ros_api_types_match_values():
    for name, value, type_name in table_rows():
        assert type_name in TYPES, \
            "%s: ~%s has unknown type %r" % (ROS_API_NAME, name, type_name)
        ok = isinstance(value, TYPES[type_name]) and (type_name == "bool") == isinstance(value, bool)
        assert ok, "%s: ~%s is %s but its default is %r" % (ROS_API_NAME, name, type_name, value)


def test_config_agrees_with_ros_api_table():
    # Needs no binary: the two documents against each other.
    problems = mismatches(config_params(), [(n, v) for n, v, _ in table_rows()], ROS_API_NAME,
                          "config/slam.yaml")
    assert not problems, "\n".join(problems)


# --- the comparison catches real mismatches -----------------------------------

SAMPLE = [("map_frame", "map"), ("use_odom", True), ("particles", 10), ("resolution", 0.05),
          ("sigma_theta", 20.0), ("map_file", "minor_map")]


def _sample_table():
    rows = ["| `~%s` | %s | `%s` | - | something |"
            % (n, "bool" if isinstance(v, bool) else "int" if isinstance(v, int)
               else "double" if isinstance(v, float) else "string",
               ("true" if v else "false") if isinstance(v, bool) else v)
            for n, v in SAMPLE]
    return "\n".join(["# x", "| name | type | default | unit | meaning |", "|-|-|-|-|-|",
                      BEGIN] + rows + [END, ""])


def test_comparison_accepts_equal_numbers_in_other_spellings(tmp_path):
    p = tmp_path / "slam.yaml"
    p.write_text("# comment\nmap_frame: map\nuse_odom: true\nparticles: 10.0\nresolution: 5e-2\n"
                 "sigma_theta: 20\nmap_file: minor_map\n")
    assert mismatches(SAMPLE, config_params(str(p)), "copy") == []
    r = tmp_path / "ros_api.md"
    r.write_text(_sample_table())
    assert mismatches(SAMPLE, [(n, v) for n, v, _ in table_rows(str(r))], "copy") == []


@pytest.mark.parametrize("edit, expect", [
    (lambda t: t.replace("particles: 10", "particles: 11"), "particles"),
    (lambda t: t.replace("resolution: 0.05\n", ""), "resolution"),
    (lambda t: t + "no_such_param: 1\n", "no_such_param"),
    (lambda t: t.replace("use_odom: true", "use_odom: false"), "use_odom"),
    (lambda t: t.replace("map_file: ", "map_file: other"), "map_file"),
    (lambda t: t + "particles: 10\n", "more than once"),
])
def test_comparison_catches_config_mismatch(tmp_path, edit, expect):
    # The shipped file when it exists (and has the sample's names), else a sample.
    text = "".join("%s: %s\n" % (n, ("true" if v else "false") if isinstance(v, bool) else v)
                   for n, v in SAMPLE)
    if os.path.isfile(CONFIG):
        with open(CONFIG) as f:
            real = f.read()
        if all(re.search(r"^%s: " % re.escape(n), real, re.M) for n, _ in SAMPLE):
            text = real
    original, edited = tmp_path / "original.yaml", tmp_path / "edited.yaml"
    original.write_text(text)
    edited.write_text(edit(text))
    assert edit(text) != text, "the edit did not apply"
    reference = config_params(str(original))
    assert mismatches(reference, reference, "copy") == []
    problems = mismatches(reference, config_params(str(edited)), "copy")
    assert any(expect in pr for pr in problems), problems


@pytest.mark.parametrize("edit, expect", [
    (lambda t: t.replace("`10`", "`12`"), "particles"),
    (lambda t: t.replace("`0.05`", "`0.1`", 1), "resolution"),
    (lambda t: "\n".join(l for l in t.splitlines() if "`~map_file`" not in l), "map_file"),
])
def test_comparison_catches_table_mismatch(tmp_path, edit, expect):
    r = tmp_path / "ros_api.md"
    r.write_text(edit(_sample_table()))
    problems = mismatches(SAMPLE, [(n, v) for n, v, _ in table_rows(str(r))], "copy")
    assert any(expect in pr for pr in problems), problems


def test_table_without_markers_is_an_error(tmp_path):
    r = tmp_path / "ros_api.md"
    r.write_text(_sample_table().replace(END, ""))
    with pytest.raises(AssertionError):
        parse_table(r.read_text(), str(r))
