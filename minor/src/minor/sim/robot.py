"""TurtleBot3 burger: constants, differential-drive kinematics and wheel odometry.

Poses are (x, y, yaw) in metres and radians (REP-103). Yaw is kept continuous
(never wrapped) inside the simulation so that poses can be interpolated; wrap
it only for output.
"""

import math
from dataclasses import dataclass

import numpy as np

# ROBOTIS TurtleBot3 burger specification (e-manual) and URDF.
WHEEL_RADIUS = 0.033        # m
WHEEL_SEPARATION = 0.160    # m
MAX_LINEAR_SPEED = 0.22     # m/s
MAX_ANGULAR_SPEED = 2.84    # rad/s
FOOTPRINT_RADIUS = 0.105    # m, round footprint used for collisions
BASE_LINK_Z = 0.010         # m, base_footprint -> base_link
LASER_X = -0.032            # m, base_link -> base_scan (behind the centre)
LASER_Z = 0.172             # m, base_link -> base_scan (above base_link)
# turtlebot3_navigation's DWA limits: the burger's realistic accelerations.
MAX_LINEAR_ACCEL = 2.5      # m/s^2
MAX_ANGULAR_ACCEL = 3.2     # rad/s^2
# A wheel's top surface speed: enough for either limit alone, not both at once.
MAX_WHEEL_SPEED = max(MAX_LINEAR_SPEED, MAX_ANGULAR_SPEED * WHEEL_SEPARATION / 2)


def arc(x, y, yaw, v, w, dt):
    """Exact pose after dt at constant (v, w): a circular arc, or a line if w ~ 0."""
    dyaw = w * dt
    if abs(dyaw) < 1e-9:
        # Second-order midpoint is exact to rounding for such tiny turns.
        mid = yaw + 0.5 * dyaw
        return x + v * dt * math.cos(mid), y + v * dt * math.sin(mid), yaw + dyaw
    r = v / w
    return (x + r * (math.sin(yaw + dyaw) - math.sin(yaw)),
            y - r * (math.cos(yaw + dyaw) - math.cos(yaw)),
            yaw + dyaw)


def _approach(current, target, max_step):
    """Move current toward target by at most max_step (acceleration limit)."""
    if target > current + max_step:
        return current + max_step
    if target < current - max_step:
        return current - max_step
    return target


def wheel_speeds(v, w):
    """Left and right wheel angular speeds (rad/s) for body speeds (v, w)."""
    half = WHEEL_SEPARATION / 2
    return (v - w * half) / WHEEL_RADIUS, (v + w * half) / WHEEL_RADIUS


def body_speeds(left, right):
    """Body speeds (v, w) from wheel angular speeds (rad/s)."""
    return (WHEEL_RADIUS * (right + left) / 2,
            WHEEL_RADIUS * (right - left) / WHEEL_SEPARATION)


@dataclass
class StepResult:
    ds: float           # m travelled along the arc this step (signed)
    dyaw: float         # rad turned this step
    collided: bool      # the step's translation was blocked by an obstacle


