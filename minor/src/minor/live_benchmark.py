"""Plays a bag into the live node and scores it against slam_offline on the same bag.

Everything runs under a private ROS master on a free port (its own ROS_MASTER_URI
and ROS_HOME), so a run never meets another one on the machine: slam_node on
simulated time with the given parameters and seed, `rosbag play --clock -r RATE`
of the bag's /scan, /tf and /tf_static (what slam_offline reads), then, once the
node has accounted for every scan it received, ~save_trajectory and ~save_map.
The trajectory is scored with the relation metric exactly as benchmark_radish
scores slam_offline's (minor.radish_benchmark.run_log, which also runs
slam_offline here), and the two trajectories are compared scan by scan.

Needs the ROS Python modules (run under /usr/bin/python3) and the built binaries.
"""

import atexit
import contextlib
import os
import resource
import shutil
import signal
import socket
import subprocess
import tempfile
import threading
import time

import numpy as np
import yaml

from minor import radish_benchmark as rb
from minor.relations import load_relations, relations_error
from minor.trajectory import load_csv, wrap_angle

NODE_NAME = "minor"
BAG_TOPICS = ("/scan", "/tf", "/tf_static")
# /diagnostics keys of the drops by cause (slam_node's diagnose()).
DROP_KEYS = (
    ("seq gaps", "lost before the node (seq gaps)"),
    ("tf wait", "dropped waiting for tf"),
    ("queue full", "dropped, processing queue full"),
    ("paused", "dropped while paused"),
    ("bad stamp", "dropped, stamp out of range"),
    ("malformed", "rejected (malformed)"),
    ("no tf at stamp", "no transform at the stamp"),
    ("stale", "stale (older than the last)"),
    ("odom jumps", "odometry jumps"),
    ("time jumps", "time jumps (map reset)"),
)
LATENCY_KEYS = (("p50", "stamp to tf latency p50 (s)"), ("p90", "stamp to tf latency p90 (s)"),
                ("p99", "stamp to tf latency p99 (s)"), ("max", "stamp to tf latency max (s)"))
MAP_KEYS = (("p50", "map update time p50 (s)"), ("max", "map update time max (s)"))
MAP_LAST_KEY = "map update time last (s)"
# Stages of a play in which the map-update time is taken: about 10 %, 50 % and 100 %.
MAP_STAGES = ((0.05, 0.15), (0.45, 0.55), (0.90, 1.0))


class BenchmarkError(RuntimeError):
    """A run that could not be completed; the message says why."""


def free_port():
    with contextlib.closing(socket.socket(socket.AF_INET, socket.SOCK_STREAM)) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def cpu_seconds(pid):
    """utime + stime of a live process, from /proc/<pid>/stat."""
    with open("/proc/%d/stat" % pid) as f:
        fields = f.read().rsplit(")", 1)[1].split()
    # After the command: state is field 3, utime 14 and stime 15 (1-based).
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def rss_mb(pid):
    """Resident memory of a process in MB (/proc/<pid>/status), or None once it has gone."""
    try:
        with open("/proc/%d/status" % pid) as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        return None
    return None


class ResourceSampler:
    """Samples a process's resident memory and the node's processing time every
    `period` s of wall time on a thread of its own, so that a long run shows its
    curve (does memory keep growing once the place is mapped?)."""

    def __init__(self, pid, diagnostics, period=5.0):
        self.pid, self.diag, self.period = pid, diagnostics, period
        self.samples = []  # (wall time, RSS MB, processing time p50 s or nan)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self):
        while not self._stop.is_set():
            mb = rss_mb(self.pid)
            if mb is not None:
                d, _ = self.diag.get()
                p50 = (d or {}).get("processing time p50 (s)", float("nan"))
                self.samples.append((time.time(), mb, p50 if isinstance(p50, float)
                                     else float("nan")))
            self._stop.wait(self.period)

    def stop(self):
        self._stop.set()
        self._thread.join()
        return list(self.samples)


def resource_curve(samples, start, wall, rate, stages=10):
    """The sampled curve at every 1/stages of a play that began at wall time `start`
    and lasted `wall` s: rows of (share, hours of data, RSS MB, processing p50 s), the
    last sample at or before each point; and the memory growth over the play's last half
    in MB per hour of data (a least-squares slope), or nan without enough samples."""
    rows = []
    for i in range(1, stages + 1):
        t = start + wall * i / stages
        before = [x for x in samples if x[0] <= t]
        if before:
            w, mb, p50 = before[-1]
            rows.append((i / stages, (w - start) * rate / 3600.0, mb, p50))
    half = [((w - start) * rate / 3600.0, mb) for w, mb, _ in samples
            if start + wall / 2 <= w <= start + wall]
    slope = float("nan")
    if len(half) >= 3 and half[-1][0] > half[0][0]:
        h = np.array([x for x, _ in half])
        m = np.array([y for _, y in half])
        slope = float(np.polyfit(h, m, 1)[0])
    return rows, slope


