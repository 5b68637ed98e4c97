"""The simulator's lidar profiles (minor.sim.lidars), without ROS: beam geometry,
rate and time increment, range noise and its growth with range, dropouts on dark
and far surfaces, the LDS-01 unchanged; and the simulator's start pose and
teleport (a kidnap the odometry does not see)."""

import math

import numpy as np
import pytest

from minor.sim import lidars
from minor.sim.lidars import PROFILES, Lidar, LidarConfig, range_sigma
from minor.sim.simulator import SimConfig, Simulator
from minor.sim.world import load_world, resolve_world

NAMES = sorted(PROFILES)


@pytest.fixture(scope="module")
def tb3_world():
    return load_world(resolve_world("turtlebot3_world"))


@pytest.mark.parametrize("name", NAMES)
def test_beam_geometry_follows_the_profile(name):
    p = PROFILES[name]
    lid = Lidar(LidarConfig(profile=name))
    assert lid.angles.shape == (p.beams,)
    inc = np.diff(lid.angles)
    assert np.allclose(inc, 2 * math.pi / p.steps_per_turn)
    span = lid.angle_max - lid.angle_min
    if p.beams == p.steps_per_turn:      # a full turn, no direction twice
        assert span == pytest.approx(2 * math.pi - lid.angle_increment)
        assert lid.angle_min == pytest.approx(-math.pi)
    else:                                # a partial one, centred ahead
        assert span == pytest.approx(p.fov)
        assert lid.angle_min == pytest.approx(-lid.angle_max)
    # One turn per scan: the beams take their share of the turn.
    assert lid.time_increment * p.steps_per_turn == pytest.approx(1.0 / p.rate)
    assert lid.beam_times()[-1] < lid.scan_time


@pytest.mark.parametrize("name", NAMES)
def test_scans_come_at_the_profile_rate_inside_its_limits(name, tb3_world):
    p = PROFILES[name]
    sim = Simulator(tb3_world, SimConfig(seed=2), LidarConfig(profile=name))
    scans = []
    for _ in range(200):    # 2 s
        sim.set_cmd(0.1, 0.2)
        scans += sim.step()
    assert len(scans) == math.floor(2.0 * p.rate + 1e-9)
    stamps = np.array([s.stamp for s in scans])
    assert np.allclose(np.diff(stamps), 1.0 / p.rate)
    r = np.concatenate([s.ranges for s in scans])
    no_echo = 0.0 if p.no_echo == "zero" else math.inf
    ok = ((r >= p.range_min) & (r <= p.range_max)) | (r == no_echo)
    assert ok.all()
    assert scans[0].range_max == pytest.approx(p.range_max)
    assert scans[0].ranges.shape == (p.beams,)


@pytest.mark.parametrize("name", NAMES)
def test_range_noise_grows_as_the_sheet_says(name):
    p = PROFILES[name]
    lid = Lidar(LidarConfig(profile=name, dropouts=False), rng=np.random.default_rng(11))
    for r in (max(p.range_min * 2, 0.3), 0.6 * p.range_max):
        got = lid.measure(np.full(20000, r)).astype(float) - r
        want = float(range_sigma(p, r))
        # Clipping at range_max trims the upper tail: stay well inside it.
        assert np.std(got) == pytest.approx(want, rel=0.05), "sigma at %.2f m" % r
        assert abs(np.mean(got)) < 4 * want / math.sqrt(got.size)


def test_noise_bands_of_a_sheet():
    # RPLIDAR A1: 1 % to 3 m, 2 % to 5 m, 2.5 % beyond (2 sigma).
    p = PROFILES["rplidar_a1"]
    assert range_sigma(p, [2.0, 4.0, 10.0]) == pytest.approx([0.01, 0.04, 0.125])
    # UTM-30LX: +-30 mm to 10 m, +-50 mm to 30 m.
    assert range_sigma(PROFILES["utm30lx"], [5.0, 20.0]) == pytest.approx([0.015, 0.025])


