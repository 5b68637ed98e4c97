#!/usr/bin/env python3
"""rostest: a seeded fuzz of every LaserScan field (see slam_node_fuzz.test).

Each mutant is a good scan with one to three fields changed (MUTATIONS). Unless
its stamp is one of the fields, it is stamped a few milliseconds after the good
scan it follows, so that the node takes it in order rather than as stale: the
well-formed mutants reach the filter, the others must be rejected. Seeded
(random.Random(SEED)): the same mutants every run.

Before the hardening a few beams at 1e5 m under a range_max of 1e9 grew the map
out to them (gigabytes), and a scan of 100000 beams was taken in whole.

First of all goes a scan stamped within tf's 30 s cache of the last
representable time (secs 2^32 - 1): tf2's BufferCore::addTransformableRequest,
which the node's tf filter calls, adds its cache time to the stamp and throws
"Time is out of dual 32-bit range", which once aborted the node from its
receive thread (private parameter last_stamp, default true). The private
parameter mutants (default 520) sets how many mutants go out.
"""

import math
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
SEED = 1308
MUTANTS = 520
PER_SCAN = 4           # mutants after each good scan (5 Hz): ~26 s
MAX_RSS_MB = 400.0
DROP_TOLERANCE = 0.03  # known cells may move this share when the best particle changes
FILTER_QUEUE = 50      # scans the node's tf filter holds (those waiting for ever stay)
NAN, INF = float("nan"), float("inf")
INC = make_test_bag.ANGLE_INCREMENT


LAST_STAMP = (2 ** 32 - 1, 999999999)


def _stamp(rng, scan):
    return rng.choice([
        rospy.Time(0),
        rospy.Time(1),                                        # far past
        scan.header.stamp - rospy.Duration(1000),             # older than the tf buffer
        scan.header.stamp + rospy.Duration(1e6),              # far future
        rospy.Time(2 ** 32 - 31, 0),                          # as late as tf2 allows
        rospy.Time(rng.randrange(0, 2 ** 32 - 31), rng.randrange(0, 10 ** 9)),  # anything
    ])


def _angle(rng):
    return rng.choice([NAN, INF, -INF, 0.0, -1e30, 1e30, -math.pi, 3 * math.pi, -INC])


def _ranges(rng, scan):
    n = len(scan.ranges)
    kind = rng.randrange(9)
    if kind == 0:
        return []
    if kind == 1:
        return [rng.choice([NAN, INF, -INF, 0.0, -1.0, 1e5, 1e30]) for _ in range(n)]
    if kind == 2:
        return [rng.choice([NAN, INF, -INF, 0.0, -1.0, 1e5])] * n
    if kind == 3:   # a few beams far away among good ones
        r = list(scan.ranges)
        for k in rng.sample(range(n), min(8, n)):
            r[k] = rng.choice([1e5, 1e9, 1e30])
        return r
    if kind == 4:
        return [1.0] * rng.choice([1, 2, 3, 359, 361, 720])      # disagrees with the angles
    if kind == 5:
        return [rng.uniform(0.0, 5.0) for _ in range(rng.choice([20000, 100000]))]
    if kind == 6:
        return [rng.uniform(-10.0, 1e6) for _ in range(n)]
    if kind == 7:
        return list(scan.ranges[::-1])
    return [r * rng.uniform(0.5, 2.0) for r in scan.ranges]


def _resampled(rng, scan):
    """As many beams as any, with angle fields that agree (a well-formed odd laser)."""
    n = rng.choice([1, 2, 3, 720, 16384, 16385])
    scan.ranges = [rng.uniform(0.1, 4.0) for _ in range(n)]
    scan.angle_increment = 2.0 * math.pi / n
    scan.angle_max = scan.angle_min + 2.0 * math.pi
    scan.time_increment = scan.scan_time / n
    scan.intensities = []


def _swap_limits(_rng, scan):
    scan.range_min, scan.range_max = scan.range_max, scan.range_min


MUTATIONS = {
    "stamp": lambda rng, s: setattr(s.header, "stamp", _stamp(rng, s)),
    "frame_id": lambda rng, s: setattr(s.header, "frame_id", rng.choice(
        ["", "no_such_frame", "x" * 5000, "/base_scan", "base_footprint", "odom", " "])),
    "angle_min": lambda rng, s: setattr(s, "angle_min", _angle(rng)),
    "angle_max": lambda rng, s: setattr(s, "angle_max", _angle(rng)),
    "angle_increment": lambda rng, s: setattr(s, "angle_increment", rng.choice(
        [NAN, INF, -INF, 0.0, -INC, 1e30, 1.5 * INC, 1e-9])),
    "time_increment": lambda rng, s: setattr(s, "time_increment", rng.choice(
        [NAN, INF, -1.0, 1e30, 0.01, 1e-3])),
    "scan_time": lambda rng, s: setattr(s, "scan_time", rng.choice([NAN, INF, -1.0, 1e30, 0.0])),
    "range_min": lambda rng, s: setattr(s, "range_min", rng.choice(
        [NAN, INF, -1.0, 0.0, 4.0, 1e9])),
    "range_max": lambda rng, s: setattr(s, "range_max", rng.choice(
        [NAN, INF, -1.0, 0.0, 0.05, 1e9, 1e30])),
    "range limits swapped": _swap_limits,
    "ranges": lambda rng, s: setattr(s, "ranges", _ranges(rng, s)),
    "beams (agreeing angles)": _resampled,
    "intensities": lambda rng, s: setattr(s, "intensities", rng.choice(
        [[0.0] * 5, [NAN] * len(s.ranges), [1.0] * 100000, [INF] * (len(s.ranges) + 1)])),
}


