#!/usr/bin/env python3
"""rostest (see slam_node_no_odom_tf.test): no odometry tf at all.

Before the hardening, the node took odometry to exist when the odom frame did,
and its own map->odom made that frame exist: it waited for odom -> base forever
and mapped nothing. Now odometry is used only when odom is above the base in tf;
without it the node maps on scans alone.

Unless the private parameter check_accounting is false it also asserts that
every scan received is accounted for. Once, the scans that arrived before the
node gave up on odometry stayed in its tf filter for ever, waiting for odom ->
base, counted under no cause; now they are dropped as "dropped waiting for tf".
"""

import os
import sys
import unittest

import rospy
import rostest
import tf2_ros

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
import make_test_bag  # noqa: E402 (the shared test helpers in ../support)
from node_probe import NodeProbe, wait_for

NODE = "/minor"
WAIT = 30.0
MIN_KNOWN = 1000       # cells: well beyond a few hundred


class NoOdomTfCheck(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("slam_node_no_odom_tf_check")
        cls.check_accounting = rospy.get_param("~check_accounting", True)
        cls.probe = probe = NodeProbe(NODE)
        cls.tf_buffer = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)
        rospy.wait_for_service("dynamic_map", timeout=WAIT)
        cls.feed = make_test_bag.LivePublisher(seed=6, odom_tf=False)
        cls.feed.wait_for_subscribers()
        cls.feed.start()
        wait_for(lambda: probe.particles >= 10, WAIT)
        cls.first = probe.map_sample()
        wait_for(lambda: probe.particles >= 25, WAIT)
        cls.second = probe.map_sample()
        cls.counts = probe.next_diagnostics()
        cls.feed.stop()
        cls.settled = probe.settled_counts()
        print("maps %s %s\n%s\nusing odometry %s" % (cls.first, cls.second, cls.counts,
                                                     probe.value("using odometry")))

    def test_1_particles_published(self):
        self.assertGreaterEqual(self.probe.particles, 25,
                                "%d particle messages: the node does not map without "
                                "odometry tf" % self.probe.particles)
        self.assertEqual(self.feed.odom_published, 0)

    def test_2_map_grows(self):
        self.assertIsNotNone(self.first, "dynamic_map does not answer")
        self.assertIsNotNone(self.second, "dynamic_map does not answer")
        self.assertGreater(self.second[0], MIN_KNOWN)
        self.assertGreater(self.second[0], self.first[0], "the map does not grow")

    def test_3_diagnostics_say_no_odometry(self):
        self.assertEqual(self.probe.value("using odometry"), "False")
        self.assertEqual(self.probe.value("base frame"), make_test_bag.BASE_FRAME)
        self.assertGreater(self.counts["scans processed (filter updates)"], 15)

    def test_4_map_to_base_published(self):
        # Without odometry the node's tf goes from map straight to the base.
        self.assertTrue(self.tf_buffer.can_transform("map", make_test_bag.BASE_FRAME,
                                                     rospy.Time(0), rospy.Duration(5.0)))

    def test_5_every_scan_accounted_for(self):
        if not self.check_accounting:
            self.skipTest("check_accounting is false")
        c = self.settled
        unaccounted = c["scans received"] - NodeProbe.accounted(c)
        self.assertTrue(0 <= unaccounted <= 2,
                        "%d of %d scans received are neither processed, gated nor counted "
                        "under a cause: %s" % (unaccounted, c["scans received"], c))


if __name__ == "__main__":
    rostest.rosrun("minor", "slam_node_no_odom_tf_check", NoOdomTfCheck, sys.argv)
