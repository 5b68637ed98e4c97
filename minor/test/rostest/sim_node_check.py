#!/usr/bin/env python3
"""rostest checks of sim_node (see sim_node.test): topics, frames, tf, /clock, cmd_vel."""

import math
import time
import unittest

import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import LaserScan
from std_msgs.msg import Bool

WAIT = 30.0                  # s (wall) for the first message of anything
ROOM_START = (-1.8, -0.6)    # worlds/room.yaml


def wait(topic, cls):
    return rospy.wait_for_message(topic, cls, timeout=WAIT)


class SimNodeCheck(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("sim_node_check")
        cls.tf_buffer = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)

    def test_1_sim_time_clock_advances(self):
        self.assertTrue(rospy.get_param("/use_sim_time"))
        first = wait("/clock", Clock).clock
        time.sleep(0.5)
        second = wait("/clock", Clock).clock
        self.assertGreater(second, first)

    def test_2_scan(self):
        scan = wait("scan", LaserScan)
        self.assertEqual(scan.header.frame_id, "base_scan")
        self.assertEqual(len(scan.ranges), 360)
        inc = 2 * math.pi / 360
        self.assertAlmostEqual(scan.angle_increment, inc, places=6)
        self.assertAlmostEqual(scan.angle_min, -math.pi, places=5)
        self.assertAlmostEqual(scan.angle_max, math.pi - inc, places=5)
        self.assertAlmostEqual(scan.scan_time, 0.2, places=5)
        self.assertAlmostEqual(scan.time_increment, 0.2 / 360, places=7)
        self.assertAlmostEqual(scan.range_min, 0.12, places=5)
        self.assertAlmostEqual(scan.range_max, 3.5, places=5)
        echoes = [r for r in scan.ranges if r != 0.0]
        self.assertTrue(all(0.1199 <= r <= 3.5001 for r in echoes))
        self.assertGreater(len(echoes), 0.8 * 360)    # a 5 m x 4 m room: walls everywhere
        self.assertGreater(scan.header.stamp.to_sec(), 0.0)

    def test_2b_scan_period(self):
        # 5 Hz in sim time: consecutive scans are stamped one scan_time apart,
        # however fast the machine runs the simulation. Counted, not timed.
        stamps = []
        sub = rospy.Subscriber("scan", LaserScan,
                               lambda m: stamps.append(m.header.stamp.to_sec()), queue_size=100)
        deadline = time.time() + WAIT
        while len(stamps) < 15 and time.time() < deadline:
            time.sleep(0.05)
        sub.unregister()
        self.assertGreaterEqual(len(stamps), 15, "too few scans on /scan")
        steps = [b - a for a, b in zip(stamps, stamps[1:15])]
        for step in steps:
            self.assertAlmostEqual(step, 0.2, places=3, msg="scan stamps %s" % steps)

    def test_3_odometry_and_ground_truth(self):
        odom = wait("odom", Odometry)
        self.assertEqual(odom.header.frame_id, "odom")
        self.assertEqual(odom.child_frame_id, "base_footprint")
        truth = wait("ground_truth/odom", Odometry)
        self.assertEqual(truth.header.frame_id, "world")
        self.assertEqual(truth.child_frame_id, "base_footprint")
        p = truth.pose.pose.position
        self.assertTrue(-2.5 < p.x < 2.5 and -2.0 < p.y < 2.0)
        self.assertFalse(wait("collision", Bool).data)

    def test_4_tf_chain(self):
        timeout = rospy.Duration(WAIT)
        fl = self.tf_buffer.lookup_transform("base_footprint", "base_link", rospy.Time(0),
                                             timeout).transform.translation
        self.assertAlmostEqual(fl.z, 0.010, places=6)
        ls = self.tf_buffer.lookup_transform("base_link", "base_scan", rospy.Time(0),
                                             timeout).transform.translation
        self.assertAlmostEqual(ls.x, -0.032, places=6)
        self.assertAlmostEqual(ls.z, 0.172, places=6)
        full = self.tf_buffer.lookup_transform("odom", "base_scan", rospy.Time(0), timeout)
        self.assertAlmostEqual(full.transform.translation.z, 0.182, places=6)
        self.tf_buffer.lookup_transform("odom", "base_footprint", rospy.Time(0), timeout)

    def test_5_cmd_vel_drives_and_times_out(self):
        pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        before = wait("ground_truth/odom", Odometry).pose.pose.position
        odom_before = wait("odom", Odometry).pose.pose.position
        cmd = Twist()
        cmd.linear.x = 0.1
        end = time.time() + 2.0                     # 4 s of sim time at 2x
        while time.time() < end:
            pub.publish(cmd)
            time.sleep(0.05)
        time.sleep(1.5)                             # > 0.5 s cmd_vel timeout + braking
        stopped = wait("ground_truth/odom", Odometry)
        moved = math.hypot(stopped.pose.pose.position.x - before.x,
                           stopped.pose.pose.position.y - before.y)
        self.assertGreater(moved, 0.1)
        self.assertLess(moved, 0.6)
        odom_moved = math.hypot(wait("odom", Odometry).pose.pose.position.x - odom_before.x,
                                wait("odom", Odometry).pose.pose.position.y - odom_before.y)
        self.assertAlmostEqual(odom_moved, moved, delta=0.1)    # noisy, but close
        self.assertAlmostEqual(stopped.twist.twist.linear.x, 0.0, places=6)
        time.sleep(0.5)
        later = wait("ground_truth/odom", Odometry).pose.pose.position
        self.assertAlmostEqual(later.x, stopped.pose.pose.position.x, places=6)
        self.assertAlmostEqual(later.y, stopped.pose.pose.position.y, places=6)


if __name__ == "__main__":
    rostest.rosrun("minor", "sim_node_check", SimNodeCheck)