def last_stamp(scan):
    scan.header.stamp = rospy.Time(*LAST_STAMP)
    return scan


def mutants(seed, n, with_last_stamp=False):
    """n (names, fn) pairs: fn(good scan) -> a mutant."""
    rng = random.Random(seed)
    out = [(["stamp (the last one)"], last_stamp)] if with_last_stamp else []
    for _ in range(n - len(out)):
        names = rng.sample(sorted(MUTATIONS), rng.choice([1, 1, 2, 3]))
        sub = random.Random(rng.randrange(2 ** 32))

        def fn(scan, names=names, sub=sub):
            scan.header.stamp = scan.header.stamp + rospy.Duration(0, 1000000 * (1 + sub.randrange(4)))
            for name in names:
                MUTATIONS[name](sub, scan)
            return scan
        out.append((names, fn))
    return out


class FuzzCheck(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("slam_node_fuzz_check")
        cls.n_mutants = rospy.get_param("~mutants", MUTANTS)
        with_last_stamp = rospy.get_param("~last_stamp", True)
        cls.probe = probe = NodeProbe(NODE)
        rospy.wait_for_service("dynamic_map", timeout=WAIT)
        cls.feed = make_test_bag.LivePublisher(seed=8, injections_per_scan=PER_SCAN)
        cls.feed.wait_for_subscribers()
        cls.feed.start()
        cls.monitor = Monitor(probe, period=1.0, ping=True).start()
        wait_for(lambda: probe.particles >= 10 and probe.counts() is not None, WAIT)
        cls.before = probe.next_diagnostics()

        cls.mutants = mutants(SEED, cls.n_mutants, with_last_stamp)
        for _, fn in cls.mutants:
            cls.feed.inject(fn)
        wait_for(lambda: cls.feed.pending() == 0, cls.n_mutants / PER_SCAN * 0.4 + WAIT)
        cls.fuzzed = probe.next_diagnostics()
        cls.particles_fuzzed = probe.particles
        time.sleep(4.0)   # good scans only
        cls.feed.stop()
        cls.after = probe.settled_counts()
        cls.monitor.stop()
        used = {}
        for names, _ in cls.mutants:
            for n in names:
                used[n] = used.get(n, 0) + 1
        print("mutations %s\nbefore %s\nfuzzed %s\nafter %s\n%s"
              % (used, cls.before, cls.fuzzed, cls.after, cls.monitor.summary()))

    def test_1_node_alive_throughout(self):
        self.assertFalse(self.feed.errors, "mutants that could not be made")
        self.assertEqual(self.feed.injected_published, self.n_mutants)
        self.assertGreater(len(self.monitor.samples), 5 + self.n_mutants // PER_SCAN // 5)
        n = len(self.monitor.samples)
        self.assertEqual(len(self.monitor.not_alive()), 0, "%s did not answer a ping at %d of "
                         "%d samples" % (NODE, len(self.monitor.not_alive()), n))
        self.assertEqual(len(self.monitor.unanswered()), 0, "dynamic_map did not answer in time "
                         "at %d of %d samples" % (len(self.monitor.unanswered()), n))
        self.assertTrue(self.probe.alive(), "%s does not answer after the fuzz" % NODE)

    def test_2_map_kept(self):
        self.assertFalse(self.monitor.drops(DROP_TOLERANCE),
                         "known cells dropped (t, most before, then): %s; %s"
                         % (self.monitor.drops(DROP_TOLERANCE), self.monitor.summary()))
        self.assertEqual(self.after["time jumps (map reset)"], 0)

    def test_3_memory_bounded(self):
        rss = self.monitor.max_rss()
        self.assertGreater(rss, 0.0, "could not read the node's VmRSS")
        self.assertLess(rss, MAX_RSS_MB, "the node's RSS reached %.0f MB" % rss)

    def test_4_maps_good_scans_after(self):
        self.assertGreaterEqual(self.probe.particles, self.particles_fuzzed + 10,
                                "particles stopped after the fuzz")
        self.assertGreater(self.after["scans processed (filter updates)"],
                           self.fuzzed["scans processed (filter updates)"] + 10)

    def test_5_mutants_counted(self):
        a, b = self.after, self.before
        self.assertGreater(a["rejected (malformed)"] - b["rejected (malformed)"],
                           self.n_mutants // 4)
        # Every scan received is accounted for, but those that wait in the tf filter
        # for a transform that never comes (far-future stamps, unknown frames).
        unaccounted = a["scans received"] - NodeProbe.accounted(a)
        self.assertTrue(0 <= unaccounted <= FILTER_QUEUE + 10, "%d unaccounted: %s"
                        % (unaccounted, a))


if __name__ == "__main__":
    rostest.rosrun("minor", "slam_node_fuzz_check", FuzzCheck, sys.argv)