def children_cpu():
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def bag_base_frame(bag_path, scan_topic="/scan"):
    """The parent of the scan's frame in the bag's tf (what slam_offline falls
    back to when base_frame is not in tf), or None."""
    import rosbag
    laser = None
    parents = {}
    with rosbag.Bag(bag_path) as bag:
        for topic, msg, _ in bag.read_messages(topics=[scan_topic, "/tf", "/tf_static"]):
            if topic == scan_topic:
                laser = laser or msg.header.frame_id
            else:
                for t in msg.transforms:
                    parents[t.child_frame_id.lstrip("/")] = t.header.frame_id.lstrip("/")
            if laser and laser.lstrip("/") in parents:
                return parents[laser.lstrip("/")]
    return None


def load_params(path):
    """The flat name: value map of a parameter file (as the node and slam_offline take it)."""
    with open(path) as f:
        data = yaml.safe_load(f) or {}
    if not isinstance(data, dict):
        raise BenchmarkError("%s is not a map of name: value" % path)
    return data


def compare_trajectories(live, offline, tol_xy=1e-4, tol_theta=1e-4):
    """How two trajectories (minor.trajectory.Trajectory) differ, scan by scan.

    Returns a dict: scans in each, stamps missing from each, and the first common
    stamp where the poses differ by more than the tolerance (with both poses), or
    None when every common pose agrees; also the largest difference.
    """
    lt = np.round(live.t, 6)
    ot = np.round(offline.t, 6)
    common, li, oi = np.intersect1d(lt, ot, return_indices=True)
    res = {"live_scans": int(len(lt)), "offline_scans": int(len(ot)),
           "only_offline": [float(t) for t in np.setdiff1d(ot, lt)],
           "only_live": [float(t) for t in np.setdiff1d(lt, ot)],
           "first_difference": None, "max_xy": 0.0, "max_theta": 0.0}
    if not len(common):
        return res
    lp, op = live.poses[li], offline.poses[oi]
    dxy = np.hypot(lp[:, 0] - op[:, 0], lp[:, 1] - op[:, 1])
    dth = np.abs(wrap_angle(lp[:, 2] - op[:, 2]))
    res["max_xy"], res["max_theta"] = float(dxy.max()), float(dth.max())
    bad = np.nonzero((dxy > tol_xy) | (dth > tol_theta))[0]
    if len(bad):
        k = int(bad[0])
        res["first_difference"] = {"index": int(oi[k]), "t": float(common[k]),
                                   "live": [float(v) for v in lp[k]],
                                   "offline": [float(v) for v in op[k]],
                                   "xy": float(dxy[k]), "theta": float(dth[k])}
    return res


class Master:
    """A private rosmaster on a free port; the environment that reaches it."""

    def __init__(self, work_dir):
        self.port = free_port()
        self.uri = "http://127.0.0.1:%d" % self.port
        self.env = dict(os.environ)
        self.env.update(ROS_MASTER_URI=self.uri, ROS_HOME=os.path.join(work_dir, "ros_home"),
                        ROS_IP="127.0.0.1")
        self.env.pop("ROS_HOSTNAME", None)
        os.makedirs(self.env["ROS_HOME"], exist_ok=True)
        self.log = open(os.path.join(work_dir, "rosmaster.log"), "w")
        self.proc = subprocess.Popen(["rosmaster", "--core", "-p", str(self.port)],
                                     env=self.env, stdout=self.log, stderr=subprocess.STDOUT)
        import rosgraph
        self.master = rosgraph.Master("/benchmark_live", master_uri=self.uri)
        deadline = time.time() + 30.0
        while True:
            try:
                self.master.getPid()
                break
            except Exception:
                if self.proc.poll() is not None or time.time() > deadline:
                    raise BenchmarkError("rosmaster did not start on port %d (see %s)"
                                         % (self.port, self.log.name))
                time.sleep(0.1)

    def close(self):
        stop(self.proc, timeout=10.0)
        self.log.close()


