#!/usr/bin/env python3
"""Synthetic LDS-01 data for the node and offline tests, from an analytic room.

A 7 m x 5 m rectangular room with three boxes, ray-cast in numpy; the robot
drives an ellipse around the middle box at ~0.25 m/s. Scans are LDS-01-like
(360 beams, 0..2*pi, 0.12..3.5 m, 5 Hz, 0.0 for "no return" as the
hls_lfcd_lds driver does), in frame base_scan; odometry drifts a little.

Three uses:
  make_test_bag.py OUT.bag [--duration 20] [--seed 1] [--speed 0.25] [--no-scan]
      write a bag with /scan, /tf (odom->base_footprint at every scan),
      /tf_static (base_footprint->base_scan) and /clock
  make_test_bag.py --live [--rate 5] [--speed 0.25]
      a ROS node publishing the same data live on scan, /tf and /tf_static,
      stamped with the current time (rostest, use_sim_time false)
  import make_test_bag
      World, Robot, make_scan(...), write_bag(...), LivePublisher (in-process,
      with a hook to inject extra scans)
"""

import argparse
import copy
import math
import sys
import threading

import numpy as np

# --- the world --------------------------------------------------------------

ROOM = (-3.5, -2.5, 3.5, 2.5)  # xmin, ymin, xmax, ymax (m)
BOXES = (
    (-0.4, -0.3, 0.4, 0.3),    # in the middle: the robot drives around it
    (2.4, 1.5, 3.0, 2.1),
    (-3.0, -2.1, -2.4, -1.6),
)
BEAMS = 360
ANGLE_MIN = 0.0
ANGLE_INCREMENT = 2.0 * math.pi / BEAMS
ANGLE_MAX = 2.0 * math.pi          # as the LDS-01 driver says (one past the last beam)
RANGE_MIN = 0.12
RANGE_MAX = 3.5
SCAN_PERIOD = 0.2                  # s (5 Hz)
RANGE_NOISE = 0.01                 # m (std)
LASER_MOUNT = (-0.032, 0.0, 0.172)  # base_footprint -> base_scan, TurtleBot3 burger
BASE_FRAME = "base_footprint"
ODOM_FRAME = "odom"
LASER_FRAME = "base_scan"
# The path: an ellipse around the middle box.
PATH_A, PATH_B = 1.8, 1.2          # semi-axes (m)
SPEED = 0.25                       # m/s along the path (about)


def raycast(x, y, angles, room=ROOM, boxes=BOXES):
    """Distance from (x, y) along each angle to the first wall or box (np.inf: none)."""
    dx, dy = np.cos(angles), np.sin(angles)
    with np.errstate(divide="ignore", invalid="ignore"):
        # Inside the room: the exit distance.
        tx = np.where(dx > 0, (room[2] - x) / dx, np.where(dx < 0, (room[0] - x) / dx, np.inf))
        ty = np.where(dy > 0, (room[3] - y) / dy, np.where(dy < 0, (room[1] - y) / dy, np.inf))
        best = np.minimum(tx, ty)
        for bx0, by0, bx1, by1 in boxes:
            # Slab method, from outside the box.
            t1, t2 = (bx0 - x) / dx, (bx1 - x) / dx
            t3, t4 = (by0 - y) / dy, (by1 - y) / dy
            near = np.maximum(np.minimum(t1, t2), np.minimum(t3, t4))
            far = np.minimum(np.maximum(t1, t2), np.maximum(t3, t4))
            hit = np.isfinite(near) & (near <= far) & (near > 0)
            best = np.where(hit & (near < best), near, best)
    return best


def true_pose(t, speed=SPEED):
    """Ground-truth (x, y, theta) of base_footprint at time t (s) since the start."""
    # Parameter so that the speed is roughly SPEED: perimeter of the ellipse ~ 2*pi*sqrt((a^2+b^2)/2).
    perimeter = 2.0 * math.pi * math.sqrt((PATH_A ** 2 + PATH_B ** 2) / 2.0)
    w = 2.0 * math.pi * speed / perimeter
    s = w * t - math.pi / 2.0      # start at the bottom of the ellipse, heading +x
    x, y = PATH_A * math.cos(s), PATH_B * math.sin(s)
    theta = math.atan2(PATH_B * math.cos(s), -PATH_A * math.sin(s))
    return x, y, theta