class Burger:
    """The robot's true state: pose, speeds, the last command and its watchdog.

    set_cmd() takes a cmd_vel; step() applies the speed and acceleration
    limits, the cmd_vel timeout, the wheel-speed saturation, integrates the
    exact arc and blocks translations that would bring the round footprint
    into an obstacle (the robot then only turns in place, as a round robot
    pushing against a wall does). Wheel speeds saturate at MAX_WHEEL_SPEED
    with both wheels scaled down together, so the curvature is kept.
    """

    def __init__(self, pose=(0.0, 0.0, 0.0), cmd_vel_timeout=0.5,
                 max_linear_accel=MAX_LINEAR_ACCEL,
                 max_angular_accel=MAX_ANGULAR_ACCEL):
        self.x, self.y, self.yaw = (float(p) for p in pose)
        self.v = 0.0
        self.w = 0.0
        self.cmd_v = 0.0
        self.cmd_w = 0.0
        self.cmd_time = -math.inf
        self.cmd_vel_timeout = float(cmd_vel_timeout)
        self.max_linear_accel = float(max_linear_accel)
        self.max_angular_accel = float(max_angular_accel)

    @property
    def pose(self):
        return self.x, self.y, self.yaw

    def set_cmd(self, v, w, now):
        """Store a cmd_vel received at time now (s); limits apply in step()."""
        self.cmd_v = float(v) if math.isfinite(v) else 0.0
        self.cmd_w = float(w) if math.isfinite(w) else 0.0
        self.cmd_time = float(now)

    def target(self, now):
        """The speeds the robot is trying to reach: the clamped command, or 0 if stale."""
        if now - self.cmd_time > self.cmd_vel_timeout:
            return 0.0, 0.0
        v = min(max(self.cmd_v, -MAX_LINEAR_SPEED), MAX_LINEAR_SPEED)
        w = min(max(self.cmd_w, -MAX_ANGULAR_SPEED), MAX_ANGULAR_SPEED)
        return v, w

    def step(self, dt, now, collides=None):
        """Advance by dt seconds ending at time now; collides(x, y) -> bool."""
        tv, tw = self.target(now)
        v = _approach(self.v, tv, self.max_linear_accel * dt)
        w = _approach(self.w, tw, self.max_angular_accel * dt)
        # The wheels saturate: scale both down, keeping the curvature.
        left, right = wheel_speeds(v, w)
        top = max(abs(left), abs(right)) * WHEEL_RADIUS
        if top > MAX_WHEEL_SPEED:
            v *= MAX_WHEEL_SPEED / top
            w *= MAX_WHEEL_SPEED / top
        nx, ny, nyaw = arc(self.x, self.y, self.yaw, v, w, dt)
        collided = False
        ds = v * dt
        if v != 0.0 and collides is not None and collides(nx, ny):
            # Stop at the contact point: the longest free part of the arc
            # (bisection), so that further pushes stay blocked. The turn is
            # kept: a round footprint can always turn in place.
            collided = True
            lo, hi = 0.0, 1.0
            for _ in range(12):   # 2.2 mm steps -> contact within 1 um
                mid = 0.5 * (lo + hi)
                px, py, _ = arc(self.x, self.y, self.yaw, v, w, mid * dt)
                if collides(px, py):
                    hi = mid
                else:
                    lo = mid
            nx, ny, _ = arc(self.x, self.y, self.yaw, v, w, lo * dt)
            ds = v * lo * dt
            v = 0.0
        self.x, self.y, self.yaw = nx, ny, nyaw
        self.v, self.w = v, w
        return StepResult(ds, w * dt, collided)


class WheelOdometry:
    """Dead reckoning from the wheels, with slip noise (the odom frame's pose).

    Slip is a random walk: each step's travelled distance ds gets a Gaussian
    error of variance trans_noise^2 * |ds| (m^2, trans_noise in m/sqrt(m)),
    each rotation dyaw one of variance rot_noise^2 * |dyaw| (rad^2, rot_noise
    in rad/sqrt(rad)). So the error's std after driving D metres is
    trans_noise * sqrt(D): with 0.03, 3 cm after 1 m (3 %), 9.5 cm after 10 m;
    after turning 2*pi rad the heading's std is 0.03 * sqrt(2*pi) = 4.3 deg.
    It does not depend on the step rate. Zero gives perfect odometry.
    """

    def __init__(self, trans_noise=0.03, rot_noise=0.03, rng=None):
        if trans_noise < 0 or rot_noise < 0:
            raise ValueError("odometry noise factors must be >= 0")
        self.trans_noise = float(trans_noise)
        self.rot_noise = float(rot_noise)
        self.rng = rng if rng is not None else np.random.default_rng()
        self.x = self.y = self.yaw = 0.0
        self.v = self.w = 0.0

    @property
    def pose(self):
        return self.x, self.y, self.yaw

    def update(self, ds, dyaw, dt):
        """Integrate one step's true motion (ds m, dyaw rad over dt s), noisily."""
        if self.trans_noise > 0 and ds != 0.0:
            ds += self.rng.normal(0.0, self.trans_noise * math.sqrt(abs(ds)))
        if self.rot_noise > 0 and dyaw != 0.0:
            dyaw += self.rng.normal(0.0, self.rot_noise * math.sqrt(abs(dyaw)))
        self.x, self.y, self.yaw = arc(self.x, self.y, self.yaw, ds, dyaw, 1.0)
        self.v = ds / dt
        self.w = dyaw / dt