def stop(proc, timeout=15.0):
    """SIGINT, then SIGTERM, then SIGKILL: each waited for `timeout` s."""
    if proc is None or proc.poll() is not None:
        return
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
        try:
            proc.send_signal(sig)
            proc.wait(timeout=timeout)
            return
        except subprocess.TimeoutExpired:
            continue
        except ProcessLookupError:
            return


class Diagnostics:
    """The slam node's /diagnostics status, latest message and maxima over the run."""

    def __init__(self):
        import rospy
        from diagnostic_msgs.msg import DiagnosticArray
        self.lock = threading.Lock()
        self.latest = None
        self.maxima = {}
        self.timeline = []  # (wall time, last map-update time in s)
        self.sub = rospy.Subscriber("/diagnostics", DiagnosticArray, self._on, queue_size=10)

    def _on(self, msg):
        # The node's statuses ("PF-TinySLAM", "PF-TinySLAM loop closure"), merged:
        # their keys differ.
        values = {}
        for status in msg.status:
            if "PF-TinySLAM" not in status.name:
                continue
            for kv in status.values:
                try:
                    values[kv.key] = float(kv.value)
                except ValueError:
                    values[kv.key] = kv.value
        if "scans received" in values:
            with self.lock:
                self.latest = values
                last = values.get(MAP_LAST_KEY)
                if isinstance(last, float):
                    self.timeline.append((time.time(), last))
                for k, v in values.items():
                    if isinstance(v, float):
                        self.maxima[k] = max(v, self.maxima.get(k, v))

    def reset(self):
        with self.lock:
            self.latest, self.maxima, self.timeline = None, {}, []

    def map_update_profile(self, start, wall, stages=MAP_STAGES):
        """The median of the last map-update times reported in each stage of a play
        that began at wall time `start` and lasted `wall` s, stages as (from, to)
        shares of the play: is the render as fast at the end as at the start?"""
        with self.lock:
            timeline = list(self.timeline)
        out = []
        for lo, hi in stages:
            v = [x for t, x in timeline if start + lo * wall <= t <= start + hi * wall]
            out.append(float(np.median(v)) if v else float("nan"))
        return out

    def get(self):
        with self.lock:
            return (dict(self.latest) if self.latest else None), dict(self.maxima)


def accounted(d):
    """True when every scan the node received is processed, gated, counted lost or
    still waiting in its tf filter. (A scan that arrived just before its tf waits
    there for the next tf, which after a bag's last scan never comes.)"""
    if not d:
        return False
    received = d.get("scans received", 0.0)
    done = (d.get("scans processed (filter updates)", 0.0) + d.get("scans gated (travel)", 0.0)
            + d.get("scans not processed", 0.0) + d.get("dropped while paused", 0.0)
            + d.get("waiting for tf now", 0.0))
    return received > 0 and done >= received


