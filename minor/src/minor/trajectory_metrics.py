"""Trajectory scores: absolute trajectory error (after an SE(2) alignment and
unaligned), relative pose error per metre travelled.

Pure numpy (no ROS). SI units, except rotational *errors*, which are in degrees
(keys end in ``_deg``) as the literature gives them. The estimate lives in the
SLAM ``map`` frame; ``map_to_world`` is the pose (x, y, yaw) of that frame in
the world: the robot's true base pose at the first processed scan, which is not
the world's start pose when the robot moved before SLAM took its first scan
(see map_to_world_from_truth).
"""

import math

import numpy as np

from minor.trajectory import (interpolate, se2_compose, se2_inverse, se2_relative,
                              wrap_angle)


# --- absolute trajectory error ---------------------------------------------

def align_se2(src_xy, dst_xy):
    """Rigid 2D transform (x, y, yaw) minimising sum |T*src - dst|^2.

    Closed-form Horn/Umeyama solution without scale: SLAM maps have a metric
    scale from the laser, so a scale factor would only hide errors.
    """
    src = np.asarray(src_xy, dtype=float).reshape(-1, 2)
    dst = np.asarray(dst_xy, dtype=float).reshape(-1, 2)
    if len(src) == 0:
        return np.zeros(3)
    mu_s, mu_d = src.mean(axis=0), dst.mean(axis=0)
    a, b = src - mu_s, dst - mu_d
    yaw = math.atan2(np.sum(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]),
                     np.sum(a[:, 0] * b[:, 0] + a[:, 1] * b[:, 1]))
    c, s = math.cos(yaw), math.sin(yaw)
    t = mu_d - np.array([c * mu_s[0] - s * mu_s[1], s * mu_s[0] + c * mu_s[1]])
    return np.array([t[0], t[1], yaw])


def _error_stats(pos_err, head_err):
    n = len(pos_err)
    if n == 0:
        return {"n": 0}
    head_deg = np.degrees(np.abs(head_err))
    return {"n": int(n),
            "rmse_m": float(np.sqrt(np.mean(pos_err ** 2))),
            "mean_m": float(np.mean(pos_err)),
            "median_m": float(np.median(pos_err)),
            "max_m": float(np.max(pos_err)),
            "heading_rmse_deg": float(np.sqrt(np.mean(head_deg ** 2))),
            "heading_max_deg": float(np.max(head_deg))}


def pose_errors(est_poses, gt_poses, transform=(0.0, 0.0, 0.0)):
    """Per-pose position error (m) and signed heading error (rad) of
    ``transform * est`` against ``gt``."""
    est = se2_compose(np.asarray(transform, float)[None, :],
                      np.asarray(est_poses, float).reshape(-1, 3))
    gt = np.asarray(gt_poses, float).reshape(-1, 3)
    pos = np.hypot(est[:, 0] - gt[:, 0], est[:, 1] - gt[:, 1])
    return pos, wrap_angle(est[:, 2] - gt[:, 2])


def ate_aligned(est_poses, gt_poses):
    """ATE after the least-squares SE(2) alignment of est positions onto gt."""
    est = np.asarray(est_poses, float).reshape(-1, 3)
    gt = np.asarray(gt_poses, float).reshape(-1, 3)
    T = align_se2(est[:, :2], gt[:, :2])
    stats = _error_stats(*pose_errors(est, gt, T))
    stats["alignment"] = [float(v) for v in T]
    return stats


def unaligned_transform(est_poses, gt_poses, map_to_world=None):
    """Map-to-world transform used for the unaligned ATE.

    The given ``map_to_world`` if any; otherwise the map frame is anchored so
    that the first estimated pose coincides with the first true pose (which is
    the identity when both trajectories are already in the same frame).
    """
    if map_to_world is not None:
        return np.asarray(map_to_world, dtype=float)
    est = np.asarray(est_poses, float).reshape(-1, 3)
    gt = np.asarray(gt_poses, float).reshape(-1, 3)
    if len(est) == 0:
        return np.zeros(3)
    return se2_compose(gt[0], se2_relative(est[0], np.zeros(3)))


def map_to_world_from_truth(est, gt):
    """The world pose of the map frame, read off the ground truth.

    The map frame is the robot's base pose at the first processed scan, the
    first stamp of ``est`` (a Trajectory in the map frame, its first pose the
    identity), so it is the true pose then: gt(t) * inv(est(t)). If the ground
    truth (a Trajectory, world frame) starts later, t is the first estimated
    stamp it covers. Returns (pose, t), or None if it covers none.
    """
    poses, valid = interpolate(gt, est.t)
    if not valid.any():
        return None
    i = int(np.argmax(valid))
    return se2_compose(poses[i], se2_inverse(est.poses[i])), float(est.t[i])


def ate_unaligned(est_poses, gt_poses, map_to_world=None):
    """ATE without fitting: the map frame is put where the run started."""
    T = unaligned_transform(est_poses, gt_poses, map_to_world)
    stats = _error_stats(*pose_errors(est_poses, gt_poses, T))
    stats["anchor"] = "map_to_world" if map_to_world is not None else "first_pose"
    stats["alignment"] = [float(v) for v in T]
    return stats


# --- relative pose error ---------------------------------------------------

def rpe_per_metre(est_poses, gt_poses, segment_length=1.0):
    """Drift per metre of true travel.

    Every matched pose i starts a segment ending at the first pose j whose
    true travelled distance from i is at least ``segment_length``. The error
    of a segment is inv(gt_rel) * est_rel; its translation norm and |yaw| are
    divided by the true segment length and averaged. Frame-independent, so no
    alignment is needed.
    """
    est = np.asarray(est_poses, float).reshape(-1, 3)
    gt = np.asarray(gt_poses, float).reshape(-1, 3)
    empty = {"n_segments": 0, "segment_length_m": float(segment_length)}
    if len(gt) < 2:
        return empty
    dist = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(gt[:, :2], axis=0).T))])
    # A small slack so that sampled distances like 0.1 * 10 reach 1.0.
    j = np.searchsorted(dist, dist + segment_length - 1e-9, side="left")
    i = np.nonzero(j < len(gt))[0]
    if len(i) == 0:
        return empty
    j = j[i]
    length = dist[j] - dist[i]
    err = se2_relative(se2_relative(gt[i], gt[j]), se2_relative(est[i], est[j]))
    trans = np.hypot(err[:, 0], err[:, 1]) / length
    rot = np.degrees(np.abs(err[:, 2])) / length
    return {"n_segments": int(len(i)),
            "segment_length_m": float(segment_length),
            "trans_mean_m_per_m": float(np.mean(trans)),
            "trans_rmse_m_per_m": float(np.sqrt(np.mean(trans ** 2))),
            "trans_max_m_per_m": float(np.max(trans)),
            "rot_mean_deg_per_m": float(np.mean(rot)),
            "rot_max_deg_per_m": float(np.max(rot))}
