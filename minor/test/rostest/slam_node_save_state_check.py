#!/usr/bin/env python3
"""rostest for the saved state, live (see slam_node_save_state.test): ~save_state
writes a file a new node resumes from, publishing the saved map before any scan;
a damaged file stops the node with a message instead of being mapped over."""

import os
import shutil
import subprocess
import sys
import time
import unittest

import rospy
import rostest
from nav_msgs.msg import OccupancyGrid
from std_srvs.srv import Trigger

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from node_probe import PROCESSED, NodeProbe, known_cells, wait_for  # noqa: E402

NODE = "/minor"
WAIT = 30.0


def slam_node(name, state_file):
    """A slam_node of our own in namespace /name: no scan reaches it there."""
    return subprocess.Popen(
        ["rosrun", "minor", "slam_node", "__ns:=/" + name, "__name:=minor",
         "_state_file:=" + state_file, "_particles:=5"],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


class SaveStateCheck(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("slam_node_save_state_check")
        # The node's own (an anonymous name differs between the launch file's elements).
        cls.path = rospy.get_param(NODE + "/state_file")
        cls.dir = os.path.dirname(cls.path)
        probe = NodeProbe(NODE)
        rospy.wait_for_service(NODE + "/save_state", timeout=WAIT)
        cls.started = wait_for(lambda: (probe.count(PROCESSED) or 0) > 25, WAIT)
        cls.saved = rospy.ServiceProxy(NODE + "/save_state", Trigger)()
        cls.live_map = rospy.wait_for_message("/map", OccupancyGrid, timeout=10.0)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def test_1_saves(self):
        self.assertTrue(self.started, "the node processed too few scans")
        self.assertTrue(self.saved.success, self.saved.message)
        self.assertIn("state saved to " + self.path, self.saved.message)
        with open(self.path, "rb") as f:
            self.assertEqual(f.read(10), b"MINORSTATE")

    def test_2_a_new_node_resumes_with_the_saved_map(self):
        proc = slam_node("resumed", self.path)
        try:
            grid = rospy.wait_for_message("/resumed/map", OccupancyGrid, timeout=20.0)
        finally:
            proc.terminate()
            out = proc.communicate(timeout=20.0)[0]
        self.assertIn("resumed from " + self.path, out)
        # The map it publishes before any scan is the one saved: its known cells
        # within a few percent of the live map's at the moment of the save.
        saved, resumed = known_cells(self.live_map), known_cells(grid)
        self.assertGreater(resumed, 0.9 * saved, out)
        self.assertLess(resumed, 1.1 * saved, out)

    def test_3_a_damaged_file_stops_the_node(self):
        bad = os.path.join(self.dir, "damaged.state")
        with open(self.path, "rb") as f:
            data = bytearray(f.read())
        data[len(data) // 2] ^= 0x01
        with open(bad, "wb") as f:
            f.write(bytes(data))
        proc = slam_node("damaged", bad)
        out = proc.communicate(timeout=30.0)[0]
        self.assertEqual(proc.returncode, 1, out)
        self.assertIn("cannot resume", out)
        self.assertIn("checksum mismatch", out)


if __name__ == "__main__":
    rostest.rosrun("minor", "slam_node_save_state_check", SaveStateCheck, sys.argv)
