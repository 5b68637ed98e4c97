"""benchmark_live end to end on a tiny generated bag (its own master on a free port,
slam_node on sim time, rosbag play, slam_offline), so that the script cannot rot;
and its trajectory comparison on made-up trajectories. No timing is asserted."""

import math
import os
import re
import subprocess
import sys

import numpy as np
import pytest

from minor.binaries import find_slam_node
from minor.live_benchmark import compare_trajectories, resource_curve
from minor.trajectory import Trajectory, se2_relative
from offline_tool import SLAM_OFFLINE

PKG = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPT = os.path.join(PKG, "scripts", "benchmark_live")
NODE = find_slam_node()


def _traj(rows):
    a = np.array(rows, dtype=float)
    return Trajectory.from_arrays(a[:, 0], a[:, 1], a[:, 2], a[:, 3])


def test_compare_finds_the_first_difference_and_missing_scans():
    offline = _traj([(1.0, 0, 0, 0), (2.0, 1, 0, 0), (3.0, 2, 0, 0.1), (4.0, 3, 0, 0)])
    same = compare_trajectories(offline, offline)
    assert same["first_difference"] is None and same["only_offline"] == []
    live = _traj([(1.0, 0, 0, 0), (3.0, 2.01, 0, 0.1), (4.0, 3, 0.5, 0)])
    c = compare_trajectories(live, offline)
    assert c["only_offline"] == [2.0] and c["only_live"] == []
    assert c["first_difference"]["t"] == 3.0 and c["first_difference"]["index"] == 2
    assert math.isclose(c["first_difference"]["xy"], 0.01, abs_tol=1e-9)
    assert math.isclose(c["max_xy"], 0.5)


def test_resource_curve_reads_the_samples_at_each_tenth_and_the_slope_of_the_last_half():
    # 100 s of wall time at -r 36 is 1 h of data. Memory grows 10 MB per wall second
    # in the first half, then 0.5 MB per wall second (36 s of data): 50 MB per hour.
    start, wall, rate = 1000.0, 100.0, 36.0
    samples = []
    for k in range(0, 101, 2):
        mb = 100.0 + 10.0 * min(k, 50) + 0.5 * max(k - 50, 0)
        samples.append((start + k, mb, 0.002))
    rows, slope = resource_curve(samples, start, wall, rate)
    assert len(rows) == 10
    share, hours, mb, p50 = rows[4]  # at 50 %
    assert share == pytest.approx(0.5) and hours == pytest.approx(0.5)
    assert mb == pytest.approx(600.0) and p50 == pytest.approx(0.002)
    assert rows[-1][2] == pytest.approx(625.0)
    assert slope == pytest.approx(50.0)
    # Too few samples: no slope, and points before the first sample are left out.
    rows, slope = resource_curve([(start + 95.0, 200.0, 0.001)], start, wall, rate)
    assert len(rows) == 1 and math.isnan(slope)


def test_missing_relations_is_a_clear_error(tmp_path):
    bag = tmp_path / "x.bag"
    bag.write_bytes(b"")
    res = subprocess.run([sys.executable, SCRIPT, "--bag", str(bag), "--out", str(tmp_path)],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         universal_newlines=True, timeout=60)
    assert res.returncode == 1
    assert "no relations file %s" % (tmp_path / "x.relations") in res.stdout