def make_ranges(pose, rng=None, beams=BEAMS):
    """LDS-01-like ranges (float32, `beams` over a full turn) seen from base pose (x, y, theta)."""
    x, y, th = pose
    c, s = math.cos(th), math.sin(th)
    lx = x + c * LASER_MOUNT[0] - s * LASER_MOUNT[1]
    ly = y + s * LASER_MOUNT[0] + c * LASER_MOUNT[1]
    increment = ANGLE_INCREMENT if beams == BEAMS else 2.0 * math.pi / beams
    angles = th + ANGLE_MIN + np.arange(beams) * increment
    r = raycast(lx, ly, angles)
    if rng is not None:
        r = r + rng.normal(0.0, RANGE_NOISE, size=r.shape)
    r = np.where((r > RANGE_MAX) | (r < RANGE_MIN) | ~np.isfinite(r), 0.0, r)
    return r.astype(np.float32)


class Robot:
    """Ground truth and drifting odometry, advanced one scan period at a time."""

    def __init__(self, seed=1, speed=SPEED):
        self.rng = np.random.default_rng(seed)
        self.speed = speed
        self.t = 0.0
        self.truth = true_pose(0.0, speed)
        self.odom = (0.0, 0.0, 0.0)   # odometry starts at its own origin

    def step(self, dt=SCAN_PERIOD):
        self.t += dt
        new = true_pose(self.t, self.speed)
        old = self.truth
        # The motion in the old robot frame, with a little noise and a small bias.
        c, s = math.cos(old[2]), math.sin(old[2])
        gx, gy = new[0] - old[0], new[1] - old[1]
        fx, fy = c * gx + s * gy, -s * gx + c * gy
        dth = math.atan2(math.sin(new[2] - old[2]), math.cos(new[2] - old[2]))
        fx *= 1.0 + 0.02 + self.rng.normal(0.0, 0.01)
        fy += self.rng.normal(0.0, 0.002)
        dth = dth * (1.0 + self.rng.normal(0.0, 0.01)) + self.rng.normal(0.0, 0.002)
        ox, oy, oth = self.odom
        co, so = math.cos(oth), math.sin(oth)
        self.odom = (ox + co * fx - so * fy, oy + so * fx + co * fy,
                     math.atan2(math.sin(oth + dth), math.cos(oth + dth)))
        self.truth = new

    def ranges(self, beams=BEAMS):
        return make_ranges(self.truth, self.rng, beams)


# --- ROS messages -----------------------------------------------------------

def make_scan(ranges, stamp, frame_id=LASER_FRAME, period=SCAN_PERIOD):
    """A LaserScan of len(ranges) beams over a full turn, one turn per `period`."""
    from sensor_msgs.msg import LaserScan
    beams = len(ranges)
    scan = LaserScan()
    scan.header.stamp = stamp
    scan.header.frame_id = frame_id
    scan.angle_min = ANGLE_MIN
    scan.angle_max = ANGLE_MAX
    scan.angle_increment = ANGLE_INCREMENT if beams == BEAMS else 2.0 * math.pi / beams
    scan.scan_time = period
    scan.time_increment = period / beams if beams else 0.0
    scan.range_min = RANGE_MIN
    scan.range_max = RANGE_MAX
    scan.ranges = [float(r) for r in ranges]
    scan.intensities = []
    return scan


def make_transform(parent, child, stamp, x, y, theta, z=0.0):
    from geometry_msgs.msg import TransformStamped
    t = TransformStamped()
    t.header.stamp = stamp
    t.header.frame_id = parent
    t.child_frame_id = child
    t.transform.translation.x = x
    t.transform.translation.y = y
    t.transform.translation.z = z
    t.transform.rotation.z = math.sin(theta / 2.0)
    t.transform.rotation.w = math.cos(theta / 2.0)
    return t


def static_mount(stamp):
    return make_transform(BASE_FRAME, LASER_FRAME, stamp, LASER_MOUNT[0], LASER_MOUNT[1], 0.0,
                          LASER_MOUNT[2])


