"""Trajectory files, SE(2) helpers and time association."""

from types import SimpleNamespace

import numpy as np
import pytest

from minor.trajectory import (CSV_HEADER, Trajectory, associate, interpolate,
                              load_csv, load_gt_csv, load_trajectory, load_tum,
                              nearest_indices, quaternion_yaw, save_csv, save_tum,
                              se2_compose, se2_inverse, se2_relative,
                              transform_points, wrap_angle, yaw_of)


def _traj(n=50, seed=0):
    rng = np.random.default_rng(seed)
    t = np.arange(n) * 0.1 + 100.0
    poses = np.column_stack([np.cumsum(rng.normal(0, 0.1, n)),
                             np.cumsum(rng.normal(0, 0.1, n)),
                             wrap_angle(np.cumsum(rng.normal(0, 0.5, n)))])
    return Trajectory(t, poses)


def test_wrap_angle_range_and_values():
    a = np.array([0.0, np.pi / 2, 3 * np.pi / 2, -3 * np.pi / 2, 7.0, -7.0])
    w = wrap_angle(a)
    assert np.all(w >= -np.pi) and np.all(w < np.pi)
    np.testing.assert_allclose(np.cos(w), np.cos(a), atol=1e-12)
    np.testing.assert_allclose(np.sin(w), np.sin(a), atol=1e-12)
    assert w[2] == pytest.approx(-np.pi / 2)


def test_se2_inverse_and_compose():
    rng = np.random.default_rng(1)
    a = rng.uniform(-3, 3, (20, 3))
    b = rng.uniform(-3, 3, (20, 3))
    np.testing.assert_allclose(se2_compose(se2_inverse(a), a), 0, atol=1e-12)
    np.testing.assert_allclose(se2_compose(a, se2_relative(a, b)), b, atol=1e-12)
    # A known case: 1 m ahead of a robot facing +y at (1, 0) is (1, 1).
    np.testing.assert_allclose(se2_compose([1, 0, np.pi / 2], [1, 0, 0]),
                               [1, 1, np.pi / 2], atol=1e-12)
    np.testing.assert_allclose(transform_points([1, 0, np.pi / 2], [[1, 0]]),
                               [[1, 1]], atol=1e-12)


def test_trajectory_sorts_and_wraps():
    tr = Trajectory([2.0, 1.0, 3.0], [[2, 0, 0], [1, 0, 4.0], [3, 0, 0]])
    np.testing.assert_array_equal(tr.t, [1, 2, 3])
    np.testing.assert_array_equal(tr.x, [1, 2, 3])
    assert tr.theta[0] == pytest.approx(4.0 - 2 * np.pi)
    assert tr.path_length() == pytest.approx(2.0)
    with pytest.raises(ValueError):
        Trajectory([1.0, 2.0], [[0, 0, 0]])


def test_csv_round_trip_with_header(tmp_path):
    tr = _traj()
    path = tmp_path / "est.csv"
    save_csv(str(path), tr)
    assert path.read_text().splitlines()[0] == CSV_HEADER
    back = load_csv(str(path))
    np.testing.assert_allclose(back.t, tr.t, atol=1e-9)
    np.testing.assert_allclose(back.poses, tr.poses, atol=2e-6)


def test_gt_csv_by_header_name(tmp_path):
    path = tmp_path / "gt.csv"
    path.write_text("x,theta,vx,t,y\n1.0,0.5,9,10.0,2.0\n3.0,-0.5,9,9.0,4.0\n")
    tr = load_gt_csv(str(path))
    np.testing.assert_array_equal(tr.t, [9.0, 10.0])
    np.testing.assert_allclose(tr.poses, [[3, 4, -0.5], [1, 2, 0.5]])
    path.write_text("t,x,y,yaw\n1,2,3,0.25\n")
    assert load_csv(str(path)).theta[0] == pytest.approx(0.25)
    path.write_text("t,x,z\n1,2,3\n")
    with pytest.raises(ValueError):
        load_csv(str(path))


