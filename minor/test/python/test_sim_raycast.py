"""Ray casting against analytical distances, and the LDS-01 beam geometry."""

import math

import numpy as np
import pytest

from minor.sim import raycast, robot
from minor.sim.lds01 import BEAMS, LDS01, LDS01Config
from minor.sim.simulator import SimConfig, Simulator
from minor.sim.world import parse_world

HALF = 2.0   # square room [-2, 2]^2
SQUARE = np.array([[-HALF, -HALF, HALF, -HALF], [HALF, -HALF, HALF, HALF],
                   [HALF, HALF, -HALF, HALF], [-HALF, HALF, -HALF, -HALF]])
NO_CIRCLES = np.zeros((0, 3))


def square_distance(ox, oy, angles):
    """Distance from inside the square to its walls, in closed form."""
    c, s = np.cos(angles), np.sin(angles)
    with np.errstate(divide="ignore"):
        tx = np.where(c > 0, (HALF - ox) / c, np.where(c < 0, (-HALF - ox) / c, np.inf))
        ty = np.where(s > 0, (HALF - oy) / s, np.where(s < 0, (-HALF - oy) / s, np.inf))
    return np.minimum(tx, ty)


@pytest.mark.parametrize("ox,oy", [(0.0, 0.0), (0.3, -0.2), (-1.7, 1.9), (1.5, 0.5)])
def test_square_room_matches_closed_form(ox, oy):
    angles = np.linspace(-math.pi, math.pi, 721)
    got = raycast.cast(np.full(angles.shape, ox), np.full(angles.shape, oy), angles,
                       SQUARE, NO_CIRCLES)
    assert np.allclose(got, square_distance(ox, oy, angles), atol=1e-9, rtol=0)


def test_max_range_gives_inf():
    angles = np.array([0.0, math.pi / 2])
    got = raycast.cast([-1.0, -1.0], [0.0, 0.0], angles, SQUARE, NO_CIRCLES, max_range=2.5)
    assert got[0] == np.inf            # 3 m to the east wall
    assert got[1] == pytest.approx(2.0)


def test_circle_distances():
    circle = np.array([[2.0, 1.0, 0.5]])
    d = math.hypot(2.0, 1.0)
    towards = math.atan2(1.0, 2.0)
    tangent = math.asin(0.5 / d)
    phis = np.array([0.0, 0.5 * tangent, 0.99 * tangent, 1.01 * tangent, math.pi])
    got = raycast.cast(np.zeros(5), np.zeros(5), towards + phis, np.zeros((0, 4)), circle)
    expect = d * np.cos(phis[:3]) - np.sqrt(0.25 - (d * np.sin(phis[:3])) ** 2)
    assert np.allclose(got[:3], expect, atol=1e-9)
    assert got[0] == pytest.approx(d - 0.5)
    assert np.isinf(got[3]) and np.isinf(got[4])      # just past the tangent, and behind


def test_nearest_of_several_surfaces_and_own_origins():
    circle = np.array([[1.0, 0.0, 0.2]])
    # Two beams, each from its own origin: one sees the pillar, one the wall.
    got = raycast.cast([0.0, 0.0], [0.0, 1.0], [0.0, 0.0], SQUARE, circle)
    assert got == pytest.approx([0.8, 2.0])


@pytest.mark.parametrize("convention,first", [("report", -math.pi), ("driver", 0.0)])
def test_beam_geometry(convention, first):
    lid = LDS01(LDS01Config(angle_convention=convention))
    inc = 2 * math.pi / 360
    assert lid.angles.shape == (BEAMS,) == (360,)
    assert lid.angle_increment == pytest.approx(math.radians(1.0))
    assert lid.angle_min == pytest.approx(first)
    assert lid.angle_max == pytest.approx(first + 2 * math.pi - inc)
    assert lid.angles[0] == lid.angle_min
    assert lid.angles[-1] == pytest.approx(lid.angle_max)
    # LaserScan consumers count beams as (max - min) / inc + 1.
    assert round((lid.angle_max - lid.angle_min) / lid.angle_increment) + 1 == 360
    # No direction twice: wrap to [0, 2pi) and compare in whole degrees.
    degrees = np.round(np.degrees(np.mod(lid.angles, 2 * math.pi))).astype(int) % 360
    assert len(set(degrees.tolist())) == 360
    assert lid.range_min == 0.12 and lid.range_max == 3.5