def write_bag(path, duration=20.0, seed=1, t0=1000.0, with_scan=True, speed=SPEED):
    """Write the synthetic run to a bag; returns the number of scans written."""
    import rosbag
    import rospy
    from rosgraph_msgs.msg import Clock
    from tf2_msgs.msg import TFMessage

    robot = Robot(seed, speed)
    n = int(round(duration / SCAN_PERIOD))
    with rosbag.Bag(path, "w") as bag:
        start = rospy.Time.from_sec(t0)
        bag.write("/tf_static", TFMessage([static_mount(start)]), start)
        for k in range(n):
            if k:
                robot.step()
            stamp = rospy.Time.from_sec(t0 + k * SCAN_PERIOD)
            bag.write("/clock", Clock(stamp), stamp)
            odom = make_transform(ODOM_FRAME, BASE_FRAME, stamp, *robot.odom)
            bag.write("/tf", TFMessage([odom]), stamp)
            ranges = robot.ranges()
            if with_scan:
                # The driver's message reaches the recorder a little after its stamp.
                bag.write("/scan", make_scan(ranges, stamp), stamp + rospy.Duration(0.01))
    return n if with_scan else 0


class LivePublisher:
    """Publishes the synthetic run live: odom->base tf then a scan, every period.

    `inject(fn)` queues fn(good_scan) -> bad_scan; the result is published right
    after the next good scan (same stamp unless fn changes it); up to
    `injections_per_scan` queued ones go out after each good scan.
    `replace(fn)` queues fn for a scan published instead of the next good one
    (at its stamp, with its tf: a scan the node processes rather than finds stale).

    Faults for the hardening tests, each taking effect from the next tf or scan:
      beams          beams per scan over a full turn (default 360)
      odom_tf        False: never publish odom->base (only the static mount)
      beam_timing    False: time_increment 0 (a laser that does not time its beams,
                     so that the node does not deskew)
      odom_per_scan  odom->base tf messages per scan period (odometry faster than
                     the laser, as on most robots; the scan goes out with every
                     odom_per_scan-th one, at its stamp)
      pause_odom(s)  publish no odom->base for s seconds (wall) while scans go on
      shift_odom(dx, dy, dtheta)
                     odometry jumps: from now on odom->base is composed after this
                     offset (cumulative), as a faulty odometry source would do
      skip_seq(k)    the next scan's header.seq is k higher than rospy's own
                     count: k scans "lost before the node"
    """

    def __init__(self, seed=1, period=SCAN_PERIOD, scan_topic="scan", speed=SPEED,
                 beams=BEAMS, odom_tf=True, odom_per_scan=1, injections_per_scan=1,
                 beam_timing=True):
        import rospy
        import tf2_ros
        from sensor_msgs.msg import LaserScan
        self._rospy = rospy
        self.robot = Robot(seed, speed)
        self.period = period
        self.beams = beams
        self.odom_tf = odom_tf
        self.beam_timing = beam_timing
        self.odom_per_scan = max(1, int(odom_per_scan))
        self.injections_per_scan = max(1, int(injections_per_scan))
        self.scan_pub = rospy.Publisher(scan_topic, LaserScan, queue_size=20)
        self.tf_pub = tf2_ros.TransformBroadcaster()
        self.static_pub = tf2_ros.StaticTransformBroadcaster()
        self.static_pub.sendTransform(static_mount(rospy.Time.now()))
        self._lock = threading.Lock()
        self._injections = []
        self._replacements = []
        self._odom_offset = (0.0, 0.0, 0.0)
        self._odom_paused_until = 0.0   # wall time (time.time())
        self._seq_skip = 0
        self.scans_published = 0        # good scans
        self.injected_published = 0
        self.replaced_published = 0     # scans published in place of a good one
        self.odom_published = 0         # odom->base tf messages
        self.scans_without_odom = 0     # good scans published while odometry was paused
        self.seq_skipped = 0            # header.seq numbers skipped with skip_seq
        self.errors = []                # what injected or replacing functions raised
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def start(self):
        self._thread.start()
        return self

    def stop(self):
        self._stop.set()
        self._thread.join(timeout=2.0)

    def inject(self, fn):
        with self._lock:
            self._injections.append(fn)

    def replace(self, fn):
        with self._lock:
            self._replacements.append(fn)

    def pending(self):
        with self._lock:
            return len(self._injections) + len(self._replacements)

    def pause_odom(self, seconds):
        import time
        with self._lock:
            self._odom_paused_until = time.time() + seconds

    def odom_paused(self):
        import time
        with self._lock:
            return time.time() < self._odom_paused_until

    def shift_odom(self, dx, dy, dtheta=0.0):
        with self._lock:
            self._odom_offset = compose(self._odom_offset, (dx, dy, dtheta))

    def skip_seq(self, k):
        with self._lock:
            self._seq_skip += int(k)

    def last_seq(self):
        """header.seq of the last scan published (rospy's count, 0 before the first)."""
        return self.scan_pub.impl.seq

    def wait_for_subscribers(self, n=1, timeout=30.0):
        """True once `n` subscribers are connected to the scan topic (wall timeout)."""
        import time
        deadline = time.time() + timeout
        while self.scan_pub.get_num_connections() < n and time.time() < deadline:
            time.sleep(0.05)
        return self.scan_pub.get_num_connections() >= n

    def odometry(self):
        """odom->base as published now: the robot's odometry after the offset."""
        with self._lock:
            return compose(self._odom_offset, self.robot.odom)

    def _apply(self, fn, scan):
        """fn(copy of scan), or None (and the error kept) when it raises: a broken
        test function must not stop the feed."""
        try:
            return fn(copy.deepcopy(scan))
        except Exception as e:  # noqa: BLE001 - any error of the test's own function
            self.errors.append(repr(e))
            return None

    def _run(self):
        import time
        rospy = self._rospy
        rate = rospy.Rate(self.odom_per_scan / self.period)
        tick = 0
        while not self._stop.is_set() and not rospy.is_shutdown():
            if tick:
                self.robot.step(self.period / self.odom_per_scan)
            with_scan = tick % self.odom_per_scan == 0
            tick += 1
            stamp = rospy.Time.now()
            with self._lock:
                paused = time.time() < self._odom_paused_until
            if self.odom_tf and not paused:
                self.tf_pub.sendTransform(
                    make_transform(ODOM_FRAME, BASE_FRAME, stamp, *self.odometry()))
                self.odom_published += 1
            if with_scan:
                scan = make_scan(self.robot.ranges(self.beams), stamp, period=self.period)
                if not self.beam_timing:
                    scan.time_increment = 0.0
                with self._lock:
                    skip, self._seq_skip = self._seq_skip, 0
                    fns = self._injections[:self.injections_per_scan]
                    del self._injections[:self.injections_per_scan]
                    instead = self._replacements.pop(0) if self._replacements else None
                if skip:
                    # rospy numbers the messages of a topic itself (impl.seq + 1 on publish).
                    self.scan_pub.impl.seq += skip
                    self.seq_skipped += skip
                if instead is not None:
                    bad = self._apply(instead, scan)
                    if bad is not None:
                        self.scan_pub.publish(bad)
                        self.replaced_published += 1
                else:
                    self.scan_pub.publish(scan)
                    self.scans_published += 1
                if paused:
                    self.scans_without_odom += 1
                for fn in fns:
                    bad = self._apply(fn, scan)
                    if bad is not None:
                        self.scan_pub.publish(bad)
                        self.injected_published += 1
            try:
                rate.sleep()
            except rospy.ROSInterruptException:
                break


