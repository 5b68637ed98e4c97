"""The launch files' helpers, without a master: in_terminal (teleop's terminal, or the
one roslaunch runs in, or a clear refusal) and tf_relay's filter (a replayed bag's own
map -> odom dropped, the odometry kept)."""

import importlib.machinery
import importlib.util
import os
import subprocess
import sys
import types

import pytest

PKG = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def load_script(name):
    path = os.path.join(PKG, "scripts", name)
    loader = importlib.machinery.SourceFileLoader(name.replace("-", "_"), path)
    spec = importlib.util.spec_from_loader(loader.name, loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


in_terminal = load_script("in_terminal")


def which_only(*names):
    return lambda prog: "/usr/bin/" + prog if prog in names else None


def test_terminal_that_exists_wraps_the_command():
    cmd, note = in_terminal.plan("xterm -e", ["/x/teleop_keyboard", "__name:=teleop"], False,
                                 which=which_only("xterm"))
    assert cmd == ["xterm", "-e", "/x/teleop_keyboard", "__name:=teleop"] and note is None
    cmd, _ = in_terminal.plan("gnome-terminal --", ["t"], False, which=which_only("gnome-terminal"))
    assert cmd == ["gnome-terminal", "--", "t"]


def test_no_terminal_runs_in_place():
    cmd, note = in_terminal.plan("", ["/x/teleop_keyboard"], True, which=which_only())
    assert cmd == ["/x/teleop_keyboard"] and note is None


def test_missing_terminal_falls_back_to_roslaunchs_own_and_says_so():
    cmd, note = in_terminal.plan("xterm -e", ["/x/teleop_keyboard"], True, which=which_only())
    assert cmd == ["/x/teleop_keyboard"]
    assert "'xterm' is not installed" in note and "this terminal" in note


def test_missing_terminal_and_no_tty_is_refused_with_the_choices():
    cmd, note = in_terminal.plan("xterm -e", ["/x/teleop_keyboard"], False, which=which_only())
    assert cmd is None
    assert "'xterm' is not installed" in note and "terminal:=''" in note


def test_the_script_exits_1_with_the_message(tmp_path):
    env = dict(os.environ, PATH=str(tmp_path))   # no xterm, and stdin is not a terminal
    res = subprocess.run([sys.executable, os.path.join(PKG, "scripts", "in_terminal"),
                          "no-such-terminal -e", "/bin/true"], stdin=subprocess.DEVNULL,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         universal_newlines=True, env=env)
    assert res.returncode == 1
    assert "terminal program 'no-such-terminal' is not installed" in res.stderr


def _transform(parent, child):
    header = types.SimpleNamespace(frame_id=parent)
    return types.SimpleNamespace(header=header, child_frame_id=child)


def test_tf_relay_drops_the_map_frames_transforms_only():
    try:
        relay = load_script("tf_relay")
    except ImportError as e:
        pytest.skip("no rospy: %s" % e)
    ts = [_transform("map", "odom"), _transform("odom", "base_footprint"),
          _transform("/map", "map1"), _transform("base_footprint", "base_scan"),
          _transform("map", "base_footprint")]
    kept = relay.kept(ts, "map")
    assert [(t.header.frame_id, t.child_frame_id) for t in kept] == [
        ("odom", "base_footprint"), ("base_footprint", "base_scan")]
    assert len(relay.kept(ts, "world")) == len(ts)


def test_serve_map_message_is_the_saved_map(tmp_path):
    try:
        serve_map = load_script("serve_map")
    except ImportError as e:
        pytest.skip("no rospy: %s" % e)
    import numpy as np
    import rospy
    from minor import map_io
    occ = np.full((3, 4), -1, dtype=np.int8)
    occ[0, 0] = 100   # the origin's cell: first in the message
    occ[2, 3] = 0
    yaml_path = map_io.write_map(str(tmp_path / "m"), occ, 0.1, (-1.0, -2.0, 0.0))
    msg = serve_map.to_message(map_io.load_map(yaml_path), "map", rospy.Time(5))
    assert (msg.info.width, msg.info.height) == (4, 3)
    assert msg.info.resolution == pytest.approx(0.1)
    assert (msg.info.origin.position.x, msg.info.origin.position.y) == (-1.0, -2.0)
    assert msg.data[0] == 100 and msg.data[-1] == 0 and msg.data[1] == -1
    assert msg.header.frame_id == "map"
