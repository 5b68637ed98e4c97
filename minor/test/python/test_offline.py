"""slam_offline end to end (no ROS master): determinism, bad input, a real bag.

The binary is what minor.binaries.find_slam_offline finds ($MINOR_SLAM_OFFLINE, else
<repo>/build/ws/devel/lib/minor/slam_offline, else `catkin_find minor slam_offline`, else
the PATH); the tests skip if it is not built.
The synthetic bag comes from minor/test/support/make_test_bag.py.
"""

import os
import subprocess

import numpy as np
import pytest

from minor.map_io import load_map
from offline_tool import SLAM_OFFLINE, needs_binary

HERE = os.path.dirname(os.path.realpath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
BREEZY_BAG = os.path.abspath(os.path.join(REPO, "..", "shared", "data", "breezy_exp2.bag"))
BREEZY_SCANS = 641


def run(*args, timeout=300):
    return subprocess.run([SLAM_OFFLINE] + [str(a) for a in args], stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, universal_newlines=True, timeout=timeout)


def read_summary(out_dir):
    summary = {}
    with open(os.path.join(out_dir, "summary.yaml")) as f:
        for line in f:
            key, _, value = line.partition(":")
            summary[key.strip()] = value.strip()
    return summary


def trajectory_rows(out_dir):
    with open(os.path.join(out_dir, "trajectory.csv")) as f:
        lines = f.read().splitlines()
    assert lines[0] == "t,x,y,theta"
    return [tuple(float(v) for v in line.split(",")) for line in lines[1:] if line]


@pytest.fixture(scope="module")
def bags(tmp_path_factory):
    try:
        import make_test_bag
    except ImportError as e:  # rosbag's Python API is missing
        pytest.skip("cannot make the test bag: %s" % e)
    folder = tmp_path_factory.mktemp("bags")
    good, no_scan = str(folder / "room.bag"), str(folder / "no_scan.bag")
    n = make_test_bag.write_bag(good, duration=20.0, seed=1)
    make_test_bag.write_bag(no_scan, duration=4.0, seed=1, with_scan=False)
    return {"good": good, "no_scan": no_scan, "scans": n}


@needs_binary
def test_same_bag_twice_gives_identical_output(bags, tmp_path):
    outs = []
    for k in range(2):
        out = tmp_path / ("run%d" % k)
        res = run("--bag", bags["good"], "--out", out)
        assert res.returncode == 0, res.stderr
        outs.append(out)
    for name in ("map.pgm", "map.minorgrid", "trajectory.csv"):
        a, b = (outs[0] / name).read_bytes(), (outs[1] / name).read_bytes()
        assert a == b, "%s differs between two runs on the same bag" % name

    out = str(outs[0])
    summary = read_summary(out)
    assert int(summary["scans"]) == bags["scans"]
    # The default travel gate (0.2 m / 0.2 rad) updates the filter on some scans
    # only, yet the trajectory has a pose for every scan.
    assert 10 <= int(summary["scans_processed"]) < bags["scans"]
    assert len(trajectory_rows(out)) == bags["scans"]
    assert os.path.getsize(os.path.join(out, "trajectory.tum")) > 0
    assert os.path.getsize(os.path.join(out, "map.png")) > 0
    grid = load_map(os.path.join(out, "map.yaml"))
    assert grid.resolution == pytest.approx(0.05)
    # The 7 m x 5 m room: walls and free floor, map about its size.
    assert 120 <= grid.shape[1] <= 180 and 90 <= grid.shape[0] <= 140, grid.shape
    assert np.count_nonzero(grid.occupancy == 100) > 200
    assert np.count_nonzero(grid.occupancy == 0) > 3000


@needs_binary
def test_no_travel_gate_processes_every_scan(bags, tmp_path):
    out = tmp_path / "all"
    res = run("--bag", bags["good"], "--out", out, "_minimum_travel_distance:=0",
              "_minimum_travel_heading:=0")
    assert res.returncode == 0, res.stderr
    assert int(read_summary(str(out))["scans_processed"]) == bags["scans"]


@needs_binary
def test_bag_without_scan_fails_naming_the_topics(bags, tmp_path):
    res = run("--bag", bags["no_scan"], "--out", tmp_path / "out")
    assert res.returncode != 0
    assert "/scan" in res.stderr and "/tf" in res.stderr, res.stderr
    assert not (tmp_path / "out" / "map.pgm").exists()


@needs_binary
def test_unknown_parameter_fails(bags, tmp_path):
    res = run("--bag", bags["good"], "--out", tmp_path / "out", "_no_such_param:=1")
    assert res.returncode != 0
    assert "no_such_param" in res.stderr, res.stderr
    assert not (tmp_path / "out" / "map.pgm").exists()


@needs_binary
def test_bad_parameter_value_fails(bags, tmp_path):
    res = run("--bag", bags["good"], "--out", tmp_path / "out", "_particles:=0")
    assert res.returncode != 0
    assert "particles" in res.stderr, res.stderr


@needs_binary
@pytest.mark.skipif(not os.path.isfile(BREEZY_BAG),
                    reason="real data absent: %s (shared data set not installed)" % BREEZY_BAG)
def test_breezy_exp2(tmp_path):
    res = run("--bag", BREEZY_BAG, "--out", tmp_path, timeout=900)
    assert res.returncode == 0, res.stderr
    summary = read_summary(str(tmp_path))
    assert int(summary["scans"]) == BREEZY_SCANS
    assert len(trajectory_rows(str(tmp_path))) == BREEZY_SCANS
    grid = load_map(str(tmp_path / "map.yaml"))
    assert grid.shape[0] > 100 and grid.shape[1] > 100, grid.shape
    assert np.count_nonzero(grid.occupancy == 100) > 1000
    assert np.count_nonzero(grid.occupancy == 0) > 10000


@needs_binary
def test_clock_jump_back_resets_instead_of_corrupting(bags, tmp_path):
    # The same bag twice is a clock jumping back by its whole length (as a bag
    # replayed with -l): the filter must start over, so the map equals one pass.
    once, twice = tmp_path / "once", tmp_path / "twice"
    assert run("--bag", bags["good"], "--out", once).returncode == 0
    res = run("--bag", bags["good"], "--bag", bags["good"], "--out", twice)
    assert res.returncode == 0, res.stderr
    assert "time went backwards" in res.stderr
    assert (once / "map.pgm").read_bytes() == (twice / "map.pgm").read_bytes()
    assert len(trajectory_rows(str(twice))) == bags["scans"]
