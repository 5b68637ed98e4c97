#!/usr/bin/env python3
"""End-to-end check of localization_node against the simulator's ground truth.

One drive through the house, in phases counted in simulated seconds and metres
of the robot's travel (never wall time):
  1. no initial pose: the node must say `tracking` on localization_quality
     within ~max_travel_to_localize metres of travel;
  2. every confident `pose` from then on is compared with ground_truth/odom
     carried into the map frame (~map_in_world: the map frame's x, y, yaw in
     the world frame): median <= ~max_median_error, none beyond ~max_wrong;
  3. with ~kidnap: on reaching bedroom B the robot is teleported (sim's ~teleport)
     to the living room, 3.8 m away; the node must say `lost` within
     ~max_lost_delay sim seconds, publish `pose` with a large covariance while
     lost, then say `tracking` again within ~max_travel_to_relocalize metres,
     its first pose within ~max_relocalized_error of the truth;
  4. on reaching the living room's west end the robot is teleported 3.0 m east
     and an `initialpose` at its true pose is sent: the node's next poses must
     be within ~max_reseed_error of the truth.
Samples between a teleport and the node's answer to it are not scored.
"""
import math
import statistics
import sys
import threading
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import Pose2D, PoseWithCovarianceStamped
from nav_msgs.msg import Odometry

from minor.trajectory import yaw_of

# Waypoints of the test's route (localization_node_house.test) where the robot is
# teleported, and where to: a free place from which the straight line to the
# route's next waypoint (or back to this one) is free too.
KIDNAP_AT, KIDNAP_TO = (0.0, 1.2), (0.0, -2.6, math.pi / 2)     # bedroom B -> living room
RESEED_AT, RESEED_TO = (-3.0, -0.4), (0.0, -0.4, 0.0)            # along the living room
NEAR = 0.12        # m from a waypoint that counts as reaching it (autodrive: 0.1)
SCAN_PERIOD = 0.2  # s, the LDS-01's
CONFIDENT = 100.0  # m^2: a pose with a larger x variance is not confident (lost: 1e4)


def compose(a, b):
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1],
            math.atan2(math.sin(a[2] + b[2]), math.cos(a[2] + b[2])))


def inverse(a):
    c, s = math.cos(a[2]), math.sin(a[2])
    return (-c * a[0] - s * a[1], s * a[0] - c * a[1], -a[2])


class Drive(object):
    """What the checker heard, under one lock."""

    def __init__(self, world_to_map):
        self.world_to_map = world_to_map
        self.lock = threading.Lock()
        self.truth = []    # (t, x, y, yaw) in the map frame
        self.travel = 0.0  # m driven, teleports not counted
        self.poses = []    # (t, x, y, yaw, var_x)
        self.states = []   # (t of the newest truth when heard, state)

    def on_truth(self, msg):
        p = msg.pose.pose
        world = (p.position.x, p.position.y, yaw_of(p.orientation))
        with self.lock:
            m = compose(self.world_to_map, world)
            if self.truth:
                step = math.hypot(m[0] - self.truth[-1][1], m[1] - self.truth[-1][2])
                self.travel += step if step < 0.5 else 0.0   # a teleport is not travel
            self.truth.append((msg.header.stamp.to_sec(),) + m)
            self.world = world

    def on_pose(self, msg):
        p = msg.pose.pose
        with self.lock:
            self.poses.append((msg.header.stamp.to_sec(), p.position.x, p.position.y,
                               yaw_of(p.orientation), msg.pose.covariance[0]))

    def on_quality(self, msg):
        with self.lock:
            t = self.truth[-1][0] if self.truth else 0.0
            if not self.states or self.states[-1][1] != msg.message:
                rospy.loginfo("localization: %s at sim %.2f s, travel %.2f m",
                              msg.message, t, self.travel)
            self.states.append((t, msg.message))

    def truth_at(self, stamp):
        with self.lock:
            best = min(self.truth, key=lambda r: abs(r[0] - stamp))
        return best if abs(best[0] - stamp) < 0.1 else None

    def error(self, pose):
        truth = self.truth_at(pose[0])
        return None if truth is None else math.hypot(pose[1] - truth[1], pose[2] - truth[2])

    def now(self):
        with self.lock:
            return (self.truth[-1][0], self.travel, self.world) if self.truth else \
                (0.0, 0.0, None)


