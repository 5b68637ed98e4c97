#!/usr/bin/env python3
"""rostest (see slam_node_distant_hits.test): distant hits and
odometry jumps must not grow the map without bound, nor wipe it.

Before the hardening, a hit at 1e5 m (any range under range_max counted) or a
particle carried 1e5 m by odometry grew every particle's map out to it, and
rendering that map for /map or dynamic_map took gigabytes. Now hits beyond
max_range (100 m) only clear free space, and an odometry jump faster than
max_odom_speed drops the scan and re-anchors odometry.

The distant-hit scans replace good ones (a scan at a good one's stamp would be
dropped as stale and prove nothing). By default the laser does not time its
beams (time_increment 0). With the private parameter beam_timing true it does,
as the LDS-01 does, and the node deskews each scan with odometry over its sweep:
the sweep that spans a jump was once spread along it; slam_node_odom_jump_deskew.test
(beam_timing true, distant_hits false) keeps that from coming back.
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

NODE = "/minor"
WAIT = 30.0
MAX_CELLS = 4e6        # the room is ~8 m x 6 m: ~20,000 cells at 0.05 m
MAX_RSS_MB = 300.0
MAP_TIMEOUT = 5.0      # s for dynamic_map to answer
DROP_TOLERANCE = 0.03  # known cells may move this share when the best particle changes
FAR_SCANS = 5          # of each kind


def far_beams(value, beams=(0, 45, 90, 135, 180, 225, 270, 315)):
    """A few beams at `value` m, range_max raised so that they count as hits."""
    def fn(scan):
        scan.range_max = 1e9
        r = list(scan.ranges)
        for k in beams:
            r[k] = value
        scan.ranges = r
        return scan
    return fn


def all_beams(value):
    def fn(scan):
        scan.range_max = 1e9
        scan.ranges = [value] * len(scan.ranges)
        return scan
    return fn


class DistantHitsCheck(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("slam_node_distant_hits_check")
        cls.distant_hits = rospy.get_param("~distant_hits", True)
        beam_timing = rospy.get_param("~beam_timing", False)
        cls.probe = NodeProbe(NODE)
        rospy.wait_for_service("dynamic_map", timeout=WAIT)
        cls.feed = make_test_bag.LivePublisher(seed=3, beam_timing=beam_timing)
        cls.feed.wait_for_subscribers()
        cls.feed.start()
        cls.monitor = Monitor(cls.probe, period=1.0, map_timeout=MAP_TIMEOUT).start()
        probe = cls.probe
        # Map a while on good scans only.
        wait_for(lambda: probe.particles >= 10 and probe.counts() is not None, WAIT)
        cls.before = probe.next_diagnostics()
        cls.sample_before = probe.map_sample(MAP_TIMEOUT)

        # Distant hits: a few beams at 1e5 m, then at 1000 m, then every beam at 1000 m.
        cls.far_scans = [far_beams(1e5)] * FAR_SCANS + [far_beams(1000.0)] * FAR_SCANS \
            + [all_beams(1000.0)] * FAR_SCANS if cls.distant_hits else []
        for fn in cls.far_scans:
            cls.feed.replace(fn)
        wait_for(lambda: cls.feed.pending() == 0, WAIT)
        time.sleep(1.0)
        # Odometry jumps 1e5 m, and 0.6 s later 1000 m (both within a second).
        cls.feed.shift_odom(1e5, 0.0)
        time.sleep(0.6)
        cls.feed.shift_odom(0.0, 1000.0)
        cls.jumped_at = time.time()
        cls.particles_at_jump = probe.particles
        # Go on mapping a while after them.
        time.sleep(5.0)
        cls.after = probe.next_diagnostics()
        cls.monitor.stop()
        cls.feed.stop()
        print("before %s\nafter %s\n%s" % (cls.before, cls.after, cls.monitor.summary()))

    def test_1_node_alive(self):
        self.assertTrue(self.probe.alive(), "%s does not answer after distant hits and "
                        "odometry jumps" % NODE)
        self.assertEqual(self.feed.replaced_published, len(self.far_scans))

    def test_2_dynamic_map_answers(self):
        self.assertIsNotNone(self.sample_before, "dynamic_map did not answer before the faults")
        late = self.probe.map_sample(MAP_TIMEOUT)
        self.assertIsNotNone(late, "dynamic_map does not answer within %.0f s" % MAP_TIMEOUT)
        self.assertFalse(self.monitor.unanswered(),
                         "dynamic_map did not answer within %.0f s at %d of %d samples"
                         % (MAP_TIMEOUT, len(self.monitor.unanswered()),
                            len(self.monitor.samples)))

    def test_3_map_size_bounded(self):
        self.assertGreater(len(self.monitor.samples), 5)
        self.assertLess(self.monitor.max_cells(), MAX_CELLS,
                        "the map grew to %d cells (%s)" % (self.monitor.max_cells(),
                                                          self.monitor.summary()))
        late = self.probe.map_sample(MAP_TIMEOUT)
        self.assertLess(late[1], MAX_CELLS)

    def test_4_memory_bounded(self):
        rss = self.monitor.max_rss()
        self.assertGreater(rss, 0.0, "could not read the node's VmRSS")
        self.assertLess(rss, MAX_RSS_MB, "the node's RSS reached %.0f MB" % rss)

    def test_5_odometry_jumps_counted(self):
        jumps = self.after["odometry jumps"] - self.before["odometry jumps"]
        self.assertEqual(jumps, 2, "diagnostics count %d odometry jumps, 2 were made" % jumps)

    def test_6_map_kept(self):
        self.assertGreater(self.sample_before[0], 500, "too little map before the faults")
        self.assertFalse(self.monitor.drops(DROP_TOLERANCE),
                         "known cells dropped (t, most before, then): %s; %s"
                         % (self.monitor.drops(DROP_TOLERANCE), self.monitor.summary()))
        self.assertEqual(self.after["time jumps (map reset)"], 0)

    def test_7_distant_hits_processed(self):
        # Taken in (as free space), not rejected nor dropped as stale.
        for key in ("rejected (malformed)", "stale (older than the last)",
                    "dropped, processing queue full"):
            self.assertEqual(self.after[key], self.before[key], key)

    def test_8_maps_on_after_the_jumps(self):
        self.assertGreaterEqual(self.probe.particles, self.particles_at_jump + 5,
                                "particles stopped after the odometry jumps")
        self.assertGreater(self.after["scans processed (filter updates)"],
                           self.before["scans processed (filter updates)"] + 10)


if __name__ == "__main__":
    rostest.rosrun("minor", "slam_node_distant_hits_check", DistantHitsCheck, sys.argv)