class LiveRun:
    """One play of a bag into a fresh slam_node under `master`."""

    def __init__(self, master, node_bin, bag, params, out_dir, rate, seed, base_frame,
                 loop_closure, diagnostics, scan_topic="/scan", timeout_factor=3.0):
        self.master, self.node_bin, self.bag = master, node_bin, bag
        self.params, self.out_dir, self.rate = params, out_dir, rate
        self.seed, self.base_frame, self.loop_closure = seed, base_frame, loop_closure
        self.diag, self.scan_topic, self.timeout_factor = diagnostics, scan_topic, timeout_factor
        self.finish_timeout = 120.0

    def _set_params(self):
        m = self.master.master
        with contextlib.suppress(Exception):
            m.deleteParam("/" + NODE_NAME)
        values = load_params(self.params)
        values.update(seed=int(self.seed), map_file=os.path.join(self.out_dir, "map"),
                      save_map_on_exit=False)
        if self.base_frame:
            values["base_frame"] = self.base_frame
        if self.loop_closure is not None:
            values["loop_closure"] = bool(self.loop_closure)
        for k, v in values.items():
            m.setParam("/%s/%s" % (NODE_NAME, k), v)
        m.setParam("/use_sim_time", True)

    def _wait_for_node(self, proc, timeout=30.0):
        service = "/%s/save_trajectory" % NODE_NAME
        deadline = time.time() + timeout
        while time.time() < deadline:
            if proc.poll() is not None:
                raise BenchmarkError("slam_node exited with status %d (see %s)"
                                     % (proc.returncode, self.node_log.name))
            try:
                _, subs, srvs = self.master.master.getSystemState()
                subscribed = any(t == self.scan_topic and any(n.lstrip("/") == NODE_NAME
                                                              for n in nodes)
                                 for t, nodes in subs)
                if subscribed and any(s == service for s, _ in srvs):
                    return
            except Exception:
                pass
            time.sleep(0.2)
        raise BenchmarkError("slam_node did not come up within %.0f s" % timeout)

    def _call(self, service):
        import rospy
        from std_srvs.srv import Trigger
        rospy.wait_for_service(service, timeout=30.0)
        res = rospy.ServiceProxy(service, Trigger)()
        if not res.success:
            raise BenchmarkError("%s failed: %s" % (service, res.message))
        return res.message

    def run(self, duration):
        os.makedirs(self.out_dir, exist_ok=True)
        self._set_params()
        self.diag.reset()
        self.node_log = open(os.path.join(self.out_dir, "slam_node.log"), "w")
        play_log = open(os.path.join(self.out_dir, "rosbag_play.log"), "w")
        node = play = None
        try:
            node = subprocess.Popen([self.node_bin, "__name:=" + NODE_NAME], env=self.master.env,
                                    stdout=self.node_log, stderr=subprocess.STDOUT)
            self._wait_for_node(node)
            sampler = ResourceSampler(node.pid, self.diag)
            start = time.time()
            play = subprocess.Popen(
                ["rosbag", "play", "--clock", "-q", "-d", "1", "-r", str(self.rate), self.bag,
                 "--topics"] + list(BAG_TOPICS),
                env=self.master.env, stdout=play_log, stderr=subprocess.STDOUT)
            limit = 60.0 + self.timeout_factor * duration / self.rate
            try:
                play.wait(timeout=limit)
            except subprocess.TimeoutExpired:
                raise BenchmarkError("rosbag play did not end within %.0f s" % limit)
            if play.returncode != 0:
                raise BenchmarkError("rosbag play failed (status %d, see %s)"
                                     % (play.returncode, play_log.name))
            play_wall = time.time() - start
            # The node has finished once every scan it received is accounted for,
            # and its counts have stood still for a few seconds.
            deadline, last, still = time.time() + self.finish_timeout, None, 0.0
            while time.time() < deadline:
                if node.poll() is not None:
                    raise BenchmarkError("slam_node died (status %d, see %s)"
                                         % (node.returncode, self.node_log.name))
                d, _ = self.diag.get()
                key = d and (d.get("scans received"), d.get("scans processed (filter updates)"),
                             d.get("scans gated (travel)"), d.get("scans not processed"))
                still = still + 0.5 if (key == last and accounted(d)) else 0.0
                last = key
                if still >= 3.0:
                    break
                time.sleep(0.5)
            else:
                raise BenchmarkError("slam_node did not finish its queue within 120 s "
                                     "after the bag (last diagnostics: %s)" % (self.diag.get()[0],))
            traj_message = self._call("/%s/save_trajectory" % NODE_NAME)
            map_message = self._call("/%s/save_map" % NODE_NAME)
            cpu = cpu_seconds(node.pid)
            latest, maxima = self.diag.get()
            profile = self.diag.map_update_profile(start, play_wall)
            curve = resource_curve(sampler.stop(), start, play_wall, self.rate)
        finally:
            stop(play)
            stop(node)
            self.node_log.close()
            play_log.close()
        return {"cpu": cpu, "diagnostics": latest, "maxima": maxima, "play_wall": play_wall,
                "map_update_profile": profile, "resource_curve": curve,
                "trajectory": os.path.join(self.out_dir, "map_trajectory.csv"),
                "messages": [traj_message, map_message]}


def bag_duration(bag_path, scan_topic="/scan"):
    """(seconds of data, scans) of a bag."""
    import rosbag
    with rosbag.Bag(bag_path) as bag:
        return bag.get_end_time() - bag.get_start_time(), bag.get_message_count(scan_topic)


def repeat_bag(src, dst, times, topics=BAG_TOPICS, gap=1.0):
    """`src` played `times` times in a row into `dst`: each copy's stamps (record
    time, headers, every tf) shifted to start `gap` s after the last one ended, so
    that time never goes back; /tf_static once. A long run out of a short log (the
    robot's odometry jumps back at each seam, which the node absorbs)."""
    import rosbag
    import rospy
    with rosbag.Bag(src) as bag:
        period = bag.get_end_time() - bag.get_start_time() + gap
        with rosbag.Bag(dst, "w") as out:
            for k in range(times):
                shift = rospy.Duration.from_sec(k * period)
                for topic, msg, t in bag.read_messages(topics=list(topics)):
                    if topic == "/tf_static":
                        if k == 0:
                            out.write(topic, msg, t)
                        continue
                    if hasattr(msg, "transforms"):
                        for tr in msg.transforms:
                            tr.header.stamp += shift
                    elif hasattr(msg, "header"):
                        msg.header.stamp += shift
                    out.write(topic, msg, t + shift)
    return dst


