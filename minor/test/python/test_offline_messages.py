"""What slam_offline says on a healthy run, and what it writes for evaluate: a
bag laid out as a real recording is (scans before the first odometry, repeated
transforms) gives no warning, nor does FR079 (its laser mount is on /tf and
/tf_static at one stamp); progress is a line every 10 % off a terminal and nothing with --quiet;
one line names the files saved; the map YAML says when its first scan was."""

import os
import re
import subprocess

import pytest
import yaml

from offline_tool import SLAM_OFFLINE, needs_binary

HERE = os.path.dirname(os.path.realpath(__file__))
FR079_BAG = os.path.abspath(os.path.join(HERE, "..", "..", "..", "..", "shared", "data",
                                         "fr079.bag"))

PROGRESS = re.compile(r"^slam_offline: \d+ of \d+ scans \((\d+) %\)", re.M)
ALARM = re.compile(r"TF_REPEATED_DATA|does not exist|no transform|Warning|warning|error", re.I)


@pytest.fixture(scope="module")
def recorded_bag(tmp_path_factory):
    try:
        import make_test_bag
        import rosbag
    except ImportError as e:
        pytest.skip("cannot make the test bag: %s" % e)
    folder = tmp_path_factory.mktemp("offline_messages")
    clean, bag_path = str(folder / "clean.bag"), str(folder / "recorded.bag")
    make_test_bag.write_bag(clean, duration=20.0, seed=1)
    odom_seen = 0
    with rosbag.Bag(clean) as src, rosbag.Bag(bag_path, "w") as dst:
        for topic, msg, t in src.read_messages():
            if topic == "/tf":
                odom_seen += 1
                if odom_seen <= 3:
                    continue  # the recorder heard the first scans before any odometry
                dst.write(topic, msg, t)
                dst.write(topic, msg, t)  # and some transforms twice
            else:
                dst.write(topic, msg, t)
    return bag_path


def _run(*args):
    return subprocess.run([SLAM_OFFLINE] + [str(a) for a in args], stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, universal_newlines=True, timeout=300)


@needs_binary
def test_a_recorded_bag_gives_no_warning_and_progress_every_tenth(recorded_bag, tmp_path):
    res = _run("--bag", recorded_bag, "--out", tmp_path)
    assert res.returncode == 0, res.stderr
    alarms = [line for line in res.stderr.splitlines() if ALARM.search(line)]
    assert not alarms, res.stderr
    # stderr is a pipe here, not a terminal: one line at each 10 %.
    assert [int(p) for p in PROGRESS.findall(res.stderr)] == list(range(10, 101, 10))
    summary = yaml.safe_load(open(os.path.join(tmp_path, "summary.yaml")))
    assert summary["scans_without_tf"] >= 1  # the early scans were counted, not shown
    saved = [line for line in res.stdout.splitlines() if line.startswith("slam_offline: saved")]
    assert len(saved) == 1, res.stdout
    for name in ("map.pgm", "map.yaml", "map.png", "map.minorgrid", "trajectory.csv",
                 "trajectory.tum", "closures.csv", "summary.yaml", "params.yaml"):
        assert name in saved[0]
        assert os.path.isfile(os.path.join(tmp_path, name)), name


@needs_binary
def test_quiet_prints_no_progress(recorded_bag, tmp_path):
    res = _run("--bag", recorded_bag, "--out", tmp_path, "--quiet")
    assert res.returncode == 0, res.stderr
    assert not PROGRESS.search(res.stderr), res.stderr


@needs_binary
def test_map_yaml_says_when_the_first_scan_was(recorded_bag, tmp_path):
    res = _run("--bag", recorded_bag, "--out", tmp_path, "--quiet")
    assert res.returncode == 0, res.stderr
    meta = yaml.safe_load(open(os.path.join(tmp_path, "map.yaml")))
    with open(os.path.join(tmp_path, "trajectory.csv")) as f:
        first = f.read().splitlines()[1].split(",")
    assert meta["first_scan_stamp"] == pytest.approx(float(first[0]), abs=1e-6)
    assert [float(v) for v in first[1:]] == [0.0, 0.0, 0.0]  # the map frame's pose
    # map_server's keys are all there, as map_saver writes them.
    assert meta["image"] == "map.pgm" and meta["negate"] == 0
    assert meta["occupied_thresh"] == 0.65 and meta["free_thresh"] == 0.196


@needs_binary
@pytest.mark.skipif(not os.path.isfile(FR079_BAG), reason="needs ../shared/data/fr079.bag")
def test_fr079_gives_no_tf2_warning(tmp_path):
    res = _run("--bag", FR079_BAG, "--out", tmp_path, "--quiet", "_base_frame:=base_link")
    assert res.returncode == 0, res.stderr
    assert "TF_REPEATED_DATA" not in res.stderr, res.stderr
    alarms = [line for line in res.stderr.splitlines() if ALARM.search(line)]
    assert not alarms, res.stderr
