#!/usr/bin/env python3
"""rostest (see slam_node_no_clock.test): use_sim_time with no /clock.

Before the hardening, every timer of the node ran on ROS time, which stands at 0
without /clock: no diagnostics, no word of what was wrong. Now a wall timer warns
about the missing /clock and forces the diagnostics out.

The WARN is asserted unless the private parameter check_rosout is false. It
once never came: ROS_WARN_THROTTLE throttles on ROS time, which stands at 0
without /clock (rosconsole's check, last + period <= now, is then never true);
the node now throttles that warning on wall time.

This checker runs under use_sim_time too: it waits in wall time only (time.time,
never rospy's sleeps or timeouts, which would wait for /clock as well).
"""

import os
import sys
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticStatus

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from node_probe import NodeProbe, wait_for

NODE = "/minor"
WITHIN = 10.0   # s (wall) after the node is up: its grace is 3 s, its warning every 10 s


class NoClockCheck(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("slam_node_no_clock_check")
        cls.check_rosout = rospy.get_param("~check_rosout", True)
        cls.probe = probe = NodeProbe(NODE)
        # The node is up once it answers a ping (wall-time XML-RPC).
        wait_for(probe.alive, 30.0, step=0.2)
        cls.up = time.time()
        wait_for(lambda: (probe.warned("/clock") or not cls.check_rosout)
                 and probe.diag_count >= 3, WITHIN)
        cls.waited = time.time() - cls.up
        print("after %.1f s: warnings %s, %d diagnostics, last %s: %s"
              % (cls.waited, probe.warnings, probe.diag_count, probe.diag_level,
                 probe.diag_message))

    def test_0_no_clock(self):
        self.assertTrue(rospy.get_param("/use_sim_time"))
        self.assertTrue(rospy.Time.now().is_zero(), "something publishes /clock")

    def test_1_warns_about_clock(self):
        if not self.check_rosout:
            self.skipTest("check_rosout is false")
        self.assertTrue(self.probe.warned("/clock"),
                        "no WARN naming /clock from %s within %.0f s; got %s"
                        % (NODE, self.waited, self.probe.warnings))

    def test_2_diagnostics_published(self):
        self.assertGreaterEqual(self.probe.diag_count, 3,
                                "%d diagnostics from %s without /clock"
                                % (self.probe.diag_count, NODE))
        self.assertEqual(self.probe.diag_level, DiagnosticStatus.WARN)
        self.assertIn("clock", self.probe.diag_message)


if __name__ == "__main__":
    rostest.rosrun("minor", "slam_node_no_clock_check", NoClockCheck, sys.argv)