def run_offline(offline_bin, bag, relations, out_dir, params, overrides):
    """slam_offline on the bag, scored as benchmark_radish scores it, with its CPU time."""
    before = children_cpu()
    r = rb.run_log(offline_bin, bag, relations, out_dir, params, overrides)
    r["cpu"] = children_cpu() - before
    r["trajectory"] = os.path.join(out_dir, "trajectory.csv")
    return r


def score(trajectory_csv, relations):
    return relations_error(load_csv(trajectory_csv), load_relations(relations))


def format_report(name, rate, live, live_scores, offline, comparison):
    d = live["diagnostics"] or {}
    m = live["maxima"]
    lines = ["%s at -r %g" % (name, rate)]
    lines.append("  live error       %.4f ± %.4f m, %.2f ± %.2f deg (%d relations)"
                 % (live_scores.get("trans_mean_m", float("nan")),
                    live_scores.get("trans_std_m", float("nan")),
                    live_scores.get("rot_mean_deg", float("nan")),
                    live_scores.get("rot_std_deg", float("nan")), live_scores["n_used"]))
    lines.append("  offline error    %.4f ± %.4f m, %.2f ± %.2f deg (%d relations)"
                 % (offline["trans_mean"], offline["trans_std"], offline["rot_mean"],
                    offline["rot_std"], offline["used"]))
    lines.append("  difference       %+.4f m (live - offline)"
                 % (live_scores.get("trans_mean_m", float("nan")) - offline["trans_mean"]))
    drops = [(label, int(d.get(key, 0))) for label, key in DROP_KEYS]
    total = sum(v for label, v in drops if label != "time jumps")
    lines.append("  scans            %d received of %d in the bag, %d filter updates, %d gated, "
                 "%d not processed"
                 % (d.get("scans received", 0), live.get("bag_scans", -1),
                    d.get("scans processed (filter updates)", 0),
                    d.get("scans gated (travel)", 0), d.get("scans not processed", 0)))
    lines.append("  drops by cause   %s" % (", ".join("%s %d" % kv for kv in drops)
                                             + " (total %d)" % total))
    lines.append("  at the end       %d scans still waiting for tf in the node's filter"
                 % d.get("waiting for tf now", 0))
    lines.append("  stamp-to-tf latency (s of bag time, last 2000 scans)  "
                 + ", ".join("%s %.4f" % (label, d.get(key, float("nan")))
                             for label, key in LATENCY_KEYS)
                 + "; max over the run %.4f" % m.get(LATENCY_KEYS[-1][1], float("nan")))
    lines.append("  map update time (s, last 200)  p50 %.4f, max %.4f; max over the run %.4f"
                 % (d.get(MAP_KEYS[0][1], float("nan")), d.get(MAP_KEYS[1][1], float("nan")),
                    m.get(MAP_KEYS[1][1], float("nan"))))
    prof = live.get("map_update_profile")
    if prof:
        lines.append("  map update time over the play (s, median of the last update's time)  "
                     "at 10 %% %.4f, at 50 %% %.4f, at 100 %% %.4f (100 %% / 10 %%: %.2f)"
                     % (tuple(prof) + (prof[2] / prof[0] if prof[0] > 0 else float("nan"),)))
    curve = live.get("resource_curve")
    if curve and curve[0]:
        rows, slope = curve
        lines.append("  memory and processing over the play (h of data: RSS MB, processing "
                     "p50 ms)  " + ", ".join("%.2f h: %.0f MB, %.2f ms" % (h, mb, p50 * 1e3)
                                            for _, h, mb, p50 in rows))
        lines.append("  memory growth over the last half  %+.1f MB per hour of data" % slope)
    ratio = live["cpu"] / offline["cpu"] if offline["cpu"] > 0 else float("nan")
    lines.append("  CPU              live node %.1f s, slam_offline %.1f s, ratio %.2f"
                 % (live["cpu"], offline["cpu"], ratio))
    c = comparison
    first = c["first_difference"]
    same = "identical" if first is None else "differ"
    lines.append("  trajectories     %s: live %d scans, offline %d; %d only offline, %d only live;"
                 " largest difference %.4f m, %.4f rad"
                 % (same, c["live_scans"], c["offline_scans"], len(c["only_offline"]),
                    len(c["only_live"]), c["max_xy"], c["max_theta"]))
    if c["only_offline"]:
        lines.append("  first scan missing live: t=%.6f" % c["only_offline"][0])
    if first:
        lines.append("  first difference at scan %d (t=%.6f): live (%.4f, %.4f, %.4f), "
                     "offline (%.4f, %.4f, %.4f): %.4f m, %.4f rad"
                     % ((first["index"], first["t"]) + tuple(first["live"])
                        + tuple(first["offline"]) + (first["xy"], first["theta"])))
    return "\n".join(lines)


