#!/usr/bin/env python3
"""rostest checks of check_robot and of sim_node's start pose and ~teleport
(see check_robot.test)."""

import math
import subprocess
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Pose2D
from nav_msgs.msg import Odometry
from roslib.packages import find_node
from sensor_msgs.msg import LaserScan

WAIT = 30.0     # s (wall) for the first message of anything
START = (-1.0, 0.5, 0.3)


def yaw_of(msg):
    q = msg.pose.pose.orientation
    return 2 * math.atan2(q.z, q.w)


def check_robot(*args):
    """check_robot's exit status and output lines."""
    exe = find_node("minor", "check_robot")[0]
    r = subprocess.run([exe, "--duration", "3"] + list(args), capture_output=True, text=True,
                       timeout=60, check=False)
    return r.returncode, r.stdout.splitlines(), r.stderr


class CheckRobot(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("check_robot_check")
        rospy.wait_for_message("scan", LaserScan, timeout=WAIT)

    def test_the_simulated_robot_passes(self):
        rc, lines, err = check_robot("--lidar", "urg04lx")
        self.assertEqual(rc, 0, "\n".join(lines) + err)
        self.assertFalse([ln for ln in lines if not ln.startswith("OK")], lines)
        self.assertTrue(any("10.0 Hz" in ln for ln in lines), lines)

    def test_a_wrong_scan_topic_is_named_with_the_right_one(self):
        rc, lines, _ = check_robot("--lidar", "urg04lx", "--scan-topic", "base_scan")
        self.assertEqual(rc, 1)
        self.assertEqual(len(lines), 1, lines)
        self.assertTrue(lines[0].startswith("ERROR no LaserScan on /base_scan"), lines)
        self.assertIn("remap it (robot.launch scan_topic:=/scan", lines[0])

    def test_a_laser_without_a_tf_to_the_base_is_found(self):
        pub = rospy.Publisher("lonely_scan", LaserScan, queue_size=5)
        stop = threading.Event()

        def publish():
            scan = rospy.wait_for_message("scan", LaserScan, timeout=WAIT)
            scan.header.frame_id = "lonely_laser"
            while not stop.is_set():
                scan.header.stamp = rospy.Time.now()
                pub.publish(scan)
                time.sleep(0.1)

        t = threading.Thread(target=publish, daemon=True)
        t.start()
        try:
            rc, lines, _ = check_robot("--lidar", "urg04lx", "--scan-topic", "lonely_scan")
        finally:
            stop.set()
            t.join()
            pub.unregister()
        self.assertEqual(rc, 1, lines)
        errors = [ln for ln in lines if ln.startswith("ERROR")]
        self.assertEqual(len(errors), 1, lines)
        self.assertIn("no tf from base_footprint to lonely_laser", errors[0])
        self.assertIn("laser_x:=", errors[0])

    def test_start_pose_and_a_teleport_odometry_does_not_see(self):
        truth = rospy.wait_for_message("ground_truth/odom", Odometry, timeout=WAIT)
        p = truth.pose.pose.position
        self.assertAlmostEqual(p.x, START[0], places=3)
        self.assertAlmostEqual(p.y, START[1], places=3)
        self.assertAlmostEqual(yaw_of(truth), START[2], places=3)
        odom_before = rospy.wait_for_message("odom", Odometry, timeout=WAIT).pose.pose.position
        target = Pose2D(x=0.5, y=-0.5, theta=-1.0)
        pub = rospy.Publisher("sim/teleport", Pose2D, queue_size=1, latch=True)
        pub.publish(target)
        deadline = time.time() + WAIT
        while time.time() < deadline:
            truth = rospy.wait_for_message("ground_truth/odom", Odometry, timeout=WAIT)
            if abs(truth.pose.pose.position.x - target.x) < 1e-3:
                break
        p = truth.pose.pose.position
        self.assertAlmostEqual(p.x, target.x, places=3)
        self.assertAlmostEqual(p.y, target.y, places=3)
        self.assertAlmostEqual(yaw_of(truth), target.theta, places=3)
        odom_after = rospy.wait_for_message("odom", Odometry, timeout=WAIT).pose.pose.position
        # The robot stood still: its odometry did not move with the kidnap.
        self.assertAlmostEqual(odom_after.x, odom_before.x, places=4)
        self.assertAlmostEqual(odom_after.y, odom_before.y, places=4)


if __name__ == "__main__":
    rostest.rosrun("minor", "check_robot_check", CheckRobot)
