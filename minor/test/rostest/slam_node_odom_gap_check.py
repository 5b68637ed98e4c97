#!/usr/bin/env python3
"""rostest (see slam_node_odom_gap.test): odometry tf stopping for a
few seconds while scans go on.

Before the hardening, the scans of the gap waited in a tf filter of 20 and those
it pushed out, or the processing queue dropped when they came out at once, were
counted nowhere. Now every scan the node receives ends up processed, gated, or
counted under one cause (waiting for tf, queue full, no transform at its stamp,
...), and nothing resets the map.
"""

import os
import sys
import time
import unittest

import rospy
import rostest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
import make_test_bag  # noqa: E402 (the shared test helpers in ../support)
from node_probe import Monitor, NodeProbe, wait_for

NODES = {"/minor": 2, "/q10/minor": 10}  # node: scan_queue_size
WAIT = 30.0
GAP = 4.0              # s without odometry tf
DROP_TOLERANCE = 0.03  # known cells may move this share when the best particle changes
PROCESSED = "scans processed (filter updates)"


class OdomGapCheck(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("slam_node_odom_gap_check")
        cls.probes = {n: NodeProbe(n) for n in NODES}
        for n in NODES:
            rospy.wait_for_service(n.rsplit("/", 1)[0] + "/dynamic_map", timeout=WAIT)
        cls.feed = make_test_bag.LivePublisher(seed=5)
        cls.feed.wait_for_subscribers(len(NODES))
        cls.feed.start()
        cls.monitors = {n: Monitor(p, period=1.0).start() for n, p in cls.probes.items()}
        for p in cls.probes.values():
            wait_for(lambda: p.particles >= 15 and p.counts() is not None, WAIT)
        cls.before = {n: p.next_diagnostics() for n, p in cls.probes.items()}

        cls.feed.pause_odom(GAP)
        wait_for(lambda: not cls.feed.odom_paused(), GAP + 5.0)
        cls.resumed = {n: p.next_diagnostics() for n, p in cls.probes.items()}
        time.sleep(4.0)
        cls.particles_late = {n: p.particles for n, p in cls.probes.items()}
        cls.feed.stop()
        cls.after = {n: p.settled_counts() for n, p in cls.probes.items()}
        for m in cls.monitors.values():
            m.stop()
        for n in NODES:
            print("%s\n before %s\n resumed %s\n after %s\n %s"
                  % (n, cls.before[n], cls.resumed[n], cls.after[n], cls.monitors[n].summary()))
        print("%d scans published, %d of them without odometry"
              % (cls.feed.scans_published, cls.feed.scans_without_odom))

    def test_1_nodes_alive(self):
        for n, p in self.probes.items():
            self.assertTrue(p.alive(), "%s does not answer after the odometry gap" % n)
        self.assertGreaterEqual(self.feed.scans_without_odom, int(GAP / make_test_bag.SCAN_PERIOD) - 2)

    def test_2_no_reset(self):
        for n in NODES:
            self.assertEqual(self.after[n]["time jumps (map reset)"], 0, n)

    def test_3_map_kept(self):
        for n, m in self.monitors.items():
            self.assertGreater(len(m.samples), 8, n)
            self.assertFalse(m.drops(DROP_TOLERANCE),
                             "%s: known cells dropped (t, most before, then): %s; %s"
                             % (n, m.drops(DROP_TOLERANCE), m.summary()))

    def test_4_every_scan_accounted_for(self):
        for n, queue in NODES.items():
            c = self.after[n]
            unaccounted = c["scans received"] - NodeProbe.accounted(c)
            self.assertTrue(0 <= unaccounted <= queue,
                            "%s: %d of %d scans received are neither processed, gated nor "
                            "counted under a cause: %s" % (n, unaccounted, c["scans received"], c))
            # The node got (about) all the feed sent, the gap included.
            self.assertGreaterEqual(c["scans received"], self.feed.scans_published - 2, n)

    def test_5_gap_scans_accounted_for(self):
        # What came in from just before the gap to the end: processed, or a cause.
        for n in NODES:
            b, a = self.before[n], self.after[n]
            received = a["scans received"] - b["scans received"]
            self.assertGreater(received, self.feed.scans_without_odom, n)
            self.assertLessEqual(received - (NodeProbe.accounted(a) - NodeProbe.accounted(b)),
                                 NODES[n], "%s: %s -> %s" % (n, b, a))

    def test_6_maps_on_after_the_gap(self):
        for n in NODES:
            self.assertGreater(self.after[n][PROCESSED], self.resumed[n][PROCESSED] + 5,
                               "%s stopped mapping after the odometry gap" % n)


if __name__ == "__main__":
    rostest.rosrun("minor", "slam_node_odom_gap_check", OdomGapCheck, sys.argv)
