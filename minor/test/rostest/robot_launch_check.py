#!/usr/bin/env python3
"""rostest checks of robot.launch without its driver (see robot_launch.test)."""

import math
import time
import unittest

import rosnode
import rospy
import rospkg
import rostest
import tf2_ros
from roslib.packages import find_node


def installed(pkg, exe):
    try:
        return bool(find_node(pkg, exe))
    except rospkg.ResourceNotFound:
        return False


class RobotLaunch(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("robot_launch_check")
        cls.buf = tf2_ros.Buffer()
        cls.listener = tf2_ros.TransformListener(cls.buf)

    def test_slam_node_runs_with_the_profile(self):
        deadline = time.time() + 20
        while time.time() < deadline and "/minor" not in rosnode.get_node_names():
            time.sleep(0.2)
        self.assertIn("/minor", rosnode.get_node_names())
        self.assertEqual(rospy.get_param("/minor/scan_queue_size"), 80)
        self.assertEqual(rospy.get_param("/minor/loop_min_travel"), 10.0)
        self.assertEqual(rospy.get_param("/minor/base_frame"), "base_footprint")

    def test_a_missing_driver_leaves_the_rest_running(self):
        if installed("urg_node", "urg_node"):
            self.skipTest("urg_node is installed here: the driver really runs")
        deadline = time.time() + 20
        while time.time() < deadline and "/lidar_driver" in rosnode.get_node_names():
            time.sleep(0.2)
        self.assertNotIn("/lidar_driver", rosnode.get_node_names())
        self.assertIn("/minor", rosnode.get_node_names())

    def test_laser_mount_from_the_arguments(self):
        t = self.buf.lookup_transform("base_footprint", "front_laser", rospy.Time(0),
                                      rospy.Duration(20))
        p, q = t.transform.translation, t.transform.rotation
        self.assertAlmostEqual(p.x, 0.12, places=6)
        self.assertAlmostEqual(p.y, -0.03, places=6)
        self.assertAlmostEqual(p.z, 0.25, places=6)
        # yaw 90 deg then roll 180 deg (upside down): the laser's x axis points left,
        # its z axis down.
        x_axis_y = 2 * (q.x * q.y + q.w * q.z)
        z_axis_z = 1 - 2 * (q.x * q.x + q.y * q.y)
        self.assertAlmostEqual(x_axis_y, 1.0, places=4)
        self.assertAlmostEqual(z_axis_z, -1.0, places=4)
        self.assertTrue(math.isfinite(q.w))


if __name__ == "__main__":
    rostest.rosrun("minor", "robot_launch_check", RobotLaunch)