def test_scan_timing_fields():
    lid = LDS01(LDS01Config(rate=5.0))
    assert lid.scan_time == pytest.approx(0.2)
    assert lid.time_increment * 360 == pytest.approx(0.2)
    lid = LDS01(LDS01Config(rate=10.0, sweep_skew=False))
    assert lid.scan_time == pytest.approx(0.1)
    assert lid.time_increment == 0.0


@pytest.mark.parametrize("no_echo,value", [("zero", 0.0), ("inf", math.inf)])
def test_no_echo_values(no_echo, value):
    lid = LDS01(LDS01Config(no_echo=no_echo, range_noise=False))
    got = lid.measure([0.05, 1.0, np.inf, 3.6, 0.12, 3.5])
    assert got.dtype == np.float32
    assert got[0] == value and got[2] == value and got[3] == value
    assert got[1] == pytest.approx(1.0) and got[4] == pytest.approx(0.12)
    assert got[5] == pytest.approx(3.5)


def test_bad_lidar_options_are_refused():
    with pytest.raises(ValueError):
        LDS01Config(angle_convention="gazebo")
    with pytest.raises(ValueError):
        LDS01Config(no_echo="nan")


SQUARE_WORLD = """
start: [0.0, 0.0, 0.0]
walls:
  - {points: [[-2, -2], [2, -2], [2, 2], [-2, 2]], closed: true}
route: [[1.0, 0.0], [0.0, 1.0]]
"""


def simulated_scan(skew, w, convention="report"):
    world = parse_world(SQUARE_WORLD, "square.yaml")
    sim = Simulator(world, SimConfig(odom_noise_trans=0, odom_noise_rot=0, seed=3),
                    LDS01Config(range_noise=False, sweep_skew=skew,
                                angle_convention=convention))
    scans = []
    track = [(sim.time,) + sim.true_pose]
    while not scans or scans[-1].stamp < 0.39:
        sim.set_cmd(0.0, w)
        scans += sim.step()
        track.append((sim.time,) + sim.true_pose)
    sim.track = np.array(track)
    return sim, scans


def pose_at(sim, t):
    """Our own record of the true pose, interpolated like the simulator's."""
    tr = sim.track
    return tuple(np.interp(t, tr[:, 0], tr[:, k]) for k in (1, 2, 3))


def test_simulator_scans_are_stamped_at_their_rate_with_360_beams():
    sim, scans = simulated_scan(True, 0.0)
    assert [s.stamp for s in scans] == pytest.approx([0.0, 0.2, 0.4])
    assert all(s.ranges.shape == (360,) for s in scans)
    assert sim.time == pytest.approx(0.6)      # scan n is handed out when it ends


@pytest.mark.parametrize("convention", ["report", "driver"])
def test_still_scan_matches_the_room_from_the_laser_position(convention):
    _, scans = simulated_scan(True, 0.0, convention)
    lid = LDS01(LDS01Config(angle_convention=convention))
    expect = square_distance(robot.LASER_X, 0.0, lid.angles)
    assert np.allclose(scans[0].ranges, expect, atol=1e-5)


def test_sweep_skew_casts_each_beam_from_its_own_pose():
    w = robot.MAX_ANGULAR_SPEED
    sim, scans = simulated_scan(True, w)
    _, flat = simulated_scan(False, w)
    scan = scans[1]                                 # the robot is turning (and accelerating)
    lid = sim.lidar
    t = scan.stamp + np.arange(360) * scan.time_increment
    x, y, yaw = pose_at(sim, t)
    # Closed form: laser position and beam direction at each beam's own time.
    expect = square_distance(x + robot.LASER_X * np.cos(yaw), y + robot.LASER_X * np.sin(yaw),
                             yaw + lid.angles)
    assert np.allclose(scan.ranges, expect, atol=1e-5)
    x0, y0, yaw0 = pose_at(sim, np.array([scan.stamp]))
    snapshot = square_distance(x0 + robot.LASER_X * np.cos(yaw0),
                               y0 + robot.LASER_X * np.sin(yaw0), yaw0 + lid.angles)
    assert np.allclose(flat[1].ranges, snapshot, atol=1e-5)
    assert np.abs(scan.ranges - flat[1].ranges).max() > 0.3   # the turn skews the scan
    assert yaw[-1] - yaw[0] > 0.15                # it turned during the sweep