@pytest.mark.skipif(not NODE or not SLAM_OFFLINE, reason="slam_node / slam_offline not built")
def test_benchmark_live_on_a_tiny_bag(tmp_path):
    try:
        import make_test_bag
    except ImportError as e:
        pytest.skip("cannot make the test bag: %s" % e)
    bag = str(tmp_path / "room.bag")
    n = make_test_bag.write_bag(bag, duration=10.0, seed=2)
    # Relations from the ground truth of the synthetic run, at the scan stamps.
    stamps = [1000.0 + k * make_test_bag.SCAN_PERIOD for k in range(n)]
    truth = np.array([make_test_bag.true_pose(k * make_test_bag.SCAN_PERIOD) for k in range(n)])
    with open(str(tmp_path / "room.relations"), "w") as f:
        for i in range(0, n - 5, 3):
            r = se2_relative(truth[i:i + 1], truth[i + 5:i + 6])[0]
            f.write("%.6f %.6f %.6f %.6f 0 0 0 %.6f\n" % (stamps[i], stamps[i + 5], r[0], r[1],
                                                         r[2]))
    out = tmp_path / "out"
    res = subprocess.run([sys.executable, SCRIPT, "--bag", bag, "--rate", "2", "--seed", "3",
                          "--params", os.path.join(PKG, "config", "slam.yaml"),
                          "--node", NODE, "--offline", SLAM_OFFLINE,
                          "--out", str(out)],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         universal_newlines=True, timeout=600)
    assert res.returncode == 0, res.stdout
    text = res.stdout
    # Loop closure on (slam.yaml): its own /diagnostics status comes beside the
    # main one, and the scan counts must still be read from the main one.
    for label in ("live error", "offline error", "difference", "drops by cause",
                  "stamp-to-tf latency", "map update time", "map update time over the play",
                  "memory and processing over the play", "memory growth over the last half",
                  "CPU", "trajectories"):
        assert label in text, "no '%s' line:\n%s" % (label, text)
    assert "base frame base_footprint" in text   # the scan frame's parent in the bag
    m = re.search(r"scans +(\d+) received of (\d+) in the bag", text)
    assert m and int(m.group(1)) == n and int(m.group(2)) == n, text
    live_csv = out / "room" / "live_r2" / "map_trajectory.csv"
    offline_csv = out / "room" / "offline" / "trajectory.csv"
    assert live_csv.is_file() and offline_csv.is_file()
    assert (out / "room" / "live_r2" / "map.yaml").is_file()
    err = re.search(r"live error +([0-9.]+) ", text)
    assert err and float(err.group(1)) < 0.1, text
    assert re.search(r"^\| room \| 2 \| ", text, re.M), text


def test_repeat_bag_plays_the_log_again_later(tmp_path):
    try:
        import make_test_bag
        import rosbag
    except ImportError as e:
        pytest.skip("cannot make the test bag: %s" % e)
    from minor.live_benchmark import repeat_bag
    src = str(tmp_path / "room.bag")
    make_test_bag.write_bag(src, duration=3.0, seed=1)
    dst = repeat_bag(src, str(tmp_path / "room_x3.bag"), 3, gap=1.0)
    with rosbag.Bag(src) as a:
        start, end = a.get_start_time(), a.get_end_time()
        counts = {t: a.get_message_count(t) for t in ("/scan", "/tf", "/tf_static")}
        first_scan = next(m for _, m, _ in a.read_messages(topics=["/scan"]))
    period = end - start + 1.0
    with rosbag.Bag(dst) as b:
        assert b.get_message_count("/scan") == 3 * counts["/scan"]
        assert b.get_message_count("/tf") == 3 * counts["/tf"]
        assert b.get_message_count("/tf_static") == counts["/tf_static"]
        assert math.isclose(b.get_end_time(), end + 2 * period, abs_tol=1e-6)
        scans = [(m, t) for _, m, t in b.read_messages(topics=["/scan"])]
        stamps = [m.header.stamp.to_sec() for m, _ in scans]
        assert all(x < y for x, y in zip(stamps, stamps[1:])), "time goes back at a seam"
        third = scans[2 * counts["/scan"]][0]
        assert math.isclose(third.header.stamp.to_sec(),
                            first_scan.header.stamp.to_sec() + 2 * period, abs_tol=1e-6)
        assert list(third.ranges) == list(first_scan.ranges)
        for _, m, t in b.read_messages(topics=["/tf"]):
            for tr in m.transforms:  # every transform moved with its message
                assert abs(tr.header.stamp.to_sec() - t.to_sec()) < 0.5
