#!/usr/bin/env python3
"""End-to-end check: waits for the demo recorder's scores and asserts them.

Params: ~out_dir (where demo.launch writes), ~max_ate (m, SE(2)-aligned ATE RMSE),
~min_f1 (occupied-cell F1 against the world's ground truth), ~timeout (wall s),
~replay_bag (optional: a bag recorded by the run; slam_offline replays it and its
map must agree with the live one, F1 >= ~min_replay_f1), ~graph_topic (optional:
the loop-closure graph's MarkerArray must arrive there, with the run's nodes and at
least ~min_closures closure edges).
"""
import json
import os
import subprocess
import sys
import time
import unittest

import rospy
import rostest
from visualization_msgs.msg import Marker, MarkerArray

from minor import map_io
from minor.binaries import find_slam_offline
from minor.map_metrics import map_quality
from minor.trajectory import associate, load_csv
from minor.trajectory_metrics import align_se2


class EndToEnd(unittest.TestCase):
    def setUp(self):
        self.out_dir = rospy.get_param("~out_dir")
        self.timeout = float(rospy.get_param("~timeout", 240.0))
        self.started = time.time()
        self.graph = None

    def on_graph(self, msg):
        self.graph = msg

    def check_graph(self):
        """The graph as saved: its nodes, and the closure edges it draws."""
        # Subscribed only now: the latched graph is then the one ~save_map sent,
        # after its last search, not one from before.
        self.graph_sub = rospy.Subscriber(rospy.get_param("~graph_topic"), MarkerArray,
                                          self.on_graph, queue_size=1)
        deadline = time.time() + 10
        while self.graph is None and time.time() < deadline:
            time.sleep(0.2)
        self.assertIsNotNone(self.graph, "no loop-closure graph markers received")
        by_ns = {m.ns: m for m in self.graph.markers}
        self.assertIn("nodes", by_ns)
        self.assertEqual(by_ns["nodes"].action, Marker.ADD)
        self.assertGreater(len(by_ns["nodes"].points), 30, "the graph has too few nodes")
        closures = by_ns.get("closures")
        edges = len(closures.points) // 2 if closures and closures.action == Marker.ADD else 0
        rospy.loginfo("loop graph: %d nodes, %d closure edges", len(by_ns["nodes"].points), edges)
        self.assertGreaterEqual(edges, int(rospy.get_param("~min_closures", 0)),
                                "too few loop closures in the graph")

    def wait_for_scores(self):
        path = os.path.join(self.out_dir, "scores.json")
        deadline = time.time() + self.timeout
        while time.time() < deadline and not rospy.is_shutdown():
            # Only this run's scores: a file left by the run before (this test run
            # twice in a row) is removed by the recorder as this run starts.
            try:
                if os.path.getmtime(path) > self.started:
                    time.sleep(0.5)  # the report is written right after
                    with open(path) as f:
                        return json.load(f)
            except (OSError, ValueError):
                pass  # not there yet, gone, or half written: look again
            time.sleep(0.5)
        self.fail("no scores in %s after %.0f s: the run did not finish" % (path, self.timeout))

    def test_run_meets_accuracy(self):
        scores = self.wait_for_scores()
        ate = scores["ate"]["rmse_m"]
        f1 = scores["map"]["f1"]
        rospy.loginfo("e2e %s: ATE %.3f m (unaligned %.3f m), F1 %.3f", self.out_dir, ate,
                      scores["ate_unaligned"]["rmse_m"], f1)
        # Poses of the scans that updated the filter (0.2 m / 0.2 rad apart by default).
        self.assertGreater(scores["association"]["n_matched"], 30, "too few poses scored")
        self.assertLessEqual(ate, float(rospy.get_param("~max_ate", 0.05)))
        self.assertGreaterEqual(f1, float(rospy.get_param("~min_f1", 0.90)))
        if rospy.get_param("~graph_topic", ""):
            self.check_graph()
        bag = rospy.get_param("~replay_bag", "")
        if bag:
            deadline = time.time() + 30
            while not os.path.exists(bag + ".active") and not os.path.exists(bag) \
                    and time.time() < deadline:
                time.sleep(0.5)
            # rosbag record closes the bag at shutdown; stop it through its node.
            subprocess.run(["rosnode", "kill", "/record"], capture_output=True, check=False)
            deadline = time.time() + 30
            while not os.path.exists(bag) and time.time() < deadline:
                time.sleep(0.5)
            self.assertTrue(os.path.exists(bag), "the run recorded no bag at %s" % bag)
            replay = os.path.join(self.out_dir, "replay")
            offline = find_slam_offline()
            self.assertIsNotNone(offline, "slam_offline not found (see minor.binaries)")
            res = subprocess.run([offline, "--bag", bag, "--out", replay],
                                 capture_output=True, text=True, timeout=300, check=False)
            self.assertEqual(res.returncode, 0, res.stderr)
            live = map_io.load_map(os.path.join(self.out_dir, "map.yaml"))
            again = map_io.load_map(os.path.join(replay, "map.yaml"))
            # The replay's map frame starts at the bag's first scan, which the
            # recorder may have caught later than the live node: compare the maps
            # in the frame that best aligns the two trajectories.
            live_traj = load_csv(os.path.join(self.out_dir, "trajectory.csv"))
            replay_traj = load_csv(os.path.join(replay, "trajectory.csv"))
            # The live poses are those of gated scans, about a second apart.
            t, rep, liv = associate(replay_traj, live_traj, max_gap=3.0)
            self.assertGreater(len(t), 30, "the replay and the live run share too few stamps")
            transform = align_se2(rep[:, :2], liv[:, :2])
            agree = map_quality(again, live, transform)
            rospy.loginfo("replay vs live map: F1 %.3f", agree["f1"])
            self.assertGreaterEqual(agree["f1"], float(rospy.get_param("~min_replay_f1", 0.8)))


if __name__ == "__main__":
    rospy.init_node("e2e_check")
    rostest.rosrun("minor", "e2e_check", EndToEnd, sys.argv)
