#!/usr/bin/env python3
"""rostest for a healthy run (see slam_node_healthy_run.test): a simulator run that
is working as it should must not print alarms a user cannot tell from faults.

Once, every simulator run logged "scan ... dropped: its transforms did not
arrive in time" about 30 s after start, and saves were silent. Now the node logs
no WARN or ERROR in such a run, drops no scan waiting for tf, and each save says
which files it wrote.
"""

import os
import shutil
import sys
import time
import unittest

import rospy
import rostest
from rosgraph_msgs.msg import Log
from std_srvs.srv import Trigger

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from node_probe import PROCESSED, NodeProbe, wait_for  # noqa: E402

NODE = "/minor"
WAIT = 30.0
# Scans already on their way when the node subscribed to tf predate its first
# odometry: dropped (counted) at start, and said at INFO.
BEFORE_TF = "dropped waiting for tf: older than the tf held"
MAX_BEFORE_TF = 3


class HealthyRunCheck(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("slam_node_healthy_run_check")
        cls.infos = []
        cls.log_sub = rospy.Subscriber("/rosout", Log, cls._log_cb, queue_size=200)
        cls.probe = probe = NodeProbe(NODE)
        duration = float(rospy.get_param("~duration", 45.0))
        rospy.wait_for_service(NODE + "/save_map", timeout=WAIT)
        start = time.time()
        cls.started = wait_for(lambda: (probe.count(PROCESSED) or 0) > 0, WAIT)
        time.sleep(max(0.0, duration - (time.time() - start)))
        probe.next_diagnostics()
        cls.counts = probe.counts()
        cls.before_tf = int(probe.value(BEFORE_TF) or 0)
        save = rospy.ServiceProxy(NODE + "/save_map", Trigger)
        cls.saved = save()
        cls.saved_log = wait_for(lambda: any("saved to" in m for m in cls.infos), 5.0)
        with probe.lock:
            cls.warnings = list(probe.warnings)
        print("counts %s\nwarnings %s\nsave: %s" % (cls.counts, cls.warnings, cls.saved.message))
        shutil.rmtree(rospy.get_param("~map_dir"), ignore_errors=True)

    @classmethod
    def _log_cb(cls, msg):
        if msg.name == NODE and msg.level == Log.INFO:
            cls.infos.append(msg.msg)

    def test_1_maps(self):
        self.assertTrue(self.started, "no scan processed")
        self.assertGreater(self.counts[PROCESSED], 20, self.counts)

    def test_2_no_warning_nor_error(self):
        self.assertEqual(self.warnings, [], "a healthy run logged: %s" % self.warnings)

    def test_3_no_scan_lost_in_the_tf_wait(self):
        self.assertLessEqual(self.before_tf, MAX_BEFORE_TF, self.counts)
        self.assertEqual(self.counts["dropped waiting for tf"] - self.before_tf, 0, self.counts)

    def test_4_save_logs_the_files(self):
        self.assertTrue(self.saved.success, self.saved.message)
        self.assertTrue(self.saved_log, "~save_map logged no INFO line naming its files")


if __name__ == "__main__":
    rostest.rosrun("minor", "slam_node_healthy_run_check", HealthyRunCheck, sys.argv)