def test_tum_round_trip_and_yaw(tmp_path):
    tr = _traj(seed=3)
    path = tmp_path / "est.tum"
    save_tum(str(path), tr)
    fields = path.read_text().splitlines()[0].split()
    assert len(fields) == 8
    back = load_tum(str(path))
    np.testing.assert_allclose(back.poses[:, :2], tr.poses[:, :2], atol=2e-6)
    np.testing.assert_allclose(wrap_angle(back.theta - tr.theta), 0, atol=1e-8)
    # Hand-written quaternion for yaw = 90 deg.
    path.write_text("# comment\n5.0 1 2 0 0 0 %.12f %.12f\n"
                    % (np.sin(np.pi / 4), np.cos(np.pi / 4)))
    one = load_tum(str(path))
    assert one.theta[0] == pytest.approx(np.pi / 2)
    assert one.t[0] == 5.0


def test_load_trajectory_detects_format(tmp_path):
    tr = _traj(n=5)
    save_csv(str(tmp_path / "a.txt"), tr)
    save_tum(str(tmp_path / "b.txt"), tr)
    for name in ("a.txt", "b.txt"):
        back = load_trajectory(str(tmp_path / name))
        np.testing.assert_allclose(back.poses[:, :2], tr.poses[:, :2], atol=2e-6)
    (tmp_path / "c.txt").write_text("1 2 3\n")
    with pytest.raises(ValueError):
        load_trajectory(str(tmp_path / "c.txt"))


def test_interpolate_linear_with_angle_wrap():
    tr = Trajectory([0.0, 1.0, 2.0, 10.0],
                    [[0, 0, 3.0], [2, 4, -3.0], [2, 4, 0], [2, 4, 0]])
    poses, valid = interpolate(tr, [0.5, 0.25, -0.1, 2.0, 5.0, 10.0], max_gap=1.5)
    np.testing.assert_array_equal(valid, [True, True, False, True, False, True])
    np.testing.assert_allclose(poses[0, :2], [1, 2])
    # Halfway from 3.0 to -3.0 the short way is through pi, not through 0.
    assert abs(wrap_angle(poses[0, 2] - np.pi)) < 1e-9
    assert poses[1, 2] == pytest.approx(3.0 + 0.25 * (2 * np.pi - 6.0))
    assert np.all(np.isnan(poses[2]))
    np.testing.assert_allclose(poses[5], [2, 4, 0])


def test_nearest_indices_tolerance():
    idx = nearest_indices([0.0, 1.0, 2.0], [0.004, 0.6, 1.996, 3.0, -0.01], 0.005)
    np.testing.assert_array_equal(idx, [0, -1, 2, -1, -1])
    assert nearest_indices([5.0], [5.0001], 0.001).tolist() == [0]
    assert nearest_indices([], [1.0], 1.0).tolist() == [-1]


def test_associate_methods():
    gt = Trajectory(np.arange(0, 10.01, 0.01),
                    np.column_stack([np.arange(0, 10.01, 0.01),
                                     np.zeros(1001), np.zeros(1001)]))
    est = Trajectory([0.505, 3.0, 11.0], [[0.5, 0, 0], [3, 0, 0], [11, 0, 0]])
    t, e, g = associate(est, gt)
    np.testing.assert_allclose(t, [0.505, 3.0])
    np.testing.assert_allclose(g[:, 0], [0.505, 3.0], atol=1e-9)
    t, e, g = associate(est, gt, method="nearest", max_dt=0.001)
    np.testing.assert_allclose(t, [3.0])
    with pytest.raises(ValueError):
        associate(est, gt, method="bogus")


def test_yaw_of_quaternion():
    for yaw in (0.0, 0.7, -2.5, 3.0):
        q = SimpleNamespace(x=0.0, y=0.0, z=np.sin(yaw / 2), w=np.cos(yaw / 2))
        assert yaw_of(q) == pytest.approx(yaw)
        assert isinstance(yaw_of(q), float)
        # -q is the same rotation
        assert quaternion_yaw(-q.x, -q.y, -q.z, -q.w) == pytest.approx(yaw)
    # Yaw 0.5 then roll 0.2 about the turned x axis: the heading stays 0.5.
    yaw, roll = 0.5, 0.2
    q = (np.sin(roll / 2) * np.cos(yaw / 2), np.sin(roll / 2) * np.sin(yaw / 2),
         np.cos(roll / 2) * np.sin(yaw / 2), np.cos(roll / 2) * np.cos(yaw / 2))
    assert quaternion_yaw(*q) == pytest.approx(yaw)
    many = np.array([0.1, -1.2, 2.9])
    np.testing.assert_allclose(quaternion_yaw(0 * many, 0 * many, np.sin(many / 2),
                                              np.cos(many / 2)), many)
