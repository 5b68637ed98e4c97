"""check_robot's findings (minor.robot_check) from what a robot was seen to send,
without ROS: scans from the simulator's lidar models as a driver would publish
them, and tf lookups given as transforms or None."""

import math

import numpy as np
import pytest

from minor import robot_check
from minor.robot_check import ERROR, OK, WARN, ScanSample, check_scans, check_tf
from minor.sim.lidars import PROFILES, LidarConfig
from minor.sim.simulator import SimConfig, Simulator
from minor.sim.world import load_world, resolve_world

MOUNT = (-0.032, 0.0, 0.182, 0.0, 0.0, 0.0)


@pytest.fixture(scope="module")
def world():
    return load_world(resolve_world("turtlebot3_world"))


def samples_of(world, name, seconds=2.0, frame="base_scan", delay=0.05):
    sim = Simulator(world, SimConfig(seed=3), LidarConfig(profile=name))
    out = []
    for _ in range(int(seconds * 100)):
        for s in sim.step():
            out.append(ScanSample(s.stamp, s.stamp + s.scan_time + delay, frame, s.angle_min,
                                  s.angle_max, s.angle_increment, s.time_increment,
                                  s.scan_time, s.range_min, s.range_max, s.ranges.tolist()))
    return out


def levels(findings):
    return [f.level for f in findings]


def assert_one_line_each(findings):
    for f in findings:
        assert "\n" not in str(f) and str(f).startswith(f.level)


@pytest.mark.parametrize("name", sorted(PROFILES))
def test_each_simulated_lidar_passes_its_own_profile(world, name):
    findings = check_scans(samples_of(world, name), "/scan", name, 2.0)
    assert_one_line_each(findings)
    assert set(levels(findings)) == {OK}, [str(f) for f in findings]


def test_another_laser_than_the_profile_is_reported(world):
    findings = check_scans(samples_of(world, "urg04lx"), "/scan", "lds02", 2.0)
    text = "\n".join(str(f) for f in findings if f.level == WARN)
    assert "10.0 Hz, the lds02 profile expects 5.0 Hz" in text
    assert "682 beams a scan, the lds02 profile expects 360" in text
    assert "range_max is 4.1 m" in text
    assert ERROR not in levels(findings)


def test_no_scan_names_the_topic_that_has_them():
    findings = check_scans([], "/laser", "rplidar_a1", 5.0, ["/scan"])
    assert levels(findings) == [ERROR]
    assert "no LaserScan on /laser" in findings[0].text
    assert "scan_topic:=/scan" in findings[0].text


def test_no_scan_suggests_a_topic_called_scan_first():
    findings = check_scans([], "/laser", "lds01", 5.0, ["/a/points", "/front/scan"])
    assert "scan_topic:=/front/scan" in findings[0].text


def test_no_scan_anywhere_says_which_driver_to_install():
    findings = check_scans([], "/scan", "rplidar_a1", 5.0, [])
    assert levels(findings) == [ERROR]
    assert "rplidar_ros" in findings[0].text and "ros-noetic-rplidar-ros" in findings[0].text


def test_an_empty_frame_and_a_late_clock_are_reported(world):
    s = samples_of(world, "lds01", frame="", delay=3.0)
    text = "\n".join(str(f) for f in check_scans(s, "/scan", "lds01", 2.0))
    assert "ERROR scans on /scan have an empty frame_id" in text
    assert "arrive 3.0 s after their stamp" in text


def test_a_blocked_laser_is_reported(world):
    s = samples_of(world, "lds01")
    for x in s:
        x.ranges = [0.0] * len(x.ranges)
    text = "\n".join(str(f) for f in check_scans(s, "/scan", "lds01", 2.0))
    assert "WARN  only 0 % of the readings are valid hits" in text


def test_a_good_tf_tree():
    findings = check_tf("base_scan", "base_footprint", "odom", MOUNT, (0, 0, 0, 0, 0, 0))
    assert levels(findings) == [OK, OK]
    upside = check_tf("base_scan", "base_footprint", "odom",
                      MOUNT[:3] + (math.pi, 0.0, 0.0), (0, 0, 0, 0, 0, 0))
    assert levels(upside) == [OK, OK] and "upside down" in upside[0].text


def test_a_missing_laser_tf_says_how_to_publish_the_mount():
    findings = check_tf("laser", "base_footprint", "odom", None, (0, 0, 0, 0, 0, 0))
    assert_one_line_each(findings)
    assert levels(findings) == [ERROR, OK]
    assert "no tf from base_footprint to laser" in findings[0].text
    assert "laser_x:=" in findings[0].text


def test_a_missing_odometry_tf_is_an_error_only_with_odometry():
    assert levels(check_tf("laser", "base_footprint", "odom", MOUNT, None)) == [OK, ERROR]
    assert levels(check_tf("laser", "base_footprint", "odom", MOUNT, None,
                           use_odom=False)) == [OK, OK]


def test_a_tilted_laser_is_reported():
    findings = check_tf("laser", "base_link", "odom", MOUNT[:3] + (0.0, 0.3, 0.0), None)
    assert findings[0].level == WARN and "tilted" in findings[0].text


def test_has_error():
    assert robot_check.has_error([robot_check.Finding(OK, "a"), robot_check.Finding(ERROR, "b")])
    assert not robot_check.has_error([robot_check.Finding(WARN, "a")])
    assert np.isfinite(PROFILES["lds01"].fov)
