"""The localization benchmark's scoring, without ROS: pose distances at equal
stamps, the rigid alignment, and the bars."""
import numpy as np

from minor import localize_benchmark as lb
from minor.trajectory import Trajectory


def _path(n=50):
    t = np.arange(n) * 0.1
    return Trajectory(t, np.column_stack([np.cos(t), np.sin(2 * t), t]))


def test_pose_errors_pair_equal_stamps_only():
    ref = _path()
    loc = Trajectory(ref.t[10:] + 0.0, ref.poses[10:] + [0.03, 0.04, 0.0])
    d, a = lb.pose_errors(loc, ref)
    assert len(d) == len(ref) - 10
    assert np.allclose(d, 0.05)
    assert np.allclose(a, 0.0)


def test_rigid_fit_undoes_a_turn_and_a_shift():
    ref = _path()
    c, s = np.cos(0.3), np.sin(0.3)
    xy = ref.xy @ np.array([[c, -s], [s, c]]).T + [1.0, -2.0]
    loc = Trajectory(ref.t, np.column_stack([xy, ref.theta]))
    assert np.max(lb.aligned_distances(loc, ref)) < 1e-9
    d, _ = lb.pose_errors(loc, ref)
    assert np.min(d) > 0.5  # unaligned, the same poses are far apart


def test_verdicts_follow_the_bars():
    good = {"localized_s": 2.0, "median_m": 0.02, "p95_m": 0.05, "kuemmerle_loc_m": 0.038,
            "kuemmerle_map_m": 0.036, "rtf": 400.0}
    assert all(lb.verdicts(good).values())
    slow = dict(good, localized_s=20.0, kuemmerle_loc_m=0.05)
    v = lb.verdicts(slow)
    assert not v["localized_s"] and not v["kuemmerle"] and v["median_m"]
