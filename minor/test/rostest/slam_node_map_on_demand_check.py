#!/usr/bin/env python3
"""rostest for drawing the map on demand (see slam_node_map_on_demand.test).

Once the node drew and sent the whole map every map_update_interval of wall time,
whether or not it had changed or anyone listened: on a bag played at -r 2 most
of the node's CPU beyond the filter's. Now a map is drawn only when it changed
and someone subscribes; the first subscriber gets one at once.
"""

import os
import sys
import threading
import time
import unittest

import rospy
import rostest
from nav_msgs.msg import MapMetaData, OccupancyGrid

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
import make_test_bag  # noqa: E402 (the shared test helpers in ../support)
from node_probe import PROCESSED, NodeProbe, known_cells, wait_for  # noqa: E402

NODE = "/minor"
WAIT = 30.0
DRAWN = "maps drawn and sent"
AT_ONCE = 5.0  # s: well within map_update_interval (30 s)


class Receiver:
    def __init__(self, topic, kind):
        self.lock = threading.Lock()
        self.msgs = []
        self.sub = rospy.Subscriber(topic, kind, self._cb, queue_size=5)

    def _cb(self, msg):
        with self.lock:
            self.msgs.append((time.time(), msg))

    def first(self):
        with self.lock:
            return self.msgs[0] if self.msgs else None


class MapOnDemandCheck(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("slam_node_map_on_demand_check")
        cls.probe = probe = NodeProbe(NODE)
        rospy.wait_for_service("dynamic_map", timeout=WAIT)
        cls.feed = make_test_bag.LivePublisher(seed=4)
        cls.feed.wait_for_subscribers()
        cls.feed.start()
        cls.mapped = wait_for(lambda: (probe.count(PROCESSED) or 0) >= 15, WAIT)
        probe.next_diagnostics()
        probe.next_diagnostics()
        cls.drawn_unwatched = int(probe.value(DRAWN) or -1)  # -1: not reported
        cls.subscribed = time.time()
        cls.maps = Receiver("map", OccupancyGrid)
        cls.meta = Receiver("map_metadata", MapMetaData)
        wait_for(lambda: cls.maps.first() is not None and cls.meta.first() is not None, AT_ONCE)
        cls.late_subscribed = time.time()
        cls.late = Receiver("map", OccupancyGrid)
        wait_for(lambda: cls.late.first() is not None, AT_ONCE)
        cls.feed.stop()
        print("drawn while unwatched %d; map %s; late %s" % (
            cls.drawn_unwatched, cls.maps.first() is not None, cls.late.first() is not None))

    def test_1_no_map_drawn_while_nobody_listens(self):
        self.assertTrue(self.mapped, "the node processed too few scans")
        self.assertEqual(self.drawn_unwatched, 0)

    def test_2_first_subscriber_gets_a_map_at_once(self):
        first = self.maps.first()
        self.assertIsNotNone(first, "no map within %.0f s of subscribing" % AT_ONCE)
        self.assertLess(first[0] - self.subscribed, AT_ONCE)
        self.assertGreater(known_cells(first[1]), 100)
        self.assertIsNotNone(self.meta.first(), "no map_metadata")
        self.assertEqual(self.meta.first()[1].width, first[1].info.width)

    def test_3_late_subscriber_gets_the_latched_map(self):
        late = self.late.first()
        self.assertIsNotNone(late, "a late subscriber got no map")
        self.assertGreater(known_cells(late[1]), 100)


if __name__ == "__main__":
    rostest.rosrun("minor", "slam_node_map_on_demand_check", MapOnDemandCheck, sys.argv)
