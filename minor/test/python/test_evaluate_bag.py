"""evaluate --bag: the ground truth from a recorded run's Odometry topic, the map
put in the world at the first processed scan, found in the trajectory, the map
YAML's first_scan_stamp or the trajectory saved beside the map."""

import json

import numpy as np
import pytest

from minor.evaluate import main
from minor.map_io import MapData, load_map, write_map
from minor.run_anchor import first_scan_stamp, load_bag_truth, map_yaml_stamp
from minor.trajectory import Trajectory, interpolate, save_csv, se2_relative

rosbag = pytest.importorskip("rosbag", reason="needs ROS's rosbag (source ROS, /usr/bin/python3)")
import rospy  # noqa: E402  (comes with rosbag)
from nav_msgs.msg import Odometry  # noqa: E402


def _room(rows=40, cols=60, res=0.1, origin=(-1.0, -2.0, 0.0)):
    occ = np.full((rows, cols), -1, dtype=np.int8)
    occ[5:35, 5:55] = 0
    occ[5, 5:55] = occ[34, 5:55] = 100
    occ[5:35, 5] = occ[5:35, 54] = 100
    occ[15:25, 30] = 100
    return MapData(occ, res, origin)


def _truth(t0=100.0, n=300, dt=0.02):
    """A robot that waits, then drives a curve (world frame)."""
    t = t0 + np.arange(n) * dt
    s = np.clip(t - t0 - 1.0, 0, None)  # still for the first second
    x = -2.0 + 0.2 * s
    y = -0.5 + 0.05 * s ** 2
    th = np.arctan2(0.1 * s, 0.2)
    return Trajectory(t, np.column_stack([x, y, th]))


def _write_bag(path, truth, topic="/ground_truth/odom"):
    with rosbag.Bag(path, "w") as bag:
        for t, (x, y, th) in zip(truth.t, truth.poses):
            m = Odometry()
            m.header.stamp = rospy.Time.from_sec(t)
            m.header.frame_id, m.child_frame_id = "world", "base_footprint"
            m.pose.pose.position.x, m.pose.pose.position.y = x, y
            m.pose.pose.orientation.z, m.pose.pose.orientation.w = np.sin(th / 2), np.cos(th / 2)
            bag.write(topic, m, m.header.stamp)


def _run(tmp_path, first_scan=101.7, yaml_stamp=True):
    """A bag with the truth, and a perfect map and trajectory whose map frame is the
    true pose at first_scan (the robot moved after the world's start)."""
    truth = _truth()
    bag = str(tmp_path / "run.bag")
    _write_bag(bag, truth)
    frame = interpolate(truth, [first_scan])[0][0]
    room = _room()
    write_map(str(tmp_path / "world_map"), room.occupancy, room.resolution, room.origin)
    base = str(tmp_path / "off" / "map")
    write_map(base, room.occupancy, room.resolution, se2_relative(frame, np.asarray(room.origin)))
    if yaml_stamp:
        with open(base + ".yaml", "a") as f:
            f.write("first_scan_stamp: %.9f\n" % first_scan)
    keep = truth.t >= first_scan
    est = Trajectory(truth.t[keep], se2_relative(frame[None], truth.poses[keep]))
    return bag, base + ".yaml", str(tmp_path / "world_map.yaml"), est, frame


def test_bag_truth_is_the_odometry_topic(tmp_path):
    truth = _truth()
    _write_bag(str(tmp_path / "a.bag"), truth, topic="/gt")
    got = load_bag_truth(str(tmp_path / "a.bag"), "gt")
    np.testing.assert_allclose(got.t, truth.t, atol=1e-6)
    np.testing.assert_allclose(got.poses, truth.poses, atol=1e-9)
    with pytest.raises(ValueError, match="Odometry topics: /gt"):
        load_bag_truth(str(tmp_path / "a.bag"))
    with pytest.raises(ValueError, match="cannot read bag"):
        load_bag_truth(str(tmp_path / "missing.bag"))


def test_map_yaml_stamp_is_read_and_map_server_keys_still_load(tmp_path):
    bag, est_yaml, _, _, _ = _run(tmp_path)
    assert map_yaml_stamp(est_yaml) == pytest.approx(101.7)
    assert load_map(est_yaml).occupancy.shape == (40, 60)  # the extra key is ignored
    assert first_scan_stamp(est_yaml)[0] == pytest.approx(101.7)


