"""Noise statistics: LDS-01 range noise and wheel-odometry slip."""

import math

import numpy as np
import pytest

from minor.sim.lds01 import LDS01, LDS01Config, range_sigma
from minor.sim.robot import WheelOdometry

N = 4000   # samples: the std estimate's relative error is ~1/sqrt(2N) = 1.1 %


def test_range_sigma_follows_the_data_sheet():
    # +-15 mm below 0.5 m and +-5 % above, read as 2 sigma.
    assert range_sigma(0.3) == pytest.approx(0.0075)
    assert range_sigma(0.499) == pytest.approx(0.0075)
    assert range_sigma(2.0) == pytest.approx(0.05)
    assert range_sigma(3.5) == pytest.approx(0.0875)


@pytest.mark.parametrize("r", [0.3, 1.0, 2.0])
def test_range_noise_statistics(r):
    lid = LDS01(LDS01Config(range_noise=True), rng=np.random.default_rng(7))
    got = lid.measure(np.full(N, r)).astype(float)
    sigma = float(range_sigma(r))
    assert got.mean() == pytest.approx(r, abs=4 * sigma / math.sqrt(N))
    assert got.std() == pytest.approx(sigma, rel=0.06)
    # About 95 % within the data sheet's bound (2 sigma).
    assert 0.93 < np.mean(np.abs(got - r) <= 2 * sigma) < 0.97


def test_noisy_ranges_stay_inside_the_sensor_limits():
    lid = LDS01(LDS01Config(range_noise=True), rng=np.random.default_rng(1))
    got = lid.measure(np.concatenate([np.full(N, 0.125), np.full(N, 3.45)]))
    assert got.min() >= np.float32(0.12) and got.max() <= np.float32(3.5)
    assert (got == np.float32(0.12)).any() and (got == np.float32(3.5)).any()   # clipped


def test_range_noise_off_is_exact():
    lid = LDS01(LDS01Config(range_noise=False))
    r = np.linspace(0.2, 3.4, 50)
    assert np.array_equal(lid.measure(r), r.astype(np.float32))


def drive_odometry(trans, rot, steps, ds, dyaw, trials, seed=11):
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(trials):
        odo = WheelOdometry(trans, rot, rng=rng)
        for _ in range(steps):
            odo.update(ds, dyaw, 0.01)
        out.append(odo.pose)
    return np.array(out)


@pytest.mark.parametrize("steps,trials", [(100, 2000), (1000, 1000)])   # 1 m, two step sizes
def test_translation_slip_std_grows_with_sqrt_distance(steps, trials):
    poses = drive_odometry(0.03, 0.03, steps, 1.0 / steps, 0.0, trials)
    err = poses[:, 0] - 1.0
    assert abs(err.mean()) < 4 * 0.03 / math.sqrt(trials)
    assert err.std() == pytest.approx(0.03, rel=0.08)
    assert np.all(poses[:, 2] == 0.0)               # no turn, no rotation noise


def test_translation_slip_over_four_metres():
    poses = drive_odometry(0.03, 0.0, 200, 4.0 / 200, 0.0, 2000)
    assert (poses[:, 0] - 4.0).std() == pytest.approx(0.03 * 2.0, rel=0.08)


def test_rotation_slip_std():
    total = math.pi / 2
    poses = drive_odometry(0.03, 0.05, 100, 0.0, total / 100, 2000)
    err = poses[:, 2] - total
    assert err.std() == pytest.approx(0.05 * math.sqrt(total), rel=0.08)
    assert np.allclose(poses[:, :2], 0.0)           # turning in place does not translate


def test_zero_noise_is_exact_dead_reckoning():
    poses = drive_odometry(0.0, 0.0, 100, 0.01, 0.01, 3)
    # 100 steps of (0.01 m, 0.01 rad) is an arc of radius 1 through 1 rad.
    assert np.allclose(poses, [math.sin(1.0), 1 - math.cos(1.0), 1.0], atol=1e-12)
    assert np.ptp(poses, axis=0).max() == 0.0


def test_negative_noise_is_refused():
    with pytest.raises(ValueError):
        WheelOdometry(-0.01, 0.0)
