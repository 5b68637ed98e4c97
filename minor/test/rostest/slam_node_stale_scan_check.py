#!/usr/bin/env python3
"""rostest (see slam_node_stale_scan.test): a stale scan must not
reset the map.

Before the hardening, any scan stamped more than 1 s before the last processed
one was taken for a bag played again and reset the map; a scan stamped 0 did
too. Now live only the ROS clock going back resets: a stale scan is dropped and
counted ("stale (older than the last)"), one stamped 0 rejected ("rejected
(malformed)"), each with a WARN.
"""

import random
import os
import sys
import time
import unittest

import rospy
import rostest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
import make_test_bag  # noqa: E402 (the shared test helpers in ../support)
from node_probe import Monitor, NodeProbe, wait_for

NODE = "/minor"
WAIT = 30.0
SEED = 1302
RANDOM_SCANS = 40
DROP_TOLERANCE = 0.03  # known cells may move this share when the best particle changes
STALE = "stale (older than the last)"
REJECTED = "rejected (malformed)"
RESETS = "time jumps (map reset)"
PROCESSED = "scans processed (filter updates)"


def shifted(offset):
    def fn(scan):
        scan.header.stamp = scan.header.stamp + rospy.Duration.from_sec(offset)
        return scan
    return fn


def zero_stamp(scan):
    scan.header.stamp = rospy.Time(0)
    return scan


def random_stamps(seed, n):
    """n stamp offsets (s) from the good scan's: mostly past (some beyond the 1 s that
    used to mean a new run), some equal, some a little ahead; a few zero stamps."""
    rng = random.Random(seed)
    out = []
    for _ in range(n):
        kind = rng.random()
        if kind < 0.6:
            out.append(-rng.uniform(1.0, 4.0))
        elif kind < 0.8:
            out.append(-rng.uniform(0.0, 1.0))
        elif kind < 0.9:
            out.append(rng.uniform(0.0, 0.15))
        else:
            out.append(None)  # stamp 0
    return out


class StaleScanCheck(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("slam_node_stale_scan_check")
        cls.probe = probe = NodeProbe(NODE)
        rospy.wait_for_service("dynamic_map", timeout=WAIT)
        cls.feed = make_test_bag.LivePublisher(seed=4, injections_per_scan=2)
        cls.feed.wait_for_subscribers()
        cls.feed.start()
        cls.monitor = Monitor(probe, period=1.0).start()
        # Map a while (more than the 5 s the stale scan goes back).
        wait_for(lambda: probe.particles >= 30 and probe.counts() is not None, WAIT)
        cls.c0 = probe.next_diagnostics()

        # One scan 5 s stale.
        cls.feed.inject(shifted(-5.0))
        wait_for(lambda: probe.count(STALE) > cls.c0[STALE], 10.0)
        cls.c1 = probe.next_diagnostics()
        # One stamped 0.
        cls.feed.inject(zero_stamp)
        wait_for(lambda: probe.count(REJECTED) > cls.c1[REJECTED], 10.0)
        cls.c2 = probe.next_diagnostics()
        # A seeded random stream of stamps.
        cls.offsets = random_stamps(SEED, RANDOM_SCANS)
        for off in cls.offsets:
            cls.feed.inject(zero_stamp if off is None else shifted(off))
        wait_for(lambda: cls.feed.pending() == 0, WAIT)
        cls.particles_after = probe.particles
        time.sleep(3.0)
        cls.c3 = probe.next_diagnostics()
        cls.monitor.stop()
        cls.feed.stop()
        print("c0 %s\nc1 %s\nc2 %s\nc3 %s\n%s" % (cls.c0, cls.c1, cls.c2, cls.c3,
                                                 cls.monitor.summary()))

    def test_1_node_alive(self):
        self.assertTrue(self.probe.alive(), "%s does not answer after stale scans" % NODE)
        self.assertEqual(self.feed.injected_published, 2 + RANDOM_SCANS)

    def test_2_stale_scan_counted_not_reset(self):
        self.assertEqual(self.c1[STALE] - self.c0[STALE], 1,
                         "the scan 5 s stale is not counted stale: %s -> %s" % (self.c0, self.c1))
        self.assertEqual(self.c1[RESETS], 0, "a scan 5 s stale reset the map")

    def test_3_zero_stamp_rejected_not_reset(self):
        self.assertEqual(self.c2[REJECTED] - self.c1[REJECTED], 1,
                         "the scan stamped 0 is not counted rejected: %s -> %s"
                         % (self.c1, self.c2))
        self.assertEqual(self.c2[RESETS], 0, "a scan stamped 0 reset the map")

    def test_4_random_stamps_no_reset(self):
        self.assertEqual(self.c3[RESETS], 0, "the random stamps reset the map")
        zeros = sum(1 for o in self.offsets if o is None)
        self.assertGreaterEqual(self.c3[REJECTED] - self.c2[REJECTED], zeros)
        # Further back than the scan period, a scan is older than the last
        # processed one whatever the queue's order: stale. (Closer ones may be
        # processed in order, ahead of the good scan they followed.)
        past = sum(1 for o in self.offsets if o is not None and o < -0.25)
        self.assertGreaterEqual(self.c3[STALE] - self.c2[STALE], past)
        # And every scan is accounted for (one or two may still be in flight).
        unaccounted = self.c3["scans received"] - NodeProbe.accounted(self.c3)
        self.assertTrue(0 <= unaccounted <= 2, "%d scans unaccounted for: %s"
                        % (unaccounted, self.c3))

    def test_5_map_kept(self):
        self.assertGreater(len(self.monitor.samples), 5)
        self.assertFalse(self.monitor.drops(DROP_TOLERANCE),
                         "known cells dropped (t, most before, then): %s; %s"
                         % (self.monitor.drops(DROP_TOLERANCE), self.monitor.summary()))

    def test_6_warnings_on_rosout(self):
        self.assertTrue(self.probe.warned("before the last processed one"),
                        "no WARN about the stale scan; got %s" % self.probe.warnings)
        self.assertTrue(self.probe.warned("stamp is zero"),
                        "no WARN about the scan stamped 0; got %s" % self.probe.warnings)

    def test_7_maps_on(self):
        self.assertGreater(self.c3[PROCESSED], self.c2[PROCESSED] + 5)
        self.assertGreater(self.probe.particles, self.particles_after)


if __name__ == "__main__":
    rostest.rosrun("minor", "slam_node_stale_scan_check", StaleScanCheck, sys.argv)