def test_map_alone_is_put_in_the_world_by_its_first_scan_stamp(tmp_path, capsys):
    bag, est_yaml, gt_yaml, _, frame = _run(tmp_path)
    out = tmp_path / "scores.json"
    assert main(["--bag", bag, "--map", est_yaml, "--gt-map", gt_yaml, "--json", str(out)]) == 0
    text = capsys.readouterr().out
    assert "first_scan_stamp of map.yaml" in text
    assert "F1 1.000" in text
    scores = json.loads(out.read_text())
    np.testing.assert_allclose(scores["map_to_world"]["pose"], frame, atol=1e-6)
    assert scores["map"]["f1"] == pytest.approx(1.0)
    # The world's start pose (where the truth begins) is 0.2 m and 0.2 rad off here:
    # the map scored through it is poor.
    start = _truth().poses[0]
    assert main(["--bag", bag, "--map", est_yaml, "--gt-map", gt_yaml, "--json", str(out),
                 "--map-to-world", *map(str, start)]) == 0
    assert json.loads(out.read_text())["map"]["f1"] < 0.5


def test_trajectory_gives_the_stamp_and_the_ate(tmp_path, capsys):
    bag, est_yaml, gt_yaml, est, frame = _run(tmp_path, yaml_stamp=False)
    traj = str(tmp_path / "off" / "trajectory.csv")
    save_csv(traj, est)
    out = tmp_path / "scores.json"
    assert main(["--bag", bag, "--traj", traj, "--map", est_yaml, "--gt-map", gt_yaml,
                 "--json", str(out)]) == 0
    scores = json.loads(out.read_text())
    np.testing.assert_allclose(scores["map_to_world"]["pose"], frame, atol=1e-6)
    assert scores["ate"]["rmse_m"] == pytest.approx(0, abs=1e-5)
    assert scores["ate_unaligned"]["rmse_m"] == pytest.approx(0, abs=1e-5)
    assert scores["map"]["f1"] == pytest.approx(1.0)
    assert "scores: ATE 0.000 m, precision 1.000, recall 1.000, F1 1.000" in capsys.readouterr().out
    # Without --traj and without the YAML key, the trajectory beside the map says it.
    assert main(["--bag", bag, "--map", est_yaml, "--gt-map", gt_yaml, "--json", str(out)]) == 0
    assert "the first stamp of %s" % traj in capsys.readouterr().out
    assert json.loads(out.read_text())["map"]["f1"] == pytest.approx(1.0)


def test_a_map_that_does_not_say_when_is_refused(tmp_path, capsys):
    bag, est_yaml, gt_yaml, _, _ = _run(tmp_path, yaml_stamp=False)
    assert main(["--bag", bag, "--map", est_yaml, "--gt-map", gt_yaml]) == 2
    err = capsys.readouterr().err
    assert "does not say when its first scan was" in err and "--map-to-world" in err


def test_bag_and_gt_are_one_or_the_other(tmp_path, capsys):
    bag, est_yaml, gt_yaml, _, _ = _run(tmp_path)
    assert main(["--bag", bag, "--gt", "x.csv", "--map", est_yaml, "--gt-map", gt_yaml]) == 2
    assert main(["--bag", bag]) == 2
    assert main(["--bag", bag, "--gt-topic", "/nope", "--map", est_yaml,
                 "--gt-map", gt_yaml]) == 2
    assert "Odometry topics: /ground_truth/odom" in capsys.readouterr().err


def test_first_scan_before_the_truth_is_a_clear_error(tmp_path, capsys):
    bag, est_yaml, gt_yaml, _, _ = _run(tmp_path, first_scan=50.0)
    assert main(["--bag", bag, "--map", est_yaml, "--gt-map", gt_yaml]) == 2
    assert "does not cover the first scan at 50.000 s" in capsys.readouterr().err



def test_with_a_trajectory_the_map_is_compared_through_the_alignment(tmp_path, capsys):
    bag, est_yaml, gt_yaml, est, frame = _run(tmp_path)
    # The first pose alone is 0.1 rad off (the rest of the run is right): through
    # it the map turns about the first pose; the fit to the whole run does not.
    poses = est.poses.copy()
    poses[0, 2] += 0.1
    traj = str(tmp_path / "off" / "trajectory.csv")
    save_csv(traj, Trajectory(est.t, poses))
    out = tmp_path / "scores.json"
    assert main(["--bag", bag, "--traj", traj, "--map", est_yaml, "--gt-map", gt_yaml,
                 "--json", str(out)]) == 0
    assert "the frame of the trajectory's SE(2) alignment" in capsys.readouterr().out
    scores = json.loads(out.read_text())
    assert scores["map"]["f1"] > 0.99
    assert scores["map_first_scan"]["f1"] < 0.8
    np.testing.assert_allclose(scores["map"]["map_to_world"], frame, atol=2e-3)
