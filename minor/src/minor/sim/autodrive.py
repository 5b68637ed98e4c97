"""Route following for headless runs: go-to-goal with turn-in-place and slow-down.

The controller steers from a pose (the autodrive node feeds it ground truth:
it is the driver, never the SLAM) toward each waypoint in turn. It turns on
the spot when the heading error is large, so the robot stays close to the
straight legs that world validation checked for clearance, and it slows down
when the world geometry ahead is close.

One loop visits route[0], route[1], ..., route[-1] and returns to route[0];
loops > 1 repeats the cycle. The first target is route[0] from wherever the
robot starts.
"""

import math

import numpy as np

from . import raycast
from .robot import FOOTPRINT_RADIUS, MAX_ANGULAR_SPEED, MAX_LINEAR_SPEED


def targets_for(route, loops):
    """The sequence of waypoints for that many loops of the route."""
    route = [tuple(map(float, p)) for p in route]
    if len(route) < 1:
        raise ValueError("a route needs at least one waypoint")
    if loops < 1:
        raise ValueError("loops must be >= 1")
    return [route[0]] + (route[1:] + [route[0]]) * int(loops)


def _wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


class RouteFollower:
    """command(x, y, yaw) -> (v, w); done once the last target is reached."""

    def __init__(self, route, loops=1, linear_speed=0.2, angular_speed=1.5,
                 tolerance=0.1, turn_in_place=0.5, world=None):
        self.targets = targets_for(route, loops)
        self.index = 0
        self.linear_speed = min(float(linear_speed), MAX_LINEAR_SPEED)
        self.angular_speed = min(float(angular_speed), MAX_ANGULAR_SPEED)
        self.tolerance = float(tolerance)
        self.turn_in_place = float(turn_in_place)
        self.world = world
        self.k_heading = 2.5     # 1/s, proportional heading gain
        self.k_distance = 1.0    # 1/s, slow down in the last decimetres
        self.slow_from = 0.5     # m of free space ahead below which we slow down
        self.min_factor = 0.25   # never crawl slower than this fraction

    @property
    def done(self):
        return self.index >= len(self.targets)

    @property
    def target(self):
        return None if self.done else self.targets[self.index]

    def free_ahead(self, x, y, yaw):
        """Free distance (m) in front of the footprint, over a +-30 deg cone."""
        if self.world is None:
            return math.inf
        angles = yaw + np.radians(np.arange(-30, 31, 10))
        d = raycast.cast(np.full(angles.shape, x), np.full(angles.shape, y), angles,
                         self.world.segments, self.world.circles, max_range=3.0)
        return float(d.min()) - FOOTPRINT_RADIUS

    def command(self, x, y, yaw):
        """The cmd_vel (m/s, rad/s) for the current pose."""
        while not self.done:
            tx, ty = self.targets[self.index]
            dist = math.hypot(tx - x, ty - y)
            if dist > self.tolerance:
                break
            self.index += 1
        if self.done:
            return 0.0, 0.0
        err = _wrap(math.atan2(ty - y, tx - x) - yaw)
        w = max(-self.angular_speed, min(self.angular_speed, self.k_heading * err))
        if abs(err) > self.turn_in_place:
            return 0.0, w
        v = min(self.linear_speed, self.k_distance * dist) * math.cos(err)
        free = self.free_ahead(x, y, yaw)
        if free < self.slow_from:
            v *= max(self.min_factor, free / self.slow_from)
        return v, w
