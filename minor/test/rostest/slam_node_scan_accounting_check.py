#!/usr/bin/env python3
"""rostest: every scan counted (see slam_node_scan_accounting.test).

Before the hardening, scans dropped by the tf filter were counted nowhere, and
nothing told scans lost before the node. Now /diagnostics has
  received == processed + gated + waiting-for-tf + queue-full + paused
              + rejected + no-transform + stale + odometry-jump drops
and "lost before the node (seq gaps)" from the gaps in header.seq.

rospy numbers a topic's messages itself (header.seq = 1, 2, ... per publishing
process, once a subscriber is connected), so the feed skips numbers on purpose
(LivePublisher.skip_seq) to stand for scans lost on the way. rospy's own
publisher queue, or the node's subscriber queue, may drop some too: those are
gaps as well. So what the node saw, received + lost, must be exactly the last
seq the feed sent, and lost at least what it skipped.

Odometry tf pauses once for 1.5 s, so that scans are also dropped by the tf
wait (the node gives up on a scan 1 s of data time after its stamp, by its
tf_wait_max_age) and by the processing queue when those it held come out at
once: causes that must show in the counts.
"""

import os
import sys
import time
import unittest

import rospy
import rostest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
import make_test_bag  # noqa: E402 (the shared test helpers in ../support)
from node_probe import LOST_UPSTREAM, RECEIVED, NodeProbe

NODE = "/minor"
WAIT = 30.0
RATE = 50.0         # Hz
BEAMS = 1440
DURATION = 15.0     # s
SKIPS = (1, 5, 17)  # header.seq numbers skipped, at three moments
QUEUE = 10          # the node's default scan_queue_size
ODOM_PAUSE = 1.5    # s


class ScanAccountingCheck(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("slam_node_scan_accounting_check")
        cls.probe = probe = NodeProbe(NODE)
        rospy.wait_for_service("dynamic_map", timeout=WAIT)
        cls.feed = make_test_bag.LivePublisher(seed=7, period=1.0 / RATE, beams=BEAMS)
        # Connected before the first scan: the node sees seq from 1.
        cls.connected = cls.feed.wait_for_subscribers()
        cls.feed.start()
        start = time.time()
        for k, skip in enumerate(SKIPS):
            time.sleep(DURATION / (len(SKIPS) + 1))
            cls.feed.skip_seq(skip)
            if k == 1:
                cls.feed.pause_odom(ODOM_PAUSE)
        time.sleep(max(0.0, DURATION - (time.time() - start)))
        cls.feed.stop()
        cls.elapsed = time.time() - start
        cls.last_seq = cls.feed.last_seq()
        cls.counts = probe.settled_counts()
        print("%d scans in %.1f s (last seq %d, %d skipped); node: %s"
              % (cls.feed.scans_published, cls.elapsed, cls.last_seq, cls.feed.seq_skipped,
                 cls.counts))

    def test_1_fed_fast(self):
        self.assertTrue(self.connected)
        self.assertEqual(self.feed.seq_skipped, sum(SKIPS))
        self.assertEqual(self.last_seq, self.feed.scans_published + sum(SKIPS))
        # rospy.Rate keeps up, within reason, on a loaded machine.
        self.assertGreater(self.feed.scans_published / self.elapsed, 0.6 * RATE)
        self.assertTrue(self.probe.alive())

    def test_2_every_scan_accounted_for(self):
        c = self.counts
        unaccounted = c[RECEIVED] - NodeProbe.accounted(c)
        self.assertTrue(0 <= unaccounted <= QUEUE,
                        "%d of %d scans received are neither processed, gated nor counted "
                        "under a cause: %s" % (unaccounted, c[RECEIVED], c))
        self.assertGreater(c["scans processed (filter updates)"], 5)
        # The odometry pause dropped scans, counted under their causes.
        self.assertGreater(c["dropped waiting for tf"], 0, c)
        self.assertGreater(c["dropped, processing queue full"], 0, c)
        self.assertGreater(self.feed.scans_without_odom, 50)

    def test_3_lost_before_the_node_matches_seq(self):
        c = self.counts
        self.assertEqual(c[RECEIVED] + c[LOST_UPSTREAM], self.last_seq,
                         "the node saw %d scans and %d lost, the feed numbered %d"
                         % (c[RECEIVED], c[LOST_UPSTREAM], self.last_seq))
        self.assertGreaterEqual(c[LOST_UPSTREAM], sum(SKIPS))


if __name__ == "__main__":
    rostest.rosrun("minor", "slam_node_scan_accounting_check", ScanAccountingCheck, sys.argv)
