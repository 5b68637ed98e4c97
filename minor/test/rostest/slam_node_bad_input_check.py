#!/usr/bin/env python3
"""rostest checks that slam_node survives malformed scans (see slam_node_bad_input.test).

Publishes the synthetic room live (make_test_bag.LivePublisher) and, once the
node maps, slips malformed scans in right after good ones. Then the node must
still answer, still publish particles and maps, have lost no map, count the
malformed scans as rejected (diagnostics) and have warned on /rosout.
"""

import math
import os
import sys
import threading
import time
import unittest

import numpy as np
import rosnode
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseArray
from nav_msgs.msg import OccupancyGrid
from nav_msgs.srv import GetMap
from rosgraph_msgs.msg import Log

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
import make_test_bag  # noqa: E402 (the shared test helpers in ../support)

NODE = "/minor"
WAIT = 30.0
MISSING_FRAME = "no_such_laser_frame"
# A scan whose frame has no tf waits in the node's tf2 message filter until that
# filter's queue (20) overflows: a lone one is never dropped nor reported, a laser
# publishing in an unknown frame is (after 20 scans). Send a burst, as such a laser would.
NO_TF_BURST = 25


def _ranges(value):
    def fn(scan):
        scan.ranges = [value] * len(scan.ranges)
        return scan
    return fn


def _fields(**kw):
    def fn(scan):
        for k, v in kw.items():
            setattr(scan, k, v)
        return scan
    return fn


# Malformed scans the node must reject (each counted in "rejected (malformed)").
REJECTED = [
    ("all NaN ranges", _ranges(float("nan"))),
    ("all -inf ranges", _ranges(float("-inf"))),
    ("all 0.0 ranges", _ranges(0.0)),
    ("no ranges", _fields(ranges=[], intensities=[])),
    ("angle_increment disagrees with ranges.size()",
     _fields(angle_increment=make_test_bag.ANGLE_INCREMENT / 2.0)),
    ("angle_max disagrees with ranges.size()", _fields(angle_max=math.pi)),
    ("NaN angle_increment", _fields(angle_increment=float("nan"))),
    ("range_min above range_max", _fields(range_min=5.0, range_max=1.0)),
]
# Odd but legal (REP 117: +inf is "no return"): processed, must not break anything.
ACCEPTED = [
    ("all +inf ranges", _ranges(float("inf"))),
]


def known_cells(grid):
    return int(np.count_nonzero(np.asarray(grid.data, dtype=np.int16) >= 0))


class BadInputCheck(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("slam_node_bad_input_check")
        cls.lock = threading.Lock()
        cls.warnings = []        # (name, msg) of WARN+ from the node
        cls.rejected = None      # "rejected (malformed)" from the diagnostics
        cls.n_particles = 0
        cls.maps = []
        rospy.Subscriber("/rosout", Log, cls._log_cb, queue_size=100)
        rospy.Subscriber("/diagnostics", DiagnosticArray, cls._diag_cb, queue_size=10)
        rospy.Subscriber("particles", PoseArray, cls._particles_cb, queue_size=10)
        rospy.Subscriber("map", OccupancyGrid, cls._map_cb, queue_size=2)
        rospy.wait_for_service("dynamic_map", timeout=WAIT)
        cls.get_map = rospy.ServiceProxy("dynamic_map", GetMap)
        cls.feed = make_test_bag.LivePublisher(seed=2).start()

        # Map a while on good scans only.
        deadline = time.time() + WAIT
        while time.time() < deadline and not (len(cls.maps) >= 2 and cls.rejected is not None):
            time.sleep(0.1)
        cls.known_before = known_cells(cls.get_map().map)
        cls.rejected_before = cls.rejected
        cls.particles_before = cls.n_particles

        # One malformed scan after each of the next good ones.
        def no_tf(scan):
            scan.header.frame_id = MISSING_FRAME
            return scan

        for _, fn in REJECTED + ACCEPTED:
            cls.feed.inject(fn)
        for _ in range(NO_TF_BURST):
            cls.feed.inject(no_tf)
        deadline = time.time() + WAIT
        while cls.feed.pending() and time.time() < deadline:
            time.sleep(0.05)
        cls.injected_at = time.time()
        deadline = time.time() + WAIT
        while time.time() < deadline and not cls._warned(MISSING_FRAME):
            time.sleep(0.1)
        time.sleep(2.5)   # a diagnostics period and a map update more

    @classmethod
    def tearDownClass(cls):
        cls.feed.stop()

    @classmethod
    def _log_cb(cls, msg):
        if msg.name == NODE and msg.level >= Log.WARN:
            with cls.lock:
                cls.warnings.append(msg.msg)

    @classmethod
    def _diag_cb(cls, msg):
        for status in msg.status:
            if status.name.endswith("PF-TinySLAM"):
                for kv in status.values:
                    if kv.key == "rejected (malformed)":
                        cls.rejected = int(kv.value)

    @classmethod
    def _particles_cb(cls, msg):
        cls.n_particles += 1

    @classmethod
    def _map_cb(cls, msg):
        cls.maps.append(msg)

    @classmethod
    def _warned(cls, text):
        with cls.lock:
            return [w for w in cls.warnings if text in w]

    def test_1_node_alive(self):
        self.assertTrue(rosnode.rosnode_ping(NODE, max_count=1, verbose=False),
                        "%s does not answer after the malformed scans" % NODE)
        self.assertEqual(self.feed.injected_published, len(REJECTED) + len(ACCEPTED) + NO_TF_BURST)

    def test_2_keeps_publishing(self):
        self.assertGreater(self.particles_before, 0, "no particles before the bad scans")
        n = self.n_particles
        deadline = time.time() + 15.0
        while self.n_particles < n + 5 and time.time() < deadline:
            time.sleep(0.05)
        self.assertGreaterEqual(self.n_particles, n + 5, "particles stopped after the bad scans")
        late_maps = [m for m in self.maps if m.header.stamp.to_sec() > self.injected_at]
        self.assertTrue(late_maps, "no map published after the bad scans")

    def test_3_keeps_its_map(self):
        self.assertGreater(self.known_before, 500, "too little map before the bad scans")
        after = known_cells(self.get_map().map)
        self.assertGreaterEqual(after, self.known_before,
                                "map shrank from %d to %d known cells" % (self.known_before, after))

    def test_4_rejections_counted(self):
        self.assertIsNotNone(self.rejected_before, "no diagnostics from %s" % NODE)
        self.assertGreaterEqual(self.rejected - self.rejected_before, len(REJECTED),
                                "diagnostics count %d rejected scans, %d malformed were sent"
                                % (self.rejected - self.rejected_before, len(REJECTED)))

    def test_5_warnings_on_rosout(self):
        self.assertTrue(self._warned("rejected"),
                        "no WARN mentioning 'rejected' from %s; got %s" % (NODE, self.warnings))
        self.assertTrue(self._warned(MISSING_FRAME),
                        "no WARN naming frame '%s' from %s; got %s"
                        % (MISSING_FRAME, NODE, self.warnings))


if __name__ == "__main__":
    rostest.rosrun("minor", "slam_node_bad_input_check", BadInputCheck, sys.argv)
