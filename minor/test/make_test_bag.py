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


def make_ranges(pose, rng=None):
    """LDS-01-like ranges (float32, BEAMS) seen from base pose (x, y, theta)."""
    x, y, th = pose
    c, s = math.cos(th), math.sin(th)
    lx = x + c * LASER_MOUNT[0] - s * LASER_MOUNT[1]
    ly = y + s * LASER_MOUNT[0] + c * LASER_MOUNT[1]
    angles = th + ANGLE_MIN + np.arange(BEAMS) * ANGLE_INCREMENT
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

    def ranges(self):
        return make_ranges(self.truth, self.rng)


# --- ROS messages -----------------------------------------------------------

def make_scan(ranges, stamp, frame_id=LASER_FRAME):
    from sensor_msgs.msg import LaserScan
    scan = LaserScan()
    scan.header.stamp = stamp
    scan.header.frame_id = frame_id
    scan.angle_min = ANGLE_MIN
    scan.angle_max = ANGLE_MAX
    scan.angle_increment = ANGLE_INCREMENT
    scan.scan_time = SCAN_PERIOD
    scan.time_increment = SCAN_PERIOD / BEAMS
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
    after the next good scan (same stamp unless fn changes it).
    """

    def __init__(self, seed=1, period=SCAN_PERIOD, scan_topic="scan", speed=SPEED):
        import rospy
        import tf2_ros
        from sensor_msgs.msg import LaserScan
        self._rospy = rospy
        self.robot = Robot(seed, speed)
        self.period = period
        self.scan_pub = rospy.Publisher(scan_topic, LaserScan, queue_size=20)
        self.tf_pub = tf2_ros.TransformBroadcaster()
        self.static_pub = tf2_ros.StaticTransformBroadcaster()
        self.static_pub.sendTransform(static_mount(rospy.Time.now()))
        self._lock = threading.Lock()
        self._injections = []
        self.scans_published = 0
        self.injected_published = 0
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

    def pending(self):
        with self._lock:
            return len(self._injections)

    def _run(self):
        rospy = self._rospy
        rate = rospy.Rate(1.0 / self.period)
        first = True
        while not self._stop.is_set() and not rospy.is_shutdown():
            if not first:
                self.robot.step(self.period)
            first = False
            stamp = rospy.Time.now()
            self.tf_pub.sendTransform(make_transform(ODOM_FRAME, BASE_FRAME, stamp, *self.robot.odom))
            scan = make_scan(self.robot.ranges(), stamp)
            self.scan_pub.publish(scan)
            self.scans_published += 1
            with self._lock:
                fn = self._injections.pop(0) if self._injections else None
            if fn is not None:
                self.scan_pub.publish(fn(copy.deepcopy(scan)))
                self.injected_published += 1
            try:
                rate.sleep()
            except rospy.ROSInterruptException:
                break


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