def compose(a, b):
    """The 2D pose b expressed after pose a: a (+) b, both (x, y, theta)."""
    c, s = math.cos(a[2]), math.sin(a[2])
    th = a[2] + b[2]
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1],
            math.atan2(math.sin(th), math.cos(th)))


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("bag", nargs="?", help="bag file to write")
    parser.add_argument("--duration", type=float, default=20.0, help="s of data (default 20)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--no-scan", action="store_true", help="leave /scan out (an invalid bag)")
    parser.add_argument("--live", action="store_true", help="publish live as a ROS node")
    parser.add_argument("--rate", type=float, default=1.0 / SCAN_PERIOD, help="live scan rate (Hz)")
    parser.add_argument("--speed", type=float, default=SPEED, help="m/s along the path (default %(default)s)")
    args = parser.parse_args(argv)
    if args.live:
        import rospy
        rospy.init_node("synthetic_scan")
        LivePublisher(seed=args.seed, period=1.0 / args.rate, speed=args.speed).start()
        rospy.spin()
        return 0
    if not args.bag:
        parser.error("give a bag file to write, or --live")
    n = write_bag(args.bag, args.duration, args.seed, with_scan=not args.no_scan, speed=args.speed)
    print("%s: %d scans, %.1f s" % (args.bag, n, args.duration))
    return 0


if __name__ == "__main__":
    try:
        import rospy
        argv = rospy.myargv(sys.argv)[1:]
    except ImportError:
        argv = sys.argv[1:]
    sys.exit(main(argv))
