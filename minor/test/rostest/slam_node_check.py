#!/usr/bin/env python3
"""rostest checks of slam_node (see slam_node.test), fed live by make_test_bag.py --live.

Latched map consistent with map_metadata and dynamic_map, N particles, the
future-dated map->odom tf, ~save_map files that a map_server reader loads,
~pause and ~reset. Timeouts are generous; no tight timing is asserted.
"""

import os
import shutil
import subprocess
import sys
import threading
import time
import unittest

import numpy as np
import yaml
import rospy
import rostest
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseArray, PoseWithCovarianceStamped
from nav_msgs.msg import MapMetaData, OccupancyGrid
from nav_msgs.srv import GetMap
from sensor_msgs.msg import LaserScan
from std_srvs.srv import SetBool, Trigger
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import MarkerArray

from minor.map_io import load_map

PKG_DIR = os.path.dirname(os.path.dirname(os.path.realpath(__file__)))

NODE = "/minor"
PARTICLES = 5
WAIT = 30.0      # s for the first message of anything
SETTLE = 3.0     # s after ~pause for an in-flight scan and one last map to go out


def known_cells(grid):
    return int(np.count_nonzero(np.asarray(grid.data, dtype=np.int16) >= 0))


class Recorder:
    """Keeps the last message of a topic and counts them."""

    def __init__(self, topic, cls):
        self.lock = threading.Lock()
        self.count = 0
        self.last = None
        self.last_wall = None
        self.sub = rospy.Subscriber(topic, cls, self._cb, queue_size=10)

    def _cb(self, msg):
        with self.lock:
            self.count += 1
            self.last = msg
            self.last_wall = time.time()

    def snapshot(self):
        with self.lock:
            return self.count, self.last

    def wait_count(self, count, timeout=WAIT, predicate=None):
        """Waits until more than `count` messages came (the last satisfying predicate)."""
        deadline = time.time() + timeout
        while time.time() < deadline and not rospy.is_shutdown():
            n, msg = self.snapshot()
            if n > count and (predicate is None or predicate(msg)):
                return msg
            time.sleep(0.05)
        return None