def summary_row(name, rate, live, live_scores, offline):
    d = live["diagnostics"] or {}
    drops = sum(int(d.get(key, 0)) for label, key in DROP_KEYS if label != "time jumps")
    return ("| %s | %g | %.4f | %.4f | %+.4f | %d | %.3f | %.3f | %.1f | %.1f | %.2f |"
            % (name, rate, live_scores.get("trans_mean_m", float("nan")), offline["trans_mean"],
               live_scores.get("trans_mean_m", float("nan")) - offline["trans_mean"], drops,
               d.get(LATENCY_KEYS[0][1], float("nan")), d.get(LATENCY_KEYS[2][1], float("nan")),
               live["cpu"], offline["cpu"],
               live["cpu"] / offline["cpu"] if offline["cpu"] > 0 else float("nan")))


SUMMARY_HEADER = ("| log | rate | live error (m) | offline error (m) | difference (m) | dropped "
                  "| latency p50 (s) | latency p99 (s) | live CPU (s) | offline CPU (s) | CPU ratio |"
                  "\n|---|---|---|---|---|---|---|---|---|---|---|")


_MASTER = None


def private_master():
    """This process's own master (rospy can join one master per process): started on
    first use, with this process's ROS node in it, and stopped when the process exits."""
    global _MASTER
    if _MASTER is None:
        import rospy
        work = tempfile.mkdtemp(prefix="benchmark_live_")
        master = Master(work)

        def close():
            master.close()
            shutil.rmtree(work, ignore_errors=True)
        atexit.register(close)
        for k in ("ROS_MASTER_URI", "ROS_HOME", "ROS_IP"):
            os.environ[k] = master.env[k]
        os.environ.pop("ROS_HOSTNAME", None)
        # Before /use_sim_time is set: this process waits on wall time.
        rospy.init_node("benchmark_live", anonymous=True, disable_signals=True)
        _MASTER = master
    return _MASTER


def benchmark(bag, relations, rates, params, seed, loop_closure, out_dir, node_bin, offline_bin,
              base_frame=None, log=print):
    """Offline once, then the live node at every rate; prints a report of each.
    Returns the offline figures and [(rate, summary row, live, live scores, comparison)]."""
    name = os.path.basename(bag).rsplit(".", 1)[0]
    if not base_frame:
        base_frame = bag_base_frame(bag)
        if not base_frame:
            raise BenchmarkError("%s: cannot tell the base frame (no tf parent of the scan "
                                 "frame); give --base-frame" % bag)
    overrides = [("seed", str(seed)), ("base_frame", base_frame)]
    if loop_closure is not None:
        overrides.append(("loop_closure", "true" if loop_closure else "false"))
    log("benchmark_live: %s, seed %d, %s, base frame %s, loop closure %s"
        % (bag, seed, os.path.basename(params), base_frame,
           "as in the parameters" if loop_closure is None else str(loop_closure).lower()))
    offline = run_offline(offline_bin, bag, relations, os.path.join(out_dir, "offline"), params,
                          overrides)
    duration, bag_scans = bag_duration(bag)
    master = private_master()
    diag = Diagnostics()
    rows = []
    try:
        for rate in rates:
            run_dir = os.path.join(out_dir, "live_r%g" % rate)
            live = LiveRun(master, node_bin, bag, params, run_dir, rate, seed, base_frame,
                           loop_closure, diag).run(duration)
            live["bag_scans"] = bag_scans
            live_scores = score(live["trajectory"], relations)
            comparison = compare_trajectories(load_csv(live["trajectory"]),
                                              load_csv(offline["trajectory"]))
            log(format_report(name, rate, live, live_scores, offline, comparison))
            rows.append((rate, summary_row(name, rate, live, live_scores, offline),
                         live, live_scores, comparison))
    finally:
        diag.sub.unregister()
    return offline, rows
