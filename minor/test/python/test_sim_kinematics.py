"""Burger kinematics: exact arcs, limits, the cmd_vel watchdog, collisions."""

import math

import numpy as np
import pytest

from minor.sim import robot
from minor.sim.robot import Burger, arc
from minor.sim.simulator import SimConfig, Simulator
from minor.sim.world import parse_world

FAST = dict(max_linear_accel=1e9, max_angular_accel=1e9)   # speeds reached in one step

ROOM = """
start: [0.0, 0.0, 0.0]
walls:
  - {points: [[-2, -2], [2, -2], [2, 2], [-2, 2]], closed: true}
route: [[1.0, 0.0], [0.0, 1.0]]
"""


def drive(burger, v, w, seconds, dt=0.01, t0=0.0):
    n = int(round(seconds / dt))
    for k in range(1, n + 1):
        now = t0 + k * dt
        burger.set_cmd(v, w, now - dt)
        burger.step(dt, now)
    return t0 + n * dt


@pytest.mark.parametrize("v,w", [(0.15, 0.5), (0.1, -1.2), (-0.15, 0.3), (0.22, 0.0), (0.0, 2.0)])
def test_arc_matches_closed_form(v, w):
    x0, y0, th0 = 0.3, -0.4, 0.7
    b = Burger((x0, y0, th0), **FAST)
    T = 3.0
    drive(b, v, w, T)
    if w == 0:
        ex, ey = x0 + v * T * math.cos(th0), y0 + v * T * math.sin(th0)
    else:
        ex = x0 + v / w * (math.sin(th0 + w * T) - math.sin(th0))
        ey = y0 - v / w * (math.cos(th0 + w * T) - math.cos(th0))
    assert b.x == pytest.approx(ex, abs=1e-9)
    assert b.y == pytest.approx(ey, abs=1e-9)
    assert b.yaw == pytest.approx(th0 + w * T, abs=1e-9)


def test_quarter_circle_exact_where_euler_drifts():
    T = 12.0
    w = 2 * math.pi / T
    v = 0.15
    R = v / w
    b = Burger((1.0, 2.0, 0.0), **FAST)
    drive(b, v, w, T / 4, dt=0.01)
    assert math.hypot(b.x - (1.0 + R), b.y - (2.0 + R)) < 1e-9
    drive(b, v, w, 3 * T / 4, dt=0.01, t0=T / 4)
    assert math.hypot(b.x - 1.0, b.y - 2.0) < 1e-9
    # Forward Euler at the same step size misses the quarter point (so the
    # comparison above can tell them apart).
    x, y, th = 1.0, 2.0, 0.0
    for _ in range(int(round(T / 4 / 0.01))):
        x, y, th = x + v * 0.01 * math.cos(th), y + v * 0.01 * math.sin(th), th + w * 0.01
    assert math.hypot(x - (1.0 + R), y - (2.0 + R)) > 5e-4


def test_arc_helper_straight_and_turn():
    assert arc(0, 0, 0, 1.0, 0.0, 2.0) == pytest.approx((2.0, 0.0, 0.0))
    x, y, yaw = arc(0, 0, 0, 1.0, math.pi / 2, 1.0)    # quarter circle, radius 2/pi
    assert (x, y, yaw) == pytest.approx((2 / math.pi, 2 / math.pi, math.pi / 2))


def test_speed_limits_and_wheel_saturation():
    b = Burger(**FAST)
    b.set_cmd(5.0, 0.0, 0.0)
    b.step(0.01, 0.01)
    assert b.v == pytest.approx(robot.MAX_LINEAR_SPEED)
    b.set_cmd(0.0, -50.0, 0.01)
    b.step(0.01, 0.02)
    assert b.w == pytest.approx(-robot.MAX_ANGULAR_SPEED)
    b.set_cmd(0.22, 2.84, 0.02)
    b.step(0.01, 0.03)
    left, right = robot.wheel_speeds(b.v, b.w)
    top = max(abs(left), abs(right)) * robot.WHEEL_RADIUS
    assert top == pytest.approx(robot.MAX_WHEEL_SPEED)
    assert b.w / b.v == pytest.approx(2.84 / 0.22)      # curvature kept
    assert robot.body_speeds(left, right) == pytest.approx((b.v, b.w))


def test_acceleration_limit():
    b = Burger()
    t = 0.0
    for _ in range(5):
        b.set_cmd(0.22, 2.0, t)
        t += 0.01
        b.step(0.01, t)
    assert b.v == pytest.approx(5 * 0.01 * robot.MAX_LINEAR_ACCEL)
    assert b.w == pytest.approx(5 * 0.01 * robot.MAX_ANGULAR_ACCEL)


def test_cmd_vel_timeout_stops_the_robot():
    world = parse_world(ROOM, "room.yaml")
    sim = Simulator(world, SimConfig(odom_noise_trans=0, odom_noise_rot=0), lidar=None)
    sim.set_cmd(0.2, 0.0)          # once, then silence
    while sim.time < 0.45:
        sim.step()
    assert sim.robot.v == pytest.approx(0.2)
    x_moving = sim.robot.x
    while sim.time < 0.75:         # 0.5 s timeout + 0.08 s to brake
        sim.step()
    assert sim.robot.v == 0.0
    x_stopped = sim.robot.x
    assert x_stopped > x_moving
    while sim.time < 2.0:
        sim.step()
    assert sim.robot.x == x_stopped


def test_commands_keep_it_moving_past_the_timeout():
    world = parse_world(ROOM, "room.yaml")
    sim = Simulator(world, lidar=None)
    while sim.time < 1.5:
        if sim.steps % 20 == 0:    # 5 Hz, inside the 0.5 s timeout
            sim.set_cmd(0.1, 0.0)
        sim.step()
    assert sim.robot.v == pytest.approx(0.1)


def test_collision_stops_the_robot_at_the_wall():
    world = parse_world(ROOM, "room.yaml")
    sim = Simulator(world, SimConfig(odom_noise_trans=0, odom_noise_rot=0), lidar=None)
    for _ in range(int(15 / sim.dt)):            # 3 m of driving toward x = 2
        sim.set_cmd(0.22, 0.0)
        sim.step()
    x, y, _ = sim.true_pose
    assert x < 2.0 - robot.FOOTPRINT_RADIUS + 1e-9    # never through, never inside
    assert x > 2.0 - robot.FOOTPRINT_RADIUS - 0.01    # it did reach the wall
    assert sim.in_collision and sim.collisions == 1
    assert sim.odom.x == pytest.approx(x - world.start[0])   # stalled wheels: odom too
    # Turning in place is free for a round robot, backing off ends the contact.
    sim.set_cmd(0.0, 1.0)
    sim.step()
    assert not sim.in_collision
    for _ in range(100):
        sim.set_cmd(-0.1, 0.0)
        sim.step()
    assert sim.true_pose[0] < x - 0.05
    assert sim.collisions == 1


def test_zero_noise_odometry_equals_ground_truth_relative_to_start():
    world = parse_world(ROOM, "room.yaml")
    sim = Simulator(world, SimConfig(odom_noise_trans=0, odom_noise_rot=0), lidar=None)
    for k in range(400):
        sim.set_cmd(0.15, 0.8 * math.sin(k / 50))
        sim.step()
    x0, y0, th0 = world.start
    x, y, th = sim.true_pose
    c, s = math.cos(-th0), math.sin(-th0)
    rel = (c * (x - x0) - s * (y - y0), s * (x - x0) + c * (y - y0), th - th0)
    assert np.allclose(sim.odom.pose, rel, atol=1e-9)
