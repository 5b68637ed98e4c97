"""What the hardening rostests watch in a running slam_node (imported by the checkers).

NodeProbe follows one node: its /diagnostics values, its WARN+ lines on /rosout,
its particle messages, its map through dynamic_map (with a time limit, so that a
node busy rendering a huge map fails the test instead of hanging it), its
resident memory (/proc/<pid>/status, the pid from the node's XML-RPC getPid, as
rosnode does) and whether it answers a ping. Monitor samples the map's size,
known cells and the memory once a period in the background, for assertions over
the whole run.

Wall time throughout (time.time), so that it works with use_sim_time and no /clock.
"""

import threading
import time
import xmlrpc.client

import numpy as np
import rosgraph
import rosnode
import rospy
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseArray
from nav_msgs.srv import GetMap
from rosgraph_msgs.msg import Log

# The diagnostics keys that together account for every scan the node received.
PROCESSED = "scans processed (filter updates)"
GATED = "scans gated (travel)"
RECEIVED = "scans received"
LOST_UPSTREAM = "lost before the node (seq gaps)"
DROPS = (
    "dropped waiting for tf",
    "dropped, processing queue full",
    "dropped while paused",
    "rejected (malformed)",
    "no transform at the stamp",
    "stale (older than the last)",
    "odometry jumps",
)
TIME_JUMPS = "time jumps (map reset)"


def wait_for(pred, timeout, step=0.05):
    """Polls pred() until it is true or `timeout` s (wall) pass; returns its last value."""
    deadline = time.time() + timeout
    value = pred()
    while not value and time.time() < deadline:
        time.sleep(step)
        value = pred()
    return value


def known_cells(grid):
    """Cells of an OccupancyGrid that are free or occupied (not -1)."""
    return int(np.count_nonzero(np.asarray(grid.data, dtype=np.int16) >= 0))


class NodeProbe:
    def __init__(self, node="/minor"):
        self.node = node
        ns = node.rsplit("/", 1)[0] + "/"          # "/" or "/q10/"
        self.status_name = node.lstrip("/") + ": PF-TinySLAM"
        self.lock = threading.Lock()
        self.diag = None           # {key: value string} of the last status
        self.diag_level = None
        self.diag_message = None
        self.diag_count = 0
        self.warnings = []         # (level, msg) of WARN and above from the node
        self.particles = 0
        self._subs = [
            rospy.Subscriber("/diagnostics", DiagnosticArray, self._diag_cb, queue_size=20),
            rospy.Subscriber("/rosout", Log, self._log_cb, queue_size=200),
            rospy.Subscriber(ns + "particles", PoseArray, self._particles_cb, queue_size=10),
        ]
        self.get_map = rospy.ServiceProxy(ns + "dynamic_map", GetMap)
        self._pid = None

    # --- callbacks ---

    def _diag_cb(self, msg):
        for status in msg.status:
            if status.name == self.status_name:
                with self.lock:
                    self.diag = {kv.key: kv.value for kv in status.values}
                    self.diag_level = status.level
                    self.diag_message = status.message
                    self.diag_count += 1

    def _log_cb(self, msg):
        if msg.name == self.node and msg.level >= Log.WARN:
            with self.lock:
                self.warnings.append((msg.level, msg.msg))

    def _particles_cb(self, _msg):
        with self.lock:
            self.particles += 1

    # --- diagnostics ---

    def value(self, key):
        with self.lock:
            if self.diag is None or key not in self.diag:
                return None
            return self.diag[key]

    def count(self, key):
        v = self.value(key)
        return None if v is None else int(v)

    def counts(self):
        """Every counter of the last diagnostics, as ints (None before the first)."""
        with self.lock:
            if self.diag is None:
                return None
            keys = (RECEIVED, PROCESSED, GATED, LOST_UPSTREAM, TIME_JUMPS) + DROPS
            return {k: int(self.diag[k]) for k in keys}

    @staticmethod
    def accounted(c):
        """Processed + gated + every drop and reject counter: what received should equal."""
        return c[PROCESSED] + c[GATED] + sum(c[k] for k in DROPS)

    def next_diagnostics(self, timeout=5.0):
        """Waits for a diagnostics message newer than the current one; its counts."""
        with self.lock:
            n = self.diag_count
        wait_for(lambda: self.diag_count > n, timeout)
        return self.counts()

    def settled_counts(self, timeout=20.0):
        """Counts once two diagnostics in a row agree (the feed has stopped and the
        queues have drained), or the last ones after `timeout` s."""
        deadline = time.time() + timeout
        last = self.next_diagnostics()
        while time.time() < deadline:
            now = self.next_diagnostics()
            if now is not None and now == last:
                return now
            last = now
        return last

    def warned(self, text):
        with self.lock:
            return [m for _, m in self.warnings if text in m]

    # --- the process ---

    def pid(self):
        if self._pid is None:
            uri = rosnode.get_api_uri(rosgraph.Master("/node_probe"), self.node)
            code, _, pid = xmlrpc.client.ServerProxy(uri).getPid("/node_probe")
            if code == 1:
                self._pid = int(pid)
        return self._pid

    def rss_mb(self):
        """The node's resident memory (MB), None once it has gone."""
        try:
            with open("/proc/%d/status" % self.pid()) as f:
                for line in f:
                    if line.startswith("VmRSS:"):
                        return int(line.split()[1]) / 1024.0
        except (OSError, TypeError):
            return None
        return None

    def alive(self):
        return rosnode.rosnode_ping(self.node, max_count=1, verbose=False)

    # --- the map ---

    def map_sample(self, timeout=5.0):
        """(known cells, width * height, seconds taken) from dynamic_map, or None when
        it does not answer within `timeout` s (the call is left to finish alone)."""
        out = {}

        def call():
            t0 = time.time()
            try:
                grid = self.get_map().map
                out["v"] = (known_cells(grid), grid.info.width * grid.info.height,
                            time.time() - t0)
            except (rospy.ServiceException, rospy.ROSException, OSError) as e:
                out["e"] = e

        th = threading.Thread(target=call, daemon=True)
        th.start()
        th.join(timeout)
        return out.get("v")