class SlamNodeCheck(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("slam_node_check")
        cls.tf_buffer = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)
        cls.map = Recorder("map", OccupancyGrid)
        cls.metadata = Recorder("map_metadata", MapMetaData)
        cls.particles = Recorder("particles", PoseArray)
        cls.scans = Recorder("scan", LaserScan)
        cls.diagnostics = Recorder("/diagnostics", DiagnosticArray)
        cls.graph = Recorder("loop_graph", MarkerArray)
        cls.map_to_odom_lead = []  # stamp - now at reception, s
        cls.tf_sub = rospy.Subscriber("/tf", TFMessage, cls._tf_cb, queue_size=100)
        for name in ("dynamic_map", NODE + "/save_map", NODE + "/reset", NODE + "/pause"):
            rospy.wait_for_service(name, timeout=WAIT)
        cls.get_map = rospy.ServiceProxy("dynamic_map", GetMap)
        cls.save_map = rospy.ServiceProxy(NODE + "/save_map", Trigger)
        cls.reset = rospy.ServiceProxy(NODE + "/reset", Trigger)
        cls.pause = rospy.ServiceProxy(NODE + "/pause", SetBool)
        cls.map_file = rospy.get_param(NODE + "/map_file")

    @classmethod
    def tearDownClass(cls):
        folder = os.path.dirname(cls.map_file)
        if "minor_slam_node_test" in folder and os.path.isdir(folder):
            shutil.rmtree(folder, ignore_errors=True)

    @classmethod
    def _tf_cb(cls, msg):
        now = rospy.Time.now()
        for t in msg.transforms:
            if t.header.frame_id == "map" and t.child_frame_id == "odom":
                cls.map_to_odom_lead.append((t.header.stamp - now).to_sec())

    def tearDown(self):
        self.pause(False)   # whatever a test did, leave the node running

    def wait_for_map(self):
        msg = self.map.wait_count(0, predicate=lambda m: known_cells(m) > 0)
        self.assertIsNotNone(msg, "no non-empty map on /map within %.0f s" % WAIT)
        return msg

    def paused_snapshot(self):
        """Pauses the node and waits until its last map went out; returns that map."""
        self.wait_for_map()
        self.assertTrue(self.pause(True).success)
        time.sleep(SETTLE)
        n, grid = self.map.snapshot()
        time.sleep(1.5)   # longer than map_update_interval (1 s): nothing new while paused
        self.assertEqual(self.map.snapshot()[0], n, "a map was published while paused")
        return grid

    def test_0_one_pose_array_per_scan(self):
        # Every scan updates the filter here (no travel gate): each PoseArray is
        # stamped with a scan it was made from, no scan gives two, and the node
        # keeps up with a 5 Hz laser. Counted over messages, not timed.
        lock = threading.Lock()
        scans, clouds = [], []

        def keep(into):
            def cb(msg):
                with lock:
                    into.append(msg.header.stamp.to_sec())
            return cb
        subs = [rospy.Subscriber("scan", LaserScan, keep(scans), queue_size=100),
                rospy.Subscriber("particles", PoseArray, keep(clouds), queue_size=100)]
        deadline = time.time() + WAIT
        while time.time() < deadline:
            with lock:
                if len(clouds) >= 25:
                    break
            time.sleep(0.05)
        for sub in subs:
            sub.unregister()
        with lock:
            scans, clouds = list(scans), list(clouds)
        self.assertGreaterEqual(len(clouds), 25, "too few PoseArrays on /particles")
        self.assertTrue(scans, "no scan received")
        # The two subscriptions connect at different moments: only the PoseArrays
        # of scans this test saw too.
        clouds = [t for t in clouds if t >= scans[0]]
        self.assertGreaterEqual(len(clouds), 20)
        seen = set(round(t, 6) for t in scans)
        self.assertTrue(all(round(t, 6) in seen for t in clouds),
                        "a PoseArray is stamped with no scan's stamp")
        self.assertEqual(len(set(clouds)), len(clouds), "a scan gave two PoseArrays")
        # The scans of the window the PoseArrays cover: most of them gave one.
        covered = [t for t in scans if clouds[0] <= t <= clouds[-1]]
        self.assertGreaterEqual(len(clouds), 0.8 * len(covered),
                                "scans without a PoseArray: %d of %d" %
                                (len(covered) - len(clouds), len(covered)))

    def test_1_particles_and_pose(self):
        self.assertEqual(rospy.get_param(NODE + "/particles"), PARTICLES)
        cloud = self.particles.wait_count(0)
        self.assertIsNotNone(cloud, "no PoseArray on /particles")
        self.assertEqual(len(cloud.poses), PARTICLES)
        self.assertEqual(cloud.header.frame_id, "map")
        for p in cloud.poses:
            q = p.orientation
            self.assertAlmostEqual(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w, 1.0, places=3)
        pose = rospy.wait_for_message("pose", PoseWithCovarianceStamped, timeout=WAIT)
        self.assertEqual(pose.header.frame_id, "map")
        self.assertGreaterEqual(pose.pose.covariance[0], 0.0)   # var(x)

    def test_2_map_to_odom_is_future_dated(self):
        deadline = time.time() + WAIT
        while len(self.map_to_odom_lead) < 20 and time.time() < deadline:
            time.sleep(0.1)
        leads = list(self.map_to_odom_lead)
        self.assertGreaterEqual(len(leads), 20, "map->odom is not being broadcast on /tf")
        # transform_tolerance is 0.1 s: on average the stamp is ahead of our clock.
        rospy.loginfo("map->odom lead over %d broadcasts: mean %.3f s, min %.3f s",
                      len(leads), np.mean(leads), np.min(leads))
        self.assertGreater(float(np.mean(leads)), 0.0, "map->odom stamps lag: %s" % leads[-10:])
        # A lookup at "now" works without waiting for the next broadcast...
        ahead = []
        for _ in range(10):
            asked = rospy.Time.now()
            t = self.tf_buffer.lookup_transform("map", "odom", rospy.Time(0), rospy.Duration(5.0))
            ahead.append((t.header.stamp - asked).to_sec())
            self.tf_buffer.lookup_transform("map", "odom", rospy.Time.now(), rospy.Duration(5.0))
            time.sleep(0.05)
        # ...because the latest stamp is later than the time of the request.
        self.assertGreater(float(np.mean(ahead)), 0.0, "latest map->odom not ahead: %s" % ahead)

    def test_3_map_latched_consistent_saved(self):
        grid = self.paused_snapshot()
        info = grid.info
        data = np.asarray(grid.data, dtype=np.int16)
        self.assertEqual(grid.header.frame_id, "map")
        self.assertEqual(len(data), info.width * info.height)
        occupied = int(np.count_nonzero(data >= 65))
        free = int(np.count_nonzero((data >= 0) & (data <= 25)))
        rospy.loginfo("paused map: %dx%d, %d occupied, %d free", info.width, info.height,
                      occupied, free)
        self.assertGreater(occupied, 50, "too few occupied cells")
        self.assertGreater(free, 500, "too few free cells")

        # Latched: a subscriber that connects now, in another process, still gets it.
        late = subprocess.run(
            [sys.executable, "-c",
             "import rospy\n"
             "from nav_msgs.msg import OccupancyGrid\n"
             "rospy.init_node('late_map_subscriber', anonymous=True)\n"
             "m = rospy.wait_for_message('map', OccupancyGrid, timeout=10)\n"
             "print(m.info.width, m.info.height, m.header.stamp.to_nsec())\n"],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True, timeout=40)
        self.assertEqual(late.returncode, 0, "late subscriber got no map: " + late.stderr[-2000:])
        self.assertEqual(late.stdout.split()[-3:],
                         [str(info.width), str(info.height), str(grid.header.stamp.to_nsec())])

        meta = self.metadata.snapshot()[1]
        self.assertIsNotNone(meta, "no map_metadata")
        self.assertEqual((meta.width, meta.height), (info.width, info.height))
        self.assertAlmostEqual(meta.resolution, info.resolution, places=6)
        self.assertAlmostEqual(meta.origin.position.x, info.origin.position.x, places=6)
        self.assertAlmostEqual(meta.origin.position.y, info.origin.position.y, places=6)
        self.assertAlmostEqual(meta.resolution, 0.05, places=6)

        served = self.get_map().map
        self.assertEqual((served.info.width, served.info.height), (info.width, info.height))
        self.assertAlmostEqual(served.info.resolution, info.resolution, places=6)
        self.assertAlmostEqual(served.info.origin.position.x, info.origin.position.x, places=6)
        self.assertAlmostEqual(served.info.origin.position.y, info.origin.position.y, places=6)
        self.assertEqual(known_cells(served), known_cells(grid))

        for ext in (".pgm", ".yaml", ".png", ".minorgrid"):
            if os.path.exists(self.map_file + ext):
                os.remove(self.map_file + ext)
        res = self.save_map()
        self.assertTrue(res.success, res.message)
        for ext in (".pgm", ".yaml", ".png", ".minorgrid"):
            self.assertTrue(os.path.isfile(self.map_file + ext), "missing " + self.map_file + ext)
            self.assertGreater(os.path.getsize(self.map_file + ext), 0)
        loaded = load_map(self.map_file + ".yaml")
        self.assertAlmostEqual(loaded.resolution, info.resolution, places=5)
        # When the map frame was the base's pose, for a scorer: a stamp of this run.
        with open(self.map_file + ".yaml") as f:
            stamp = yaml.safe_load(f).get("first_scan_stamp")
        self.assertIsNotNone(stamp, "the saved YAML has no first_scan_stamp")
        self.assertGreater(float(stamp), 0.0)
        self.assertLessEqual(float(stamp), rospy.Time.now().to_sec())
        # /map carries slack around the cells reached (so that it grows rarely);
        # the file holds exactly those cells. Same cells at the same places.
        dx = int(round((loaded.origin[0] - info.origin.position.x) / info.resolution))
        dy = int(round((loaded.origin[1] - info.origin.position.y) / info.resolution))
        h, w = loaded.shape
        self.assertTrue(0 <= dx and 0 <= dy and dx + w <= info.width and dy + h <= info.height,
                        "the saved map (%dx%d at %d, %d) is not inside /map (%dx%d)"
                        % (w, h, dx, dy, info.width, info.height))
        grid2d = data.reshape(info.height, info.width)
        inside = grid2d[dy:dy + h, dx:dx + w]
        outside = grid2d.copy()
        outside[dy:dy + h, dx:dx + w] = -1
        self.assertFalse(np.any(outside >= 0), "/map knows cells the saved map left out")
        # map_saver's trinary thresholds (65 / 25), read back as map_server does.
        expected = np.where(inside >= 65, 100, np.where((inside >= 0) & (inside <= 25), 0, -1))
        self.assertTrue(np.array_equal(loaded.occupancy, expected),
                        "saved map differs from /map in %d cells"
                        % np.count_nonzero(loaded.occupancy != expected))
        # And it is tight: its border rows and columns hold cells the laser reached.
        self.assertTrue(np.any(loaded.occupancy[1, :] >= 0) and np.any(loaded.occupancy[-2, :] >= 0))
        self.assertTrue(np.any(loaded.occupancy[:, 1] >= 0) and np.any(loaded.occupancy[:, -2] >= 0))

    def test_4_pause_and_resume(self):
        self.particles.wait_count(0)
        self.assertTrue(self.pause(True).success)
        time.sleep(1.0)   # a scan being processed may still finish
        n_particles, n_scans = self.particles.snapshot()[0], self.scans.snapshot()[0]
        time.sleep(3.0)
        self.assertGreater(self.scans.snapshot()[0] - n_scans, 5, "scans stopped arriving")
        self.assertEqual(self.particles.snapshot()[0], n_particles,
                         "particles published while paused")
        self.assertTrue(self.pause(False).success)
        self.assertIsNotNone(self.particles.wait_count(n_particles, timeout=15.0),
                             "no particles after resuming")

    def test_5_reset(self):
        self.wait_for_map()
        # Map on for a while (the earlier tests paused): ~20 scans, 5 m of travel.
        self.particles.wait_count(self.particles.snapshot()[0] + 20, timeout=20.0)
        before = known_cells(self.get_map().map)
        self.assertGreater(before, 1000)
        self.assertTrue(self.pause(True).success)
        time.sleep(1.0)
        res = self.reset()
        self.assertTrue(res.success, res.message)
        reset_at = rospy.Time.now()
        emptied = known_cells(self.get_map().map)
        self.assertLess(emptied, 0.1 * before, "map not emptied by ~reset")

        n_maps, n_particles = self.map.snapshot()[0], self.particles.snapshot()[0]
        self.assertTrue(self.pause(False).success)
        # ~reset publishes the emptied map at once; wait for the first one with a scan in it.
        first = self.map.wait_count(
            n_maps, timeout=15.0,
            predicate=lambda m: m.header.stamp > reset_at and known_cells(m) > 0)
        self.assertIsNotNone(first, "no map with a scan in it published after ~reset")
        after = known_cells(first)
        rospy.loginfo("known cells: %d before ~reset, %d right after, %d in the next map",
                      before, emptied, after)
        self.assertGreater(after, 0)
        self.assertLess(after, before, "first map after ~reset (%d known cells) not smaller "
                        "than before (%d)" % (after, before))
        # And it keeps mapping.
        self.assertIsNotNone(self.particles.wait_count(n_particles + 5, timeout=15.0))
        later = self.map.wait_count(self.map.snapshot()[0], timeout=15.0)
        self.assertIsNotNone(later, "mapping stopped after ~reset")
        self.assertGreaterEqual(known_cells(later), after)


    def test_6_loop_closure_reports(self):
        """The graph goes out for rviz, and /diagnostics says what loop closure did."""
        graph = self.graph.wait_count(0, predicate=lambda m: any(
            k.ns == "nodes" and len(k.points) > 0 for k in m.markers))
        self.assertIsNotNone(graph, "no loop_graph markers with nodes")
        self.assertEqual(sorted(m.ns for m in graph.markers),
                         ["closures", "closures_disabled", "edges", "nodes"])
        for m in graph.markers:
            self.assertEqual(m.header.frame_id, "map")

        def loop_status(msg):
            return [s for s in msg.status if s.name.endswith("PF-TinySLAM loop closure")]

        msg = self.diagnostics.wait_count(0, predicate=lambda m: bool(loop_status(m)))
        self.assertIsNotNone(msg, "no loop-closure status on /diagnostics")
        values = {kv.key: kv.value for kv in loop_status(msg)[0].values}
        for key in ("searches", "closures accepted", "closures rejected",
                    "largest residual after optimisation (sigma)",
                    "results later than loop_apply_delay"):
            self.assertIn(key, values)
            float(values[key])  # a number

    def test_7_save_map_closes_loops_over_the_whole_run(self):
        """~save_map writes what slam_offline would: one more search first."""
        def searches_after(t):
            def fresh(m):
                return m.header.stamp > t and any(
                    s.name.endswith("PF-TinySLAM loop closure") for s in m.status)
            msg = self.diagnostics.wait_count(self.diagnostics.snapshot()[0], predicate=fresh)
            self.assertIsNotNone(msg, "no loop-closure status on /diagnostics")
            status = [s for s in msg.status if s.name.endswith("PF-TinySLAM loop closure")][0]
            return int(float({kv.key: kv.value for kv in status.values}["searches"]))

        self.assertTrue(self.pause(True).success)  # no search of the node's own meanwhile
        time.sleep(SETTLE)  # the scans already queued are processed, and may start one
        self.assertTrue(self.save_map().success)   # applies any search in flight, and its own
        before = searches_after(rospy.Time.now())
        self.assertTrue(self.save_map().success)
        self.assertEqual(searches_after(rospy.Time.now()), before + 1)


if __name__ == "__main__":
    rostest.rosrun("minor", "slam_node_check", SlamNodeCheck, sys.argv)
