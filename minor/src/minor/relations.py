"""The relation-based metric of Kuemmerle et al. (2009): errors of the estimated
relative motion between pairs of stamps against ground-truth relations
(``.relations`` files). Frame-independent; pure numpy (no ROS).
"""

from dataclasses import dataclass

import numpy as np

from minor.trajectory import nearest_indices, se2_relative, wrap_angle


@dataclass
class Relations:
    """Ground-truth relations: pose at t2 in the frame of the pose at t1."""

    t1: np.ndarray    # (M,) s
    t2: np.ndarray    # (M,) s
    poses: np.ndarray  # (M, 3) x, y [m], yaw [rad]

    def __len__(self):
        return len(self.t1)


def load_relations(path):
    """Parse a ``.relations`` file: ``t1 t2 x y z roll pitch yaw`` per line.

    z, roll and pitch are zero in the 2D benchmark files and are dropped.
    """
    rows = []
    with open(path) as f:
        for lineno, line in enumerate(f, 1):
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            fields = line.split()
            if len(fields) != 8:
                raise ValueError("%s:%d: expected 8 fields, got %d"
                                 % (path, lineno, len(fields)))
            rows.append([float(v) for v in fields])
    arr = np.array(rows, dtype=float).reshape(-1, 8)
    return Relations(arr[:, 0], arr[:, 1], arr[:, [2, 3, 7]])


def relations_error(est, relations, max_dt=1e-3):
    """Kuemmerle et al. 2009 metric of ``est`` (a Trajectory) on ``relations``.

    Each relation's stamps are matched to the nearest estimated stamps within
    ``max_dt``; unmatched relations are counted and skipped. For a matched one
    the error is inv(true_rel) * inv(P1) * P2; the translational error is the
    norm of its translation, the rotational error |wrapped yaw| in degrees.
    Means and (population) standard deviations of both and of their squares.
    """
    i1 = nearest_indices(est.t, relations.t1, max_dt)
    i2 = nearest_indices(est.t, relations.t2, max_dt)
    ok = (i1 >= 0) & (i2 >= 0)
    res = {"n_relations": int(len(relations)), "n_used": int(ok.sum()),
           "n_unmatched": int((~ok).sum()), "max_dt_s": float(max_dt)}
    if not np.any(ok):
        return res
    est_rel = se2_relative(est.poses[i1[ok]], est.poses[i2[ok]])
    err = se2_relative(relations.poses[ok], est_rel)
    trans = np.hypot(err[:, 0], err[:, 1])
    rot = np.degrees(np.abs(wrap_angle(err[:, 2])))
    for name, v in (("trans", trans), ("rot", rot)):
        unit, sq_unit = ("m", "m2") if name == "trans" else ("deg", "deg2")
        res["%s_mean_%s" % (name, unit)] = float(np.mean(v))
        res["%s_std_%s" % (name, unit)] = float(np.std(v))
        res["%s_sq_mean_%s" % (name, sq_unit)] = float(np.mean(v ** 2))
        res["%s_sq_std_%s" % (name, sq_unit)] = float(np.std(v ** 2))
        res["%s_max_%s" % (name, unit)] = float(np.max(v))
    # Along-track scale: how far the estimate says the robot went between the
    # stamps of the relations shorter than 20 s, against how far it went.
    short = (relations.t2[ok] - relations.t1[ok]) < 20.0
    true_len = np.hypot(relations.poses[ok][short, 0], relations.poses[ok][short, 1])
    est_len = np.hypot(est_rel[short, 0], est_rel[short, 1])
    if true_len.sum() > 0:
        res["step_scale"] = float(est_len.sum() / true_len.sum())
    return res