class Monitor:
    """Samples the node's map and memory every `period` s (wall) in the background."""

    def __init__(self, probe, period=1.0, map_timeout=5.0, ping=False):
        self.probe = probe
        self.period = period
        self.map_timeout = map_timeout
        self.ping = ping
        # (t, known, cells, seconds, rss_mb, alive); known etc. None: no answer,
        # alive None: not pinged
        self.samples = []
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def start(self):
        self._thread.start()
        return self

    def stop(self):
        self._stop.set()
        self._thread.join(timeout=self.map_timeout + self.period + 1.0)
        return self

    def _run(self):
        while not self._stop.is_set():
            m = self.probe.map_sample(self.map_timeout)
            known, cells, took = m if m else (None, None, None)
            alive = self.probe.alive() if self.ping else None
            self.samples.append((time.time(), known, cells, took, self.probe.rss_mb(), alive))
            self._stop.wait(self.period)

    # --- what the tests assert ---

    def unanswered(self):
        return [s for s in self.samples if s[1] is None]

    def not_alive(self):
        return [s for s in self.samples if s[5] is False]

    def max_cells(self):
        return max((s[2] for s in self.samples if s[2] is not None), default=0)

    def max_rss(self):
        return max((s[4] for s in self.samples if s[4] is not None), default=0.0)

    def drops(self, tolerance):
        """Samples whose known-cell count fell below the most seen before by more than
        `tolerance` (a share): a reset or a lost map. The best particle changing may
        move a few cells; a reset loses all but one scan's worth."""
        out, best = [], 0
        for s in self.samples:
            if s[1] is None:
                continue
            if s[1] < best * (1.0 - tolerance):
                out.append((s[0], best, s[1]))
            best = max(best, s[1])
        return out

    def summary(self):
        known = [s[1] for s in self.samples if s[1] is not None]
        return ("%d samples, known cells %s, max map %d cells, max RSS %.0f MB"
                % (len(self.samples), known, self.max_cells(), self.max_rss()))