class LocalizationNodeHouse(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        g = rospy.get_param
        cls.kidnap = bool(g("~kidnap", False))
        map_in_world = tuple(float(v) for v in g("~map_in_world"))
        cls.d = Drive(inverse(map_in_world))
        cls.subs = [rospy.Subscriber("ground_truth/odom", Odometry, cls.d.on_truth, queue_size=50),
                    rospy.Subscriber("pose", PoseWithCovarianceStamped, cls.d.on_pose,
                                     queue_size=50),
                    rospy.Subscriber("localization_quality", DiagnosticStatus,
                                     cls.d.on_quality, queue_size=50)]
        cls.teleport = rospy.Publisher("/sim/teleport", Pose2D, queue_size=1, latch=True)
        cls.initialpose = rospy.Publisher("initialpose", PoseWithCovarianceStamped,
                                          queue_size=1, latch=True)
        cls.max_sim = float(g("~max_sim_time", 240.0))   # sim s: the whole drive
        cls.r = {}
        try:
            cls.run_drive(g)
        except RuntimeError as e:   # a phase not reached: the tests say which
            rospy.logerr("localization check: %s", e)
            cls.r["stopped"] = str(e)
        rospy.loginfo("localization check results: %s", cls.r)

    @classmethod
    def wait(cls, until, what):
        """Waits (sim time) until `until()` is true; RuntimeError after the drive's end."""
        while not until():
            if rospy.is_shutdown():
                raise RuntimeError("shut down while waiting for %s" % what)
            with cls.d.lock:
                started = cls.d.truth[0][0] if cls.d.truth else None
            if started is not None and cls.d.now()[0] > started + cls.max_sim:
                raise RuntimeError("%s not seen in %.0f sim s" % (what, cls.max_sim))
            rospy.sleep(0.05)

    @classmethod
    def state_since(cls, t0):
        with cls.d.lock:
            return [(t, s) for t, s in cls.d.states if t >= t0]

    @classmethod
    def wait_near(cls, waypoint, after):
        def near():
            t, _, w = cls.d.now()
            return w is not None and t > after and \
                math.hypot(w[0] - waypoint[0], w[1] - waypoint[1]) < NEAR
        cls.wait(near, "the robot at %s" % (waypoint,))

    @classmethod
    def do_teleport(cls, to):
        before = cls.d.now()[0]
        cls.teleport.publish(Pose2D(x=to[0], y=to[1], theta=to[2]))

        def arrived():
            t, _, w = cls.d.now()
            return t > before and math.hypot(w[0] - to[0], w[1] - to[1]) < 0.1
        cls.wait(arrived, "the teleport to %s" % (to,))
        with cls.d.lock:   # the stamp of the jump, not when this loop saw it
            jump = next(r[0] for r in cls.d.truth if r[0] > before and math.hypot(
                r[1] - cls.d.truth[-1][1], r[2] - cls.d.truth[-1][2]) < 0.1)
        return jump

    @classmethod
    def run_drive(cls, g):
        d, r = cls.d, cls.r
        cls.wait(lambda: d.now()[2] is not None, "ground truth")
        start = d.now()[0]
        cls.wait(lambda: any(s == "tracking" for _, s in cls.state_since(0.0)), "localized")
        r["localized_t"], r["localized_travel"], _ = d.now()
        r["localized_after_s"] = r["localized_t"] - start
        scored_from = r["localized_t"]
        gaps = []   # (from, to) sim s not scored: between a teleport and the node's answer
        # Some tracking before anything else.
        cls.wait(lambda: d.now()[0] > r["localized_t"] + 15.0, "15 s of tracking")
        if cls.kidnap:
            cls.wait_near(KIDNAP_AT, 0.0)
            t_k = cls.do_teleport(KIDNAP_TO)
            travel_k = d.now()[1]
            r["kidnap_t"] = t_k
            cls.wait(lambda: any(s == "lost" for _, s in cls.state_since(t_k)), "lost")
            r["lost_after_s"] = next(t for t, s in cls.state_since(t_k) if s == "lost") - t_k
            t_lost = d.now()[0]
            cls.wait(lambda: any(s == "tracking" for t, s in cls.state_since(t_lost)),
                     "localized again")
            t_found = next(t for t, s in cls.state_since(t_lost) if s == "tracking")
            r["relocalized_travel"] = d.now()[1] - travel_k
            r["relocalized_after_s"] = t_found - t_k
            # A scan begun a period before the jump sweeps over it.
            gaps.append((t_k - SCAN_PERIOD, t_lost))
            r["t_found"] = t_found
            cls.wait(lambda: d.now()[0] > t_found + 10.0, "10 s of tracking after the kidnap")
        cls.wait_near(RESEED_AT, d.now()[0])
        t_r = cls.do_teleport(RESEED_TO)
        cls.wait(lambda: d.now()[0] > t_r + 0.3, "a scan after the teleport")
        t, _, w = d.now()
        m = compose(d.world_to_map, w)
        msg = PoseWithCovarianceStamped()
        msg.header.frame_id = "map"
        msg.header.stamp = rospy.Time.from_sec(t)
        msg.pose.pose.position.x, msg.pose.pose.position.y = m[0], m[1]
        msg.pose.pose.orientation.z, msg.pose.pose.orientation.w = \
            math.sin(m[2] / 2), math.cos(m[2] / 2)
        msg.pose.covariance[0] = msg.pose.covariance[7] = 0.05 ** 2
        msg.pose.covariance[35] = 0.03 ** 2
        cls.initialpose.publish(msg)
        r["initialpose_t"] = t
        # The scan stamped 0.25 s after the message started after it arrived.
        cls.wait(lambda: d.now()[0] > t + 5.0, "5 s after the initialpose")
        gaps.append((t_r - SCAN_PERIOD, t + 0.25))
        r["gaps"] = gaps
        r["scored_from"] = scored_from
        r["end"] = d.now()[0]

    def confident(self, since=0.0):
        with self.d.lock:
            poses = list(self.d.poses)
        out = []
        for p in poses:
            if p[0] < since or p[4] >= CONFIDENT:
                continue
            if any(a <= p[0] < b for a, b in self.r.get("gaps", [])):
                continue
            e = self.d.error(p)
            if e is not None:
                out.append((p[0], e))
        return out

    def test_a_localizes_within_bounded_travel(self):
        self.assertIn("localized_travel", self.r, self.r.get("stopped"))
        rospy.loginfo("localized after %.1f sim s, %.2f m of travel",
                      self.r["localized_after_s"], self.r["localized_travel"])
        self.assertLessEqual(self.r["localized_travel"],
                             float(rospy.get_param("~max_travel_to_localize", 3.0)))

    def test_b_pose_follows_truth(self):
        self.assertIn("end", self.r, self.r.get("stopped"))
        errors = [e for _, e in self.confident(self.r["scored_from"])]
        self.assertGreater(len(errors), 100, "too few confident poses scored")
        med, worst = statistics.median(errors), max(errors)
        rospy.loginfo("pose error over %d samples: median %.4f m, max %.4f m", len(errors),
                      med, worst)
        self.assertLessEqual(med, float(rospy.get_param("~max_median_error", 0.05)))
        # Localized at a wrong place at any sample outside the teleports' gaps.
        self.assertLessEqual(worst, float(rospy.get_param("~max_wrong", 0.5)))

    def test_c_kidnap_lost_then_found(self):
        if not self.kidnap:
            self.skipTest("~kidnap is false")
        self.assertIn("t_found", self.r, self.r.get("stopped"))
        rospy.loginfo("kidnap: lost %.1f sim s after, localized again %.1f sim s and %.2f m "
                      "after", self.r["lost_after_s"], self.r["relocalized_after_s"],
                      self.r["relocalized_travel"])
        self.assertLessEqual(self.r["lost_after_s"], float(rospy.get_param("~max_lost_delay",
                                                                           5.0)))
        self.assertLessEqual(self.r["relocalized_travel"],
                             float(rospy.get_param("~max_travel_to_relocalize", 4.0)))
        with self.d.lock:
            poses = list(self.d.poses)
        t_lost = self.r["kidnap_t"] + self.r["lost_after_s"]
        first = [p for p in poses if p[0] >= t_lost and p[4] < CONFIDENT]
        self.assertTrue(first, "no confident pose after the relocalization")
        # Every pose from the node's "lost" to its first confident one says "anywhere".
        lost = [p for p in poses if t_lost <= p[0] < first[0][0]]
        self.assertTrue(lost, "no pose published while lost")
        self.assertGreaterEqual(min(p[4] for p in lost), 1000.0,
                                "a pose while lost has a small x variance")
        e = self.d.error(first[0])
        rospy.loginfo("first pose after the relocalization: %.3f m from the truth", e)
        self.assertLessEqual(e, float(rospy.get_param("~max_relocalized_error", 0.10)))

    def test_d_initialpose_reseeds(self):
        self.assertIn("end", self.r, self.r.get("stopped"))
        t = self.r["initialpose_t"]
        with self.d.lock:
            poses = list(self.d.poses)
        before = [p for p in poses if self.r["gaps"][-1][0] <= p[0] < t]
        after = [p for p in poses if p[0] >= t + 0.25][:5]
        self.assertEqual(len(after), 5, "too few poses after the initialpose")
        errors = [self.d.error(p) for p in after]
        rospy.loginfo("initialpose at sim %.2f s: poses after the teleport, before it: %s; "
                      "the 5 poses after: %s m", t,
                      ", ".join("%.2f s %s m" % (p[0], "-" if self.d.error(p) is None
                                                  else "%.3f" % self.d.error(p))
                                for p in before),
                      ", ".join("%.3f" % e for e in errors))
        self.assertLessEqual(max(errors), float(rospy.get_param("~max_reseed_error", 0.10)))


if __name__ == "__main__":
    rospy.init_node("localization_node_check")
    rostest.rosrun("minor", "localization_node_check", LocalizationNodeHouse, sys.argv)
