"""The fixed-step simulation: burger + wheel odometry + a lidar in a World.

Time is counted in whole physics steps (t = k / rate) so it never drifts.
Scan n starts at n / scan_rate; its beam i is measured at
stamp + i * time_increment from the laser pose at that instant (poses are
interpolated between physics steps), and the scan is handed out by the step
that reaches the end of its turn, stamped with its first beam's time, as
sensor_msgs/LaserScan wants.

teleport() moves the robot without the wheels knowing (a kidnap): the true
pose jumps, the odometry does not.
"""

import math
from collections import deque
from dataclasses import dataclass
from typing import Optional, Tuple

import numpy as np

from . import raycast
from .lds01 import LDS01Config
from .lidars import Lidar
from .robot import (FOOTPRINT_RADIUS, LASER_X, MAX_ANGULAR_ACCEL, MAX_LINEAR_ACCEL,
                    Burger, WheelOdometry)

MIN_RATE = 50.0   # Hz: slower physics would let the footprint jump into walls


@dataclass
class Scan:
    stamp: float            # s, time of the first beam
    ranges: np.ndarray      # (beams,) float32
    angle_min: float
    angle_max: float
    angle_increment: float
    time_increment: float
    scan_time: float
    range_min: float
    range_max: float


@dataclass
class SimConfig:
    rate: float = 100.0                 # Hz, physics
    cmd_vel_timeout: float = 0.5        # s
    odom_noise_trans: float = 0.03      # m/sqrt(m), see robot.WheelOdometry
    odom_noise_rot: float = 0.03        # rad/sqrt(rad)
    max_linear_accel: float = MAX_LINEAR_ACCEL
    max_angular_accel: float = MAX_ANGULAR_ACCEL
    seed: Optional[int] = None          # None: a fresh random seed
    start: Optional[Tuple[float, float, float]] = None   # x, y, yaw; None: the world's


class Simulator:
    """Step it at a fixed rate; it returns the scans completed by each step."""

    def __init__(self, world, config=None, lidar=LDS01Config()):
        """lidar: a lidars.LidarConfig (any profile), or None for no lidar."""
        self.world = world
        self.config = config or SimConfig()
        if not self.config.rate >= MIN_RATE:
            raise ValueError("physics rate must be >= %g Hz" % MIN_RATE)
        self.dt = 1.0 / self.config.rate
        rng = np.random.default_rng(self.config.seed)
        start = world.start
        if self.config.start is not None:
            start = self.config.start
            self._check_free(start)
        self.robot = Burger(start, self.config.cmd_vel_timeout,
                            self.config.max_linear_accel, self.config.max_angular_accel)
        self.odom = WheelOdometry(self.config.odom_noise_trans, self.config.odom_noise_rot,
                                  rng=np.random.default_rng(rng.integers(2 ** 63)))
        self.lidar = Lidar(lidar, rng=np.random.default_rng(rng.integers(2 ** 63))) \
            if lidar is not None else None
        self.steps = 0
        self.collisions = 0          # number of times a contact began
        self.in_collision = False
        self._scans_started = 0
        self._history = deque()      # (t, x, y, yaw) of recent physics steps
        self._record()

    @property
    def time(self):
        return self.steps * self.dt

    @property
    def true_pose(self):
        return self.robot.pose

    def set_cmd(self, v, w):
        """A cmd_vel (m/s, rad/s) arriving now."""
        self.robot.set_cmd(v, w, self.time)

    def _record(self):
        r = self.robot
        self._history.append((self.time, r.x, r.y, r.yaw))

    def _check_free(self, pose):
        x, y, yaw = (float(v) for v in pose)
        if not all(math.isfinite(v) for v in (x, y, yaw)):
            raise ValueError("pose (%r, %r, %r) is not finite" % (x, y, yaw))
        if self.world.collides(x, y, FOOTPRINT_RADIUS):
            raise ValueError("pose (%.2f, %.2f) puts the footprint into an obstacle" % (x, y))

    def teleport(self, x, y, yaw):
        """Put the robot at (x, y, yaw) in the world frame, at rest, unseen by the
        odometry. ValueError (and nothing moved) if the pose is not free."""
        self._check_free((x, y, yaw))
        r = self.robot
        r.x, r.y, r.yaw = float(x), float(y), float(yaw)
        r.v = r.w = 0.0
        self.in_collision = False
        # Beams still to be cast are cast from the new pose (no interpolation
        # across the jump).
        self._history.clear()
        self._record()

    def _collides(self, x, y):
        return self.world.collides(x, y, FOOTPRINT_RADIUS)

    def step(self):
        """Advance one physics step; returns the list of scans it completed."""
        self.steps += 1
        res = self.robot.step(self.dt, self.time, self._collides)
        self.odom.update(res.ds, res.dyaw, self.dt)
        if res.collided and not self.in_collision:
            self.collisions += 1
        self.in_collision = res.collided
        self._record()
        return self._finish_scans() if self.lidar is not None else []

    def pose_at(self, times):
        """True base pose (x, y, yaw arrays) at past times within the history."""
        h = np.array(self._history)
        return (np.interp(times, h[:, 0], h[:, 1]), np.interp(times, h[:, 0], h[:, 2]),
                np.interp(times, h[:, 0], h[:, 3]))

    def _finish_scans(self):
        out = []
        period = self.lidar.scan_time
        # A scan is complete when the time of its next scan's start is reached.
        while (self._scans_started + 1) * period <= self.time + 1e-9:
            stamp = self._scans_started * period
            out.append(self.scan(stamp))
            self._scans_started += 1
        # Keep history back to the oldest stamp still needed (and a step more).
        keep_from = self._scans_started * period - self.dt
        while len(self._history) > 2 and self._history[1][0] <= keep_from:
            self._history.popleft()
        return out

    def scan(self, stamp):
        """The scan starting at stamp, cast from the recorded poses."""
        lid = self.lidar
        times = stamp + lid.beam_times()
        x, y, yaw = self.pose_at(times)
        lx = x + LASER_X * np.cos(yaw)
        ly = y + LASER_X * np.sin(yaw)
        true = raycast.cast(lx, ly, yaw + lid.angles, self.world.segments,
                            self.world.circles, max_range=lid.range_max)
        return Scan(stamp=stamp, ranges=lid.measure(true), angle_min=lid.angle_min,
                    angle_max=lid.angle_max, angle_increment=lid.angle_increment,
                    time_increment=lid.time_increment, scan_time=lid.scan_time,
                    range_min=lid.range_min, range_max=lid.range_max)