@pytest.mark.parametrize("name", [n for n in NAMES if PROFILES[n].dark_range is not None])
def test_dark_and_far_surfaces_drop_out(name):
    p = PROFILES[name]
    lid = Lidar(LidarConfig(profile=name, range_noise=False), rng=np.random.default_rng(5))
    no_echo = lid.no_echo_value
    n = 40000
    near = lid.measure(np.full(n, 0.8 * p.dark_range))
    assert np.all(near != no_echo), "nothing drops out near and bright"
    dark = lid.measure(np.full(n, 0.5 * (p.dark_range + lidars.FAR_FADE_START * p.range_max)))
    assert np.mean(dark == no_echo) == pytest.approx(lidars.DARK_FRACTION, abs=0.01)
    far = lid.measure(np.full(n, p.range_max))
    want = 1 - (1 - lidars.DARK_FRACTION) * (1 - lidars.FAR_FADE_MAX)
    assert np.mean(far == no_echo) == pytest.approx(want, abs=0.01)
    off = Lidar(LidarConfig(profile=name, range_noise=False, dropouts=False))
    assert np.all(off.measure(np.full(100, p.range_max)) == p.range_max)


def test_lds01_is_the_model_it_always_was():
    """The LDS-01 draws its noise exactly as before profiles existed (the formula
    spelled out here), so the simulator's runs for a seed do not change."""
    r = np.concatenate([np.linspace(0.0, 4.0, 400), [np.inf, 0.05, 3.5, 0.5]])
    got = Lidar(LidarConfig(), rng=np.random.default_rng(9)).measure(r)
    rng = np.random.default_rng(9)
    echo = (r >= 0.12) & (r <= 3.5)
    hit = r[echo]
    hit = hit + rng.normal(0.0, 1.0, hit.shape) * np.where(hit < 0.5, 0.015 / 2, 0.05 / 2 * hit)
    want = np.zeros(r.shape)
    want[echo] = np.clip(hit, 0.12, 3.5)
    assert np.array_equal(got, want.astype(np.float32))


def test_unknown_lidar_is_refused():
    with pytest.raises(ValueError, match="known: lds01"):
        LidarConfig(profile="lds03")


def test_start_pose_and_teleport(tb3_world):
    quiet = dict(odom_noise_trans=0.0, odom_noise_rot=0.0, seed=1)
    start = (-1.0, 0.5, 0.3)
    sim = Simulator(tb3_world, SimConfig(start=start, **quiet))
    assert sim.true_pose == pytest.approx(start)
    for _ in range(100):
        sim.set_cmd(0.1, 0.0)
        sim.step()
    odom_before = sim.odom.pose
    moved = sim.true_pose
    assert moved[0] > start[0] + 0.05
    target = (0.5, -0.5, -1.0)
    sim.teleport(*target)
    assert sim.true_pose == pytest.approx(target)           # ground truth follows
    assert sim.odom.pose == pytest.approx(odom_before)      # odometry does not
    # The next scan is cast from the new pose: the same as a robot started there.
    fresh = Simulator(tb3_world, SimConfig(start=target, **quiet),
                      LidarConfig(range_noise=False, sweep_skew=False))
    sim2 = Simulator(tb3_world, SimConfig(start=start, **quiet),
                     LidarConfig(range_noise=False, sweep_skew=False))
    sim2.teleport(*target)
    a = [s for _ in range(30) for s in fresh.step()]
    b = [s for _ in range(30) for s in sim2.step()]
    assert a and np.array_equal(a[0].ranges, b[0].ranges)
    assert sim2.odom.pose == pytest.approx((0.0, 0.0, 0.0))   # it saw no motion at all


def test_odometry_keeps_integrating_after_a_teleport(tb3_world):
    sim = Simulator(tb3_world, SimConfig(odom_noise_trans=0.0, odom_noise_rot=0.0, seed=1),
                    lidar=None)
    sim.teleport(0.5, -0.5, 0.0)
    ox, oy, oyaw = sim.odom.pose
    for _ in range(100):
        sim.set_cmd(0.1, 0.0)
        sim.step()
    # The odometry saw the drive after the jump (in its own frame), not the jump.
    assert math.hypot(sim.odom.pose[0] - ox, sim.odom.pose[1] - oy) == pytest.approx(
        math.hypot(sim.true_pose[0] - 0.5, sim.true_pose[1] + 0.5), abs=1e-6)
    assert math.hypot(sim.odom.pose[0] - ox, sim.odom.pose[1] - oy) > 0.05


def test_teleport_into_an_obstacle_is_refused(tb3_world):
    sim = Simulator(tb3_world, SimConfig(seed=1), lidar=None)
    before = sim.true_pose
    x, y, r = tb3_world.circles[0]
    with pytest.raises(ValueError, match="obstacle"):
        sim.teleport(x, y, 0.0)
    assert sim.true_pose == before
    with pytest.raises(ValueError, match="obstacle"):
        Simulator(tb3_world, SimConfig(start=(x, y, 0.0)), lidar=None)
