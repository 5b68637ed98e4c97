"""Scores for a SLAM run: trajectory errors, map quality, Kuemmerle relations.

Pure numpy (no ROS), so it runs on bag-processor output, in tests and in CI.
Conventions: SI units everywhere except rotational *errors*, which are given in
degrees (keys end in ``_deg``) because that is how they are compared with the
literature. The estimate lives in the SLAM ``map`` frame; ``map_to_world`` is
the pose (x, y, yaw) of that frame in the world (for the simulator: the
robot's true start pose).
"""

import argparse
import json
import math
import os
import sys
from dataclasses import dataclass

import numpy as np

from minor.trajectory import (associate, load_trajectory,
                              nearest_indices, se2_compose, se2_relative,
                              transform_points, wrap_angle)

OCC_THRESHOLD = 65   # occupancy >= this counts as occupied (map_saver's 0.65)
FREE_THRESHOLD = 19  # 0 <= occupancy <= this counts as free (map_saver's 0.196)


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


# --- map quality -----------------------------------------------------------

def _origin_pose(origin):
    o = tuple(origin) + (0.0,) * (3 - len(origin))
    return np.array(o[:3], dtype=float)


def _cell_centres_world(occ_shape, resolution, origin_pose):
    """World (x, y) of every cell centre, shape (rows, cols, 2)."""
    rows, cols = occ_shape
    cx = (np.arange(cols) + 0.5) * resolution
    cy = (np.arange(rows) + 0.5) * resolution
    gx, gy = np.meshgrid(cx, cy)
    pts = transform_points(origin_pose, np.column_stack([gx.ravel(), gy.ravel()]))
    return pts.reshape(rows, cols, 2)


def _world_to_cell(xy, resolution, origin_pose):
    """(row, col) integer indices of world points in a (possibly rotated) grid."""
    inv = se2_relative(origin_pose, np.zeros(3))
    local = transform_points(inv, xy)
    col = np.floor(local[:, 0] / resolution).astype(np.int64)
    row = np.floor(local[:, 1] / resolution).astype(np.int64)
    return row, col


def resample_to_grid(est_map, gt_map, map_to_world=None,
                     occ_threshold=OCC_THRESHOLD):
    """The estimated map on the GT grid, by world coordinates.

    Each GT cell takes the estimate's value at its centre (nearest cell, -1
    outside the estimate); then every occupied estimate cell marks the GT
    cell its centre falls into as occupied, so thin walls survive when the
    estimate is finer than the GT. Returns (grid int8, n_outside) where
    n_outside counts distinct GT-resolution cells outside the GT grid that
    hold occupied estimate cells (false positives the grid cannot show).
    """
    est_origin = se2_compose(np.zeros(3) if map_to_world is None
                             else np.asarray(map_to_world, float),
                             _origin_pose(est_map.origin))
    gt_origin = _origin_pose(gt_map.origin)
    rows, cols = gt_map.occupancy.shape
    erows, ecols = est_map.occupancy.shape
    centres = _cell_centres_world((rows, cols), gt_map.resolution, gt_origin)
    r, c = _world_to_cell(centres.reshape(-1, 2), est_map.resolution, est_origin)
    inside = (r >= 0) & (r < erows) & (c >= 0) & (c < ecols)
    grid = np.full(rows * cols, -1, dtype=np.int16)
    grid[inside] = est_map.occupancy[r[inside], c[inside]]
    grid = grid.reshape(rows, cols)

    er, ec = np.nonzero(est_map.occupancy >= occ_threshold)
    n_outside = 0
    if len(er):
        pts = transform_points(est_origin, np.column_stack(
            [(ec + 0.5) * est_map.resolution, (er + 0.5) * est_map.resolution]))
        gr, gc = _world_to_cell(pts, gt_map.resolution, gt_origin)
        ok = (gr >= 0) & (gr < rows) & (gc >= 0) & (gc < cols)
        grid[gr[ok], gc[ok]] = 100
        if np.any(~ok):
            n_outside = len(np.unique(np.column_stack([gr[~ok], gc[~ok]]), axis=0))
    return grid.astype(np.int8), int(n_outside)


def dilate(mask, radius=1):
    """Binary dilation with a (2r+1)^2 square (8-neighbourhood for r = 1)."""
    mask = np.asarray(mask, dtype=bool)
    if radius <= 0:
        return mask.copy()
    rows, cols = mask.shape
    padded = np.pad(mask, radius)
    out = np.zeros_like(mask)
    for dr in range(2 * radius + 1):
        for dc in range(2 * radius + 1):
            out |= padded[dr:dr + rows, dc:dc + cols]
    return out


def map_quality(est_map, gt_map, map_to_world=None, tolerance_cells=1,
                occ_threshold=OCC_THRESHOLD, free_threshold=FREE_THRESHOLD):
    """Occupied-cell precision/recall/F1 with a cell tolerance, free-space
    agreement and coverage, all on the GT grid.

    precision: share of predicted occupied cells with a GT occupied cell
    within ``tolerance_cells`` (8-neighbourhood); recall: share of the GT
    occupied cells the run saw (an observed estimate cell within the
    tolerance: a surface the laser never faced cannot be mapped) with a
    predicted one within the tolerance; recall_all: the same over every GT
    occupied cell, and wall_coverage the share seen. free_agreement: share of
    the GT free cells the estimate has observed that it marks free;
    free_coverage: share of GT free cells the estimate has observed.
    """
    est = resample_to_grid(est_map, gt_map, map_to_world, occ_threshold)
    grid, n_outside = est
    gt = gt_map.occupancy
    gt_occ = gt >= occ_threshold
    gt_free = (gt >= 0) & (gt <= free_threshold)
    pred_occ = grid >= occ_threshold
    pred_free = (grid >= 0) & (grid <= free_threshold)
    observed = grid >= 0

    n_pred = int(pred_occ.sum()) + n_outside
    n_gt_all = int(gt_occ.sum())
    seen = gt_occ & dilate(observed, tolerance_cells)
    n_gt = int(seen.sum())
    tp_pred = int((pred_occ & dilate(gt_occ, tolerance_cells)).sum())
    hit = gt_occ & dilate(pred_occ, tolerance_cells)
    tp_gt = int((hit & seen).sum())
    precision = tp_pred / n_pred if n_pred else 0.0
    recall = tp_gt / n_gt if n_gt else 0.0
    recall_all = int(hit.sum()) / n_gt_all if n_gt_all else 0.0
    f1 = 2 * precision * recall / (precision + recall) if precision + recall else 0.0
    n_free = int(gt_free.sum())
    n_free_obs = int((gt_free & observed).sum())
    n_free_ok = int((gt_free & pred_free).sum())
    return {"precision": float(precision), "recall": float(recall),
            "f1": float(f1), "tolerance_cells": int(tolerance_cells),
            "n_pred_occupied": n_pred, "n_pred_outside_gt": n_outside,
            "n_gt_occupied": n_gt_all, "n_gt_occupied_seen": n_gt,
            "recall_all": float(recall_all),
            "wall_coverage": float(n_gt / n_gt_all) if n_gt_all else 0.0,
            "free_agreement": float(n_free_ok / n_free_obs) if n_free_obs else 0.0,
            "free_coverage": float(n_free_obs / n_free) if n_free else 0.0,
            "gt_resolution_m": float(gt_map.resolution),
            "est_resolution_m": float(est_map.resolution)}


# --- Kuemmerle et al. 2009 relation metric ----------------------------------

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
    return res


# --- everything together ---------------------------------------------------

def evaluate(est_traj, gt_traj=None, est_map=None, gt_map=None,
             map_to_world=None, relations=None, assoc="interpolate",
             max_dt=0.02, max_gap=0.5, segment_length=1.0,
             relations_max_dt=1e-3, tolerance_cells=1):
    """All applicable scores as a nested dict (sections: ate, ate_unaligned,
    rpe, map, relations); sections whose inputs are missing are left out."""
    scores = {"n_est_poses": int(len(est_traj))}
    if gt_traj is not None:
        t, est, gt = associate(est_traj, gt_traj, method=assoc, max_dt=max_dt,
                               max_gap=max_gap)
        scores["association"] = {"method": assoc, "n_matched": int(len(t)),
                                 "n_est": int(len(est_traj))}
        scores["ate"] = ate_aligned(est, gt)
        scores["ate_unaligned"] = ate_unaligned(est, gt, map_to_world)
        scores["rpe"] = rpe_per_metre(est, gt, segment_length)
        scores["gt_path_length_m"] = gt_traj.path_length()
    if est_map is not None and gt_map is not None:
        scores["map"] = map_quality(est_map, gt_map, map_to_world,
                                    tolerance_cells=tolerance_cells)
    if relations is not None:
        scores["relations"] = relations_error(est_traj, relations,
                                              relations_max_dt)
    return scores


_LABELS = [
    ("ate", "ATE, SE(2)-aligned", [("rmse_m", "RMSE", "m"), ("max_m", "max", "m"),
                                   ("heading_rmse_deg", "heading RMSE", "deg"),
                                   ("n", "poses", "")]),
    ("ate_unaligned", "ATE, unaligned", [("rmse_m", "RMSE", "m"),
                                         ("max_m", "max", "m"),
                                         ("heading_rmse_deg", "heading RMSE", "deg"),
                                         ("anchor", "anchor", "")]),
    ("rpe", "RPE per metre", [("trans_mean_m_per_m", "translation mean", "m/m"),
                              ("rot_mean_deg_per_m", "rotation mean", "deg/m"),
                              ("n_segments", "segments", "")]),
    ("map", "Map vs ground truth", [("precision", "precision", ""),
                                    ("recall", "recall", ""), ("f1", "F1", ""),
                                    ("free_agreement", "free agreement", ""),
                                    ("free_coverage", "free coverage", "")]),
    ("relations", "Kuemmerle relations", [
        ("trans_mean_m", "translation mean", "m"),
        ("trans_std_m", "translation std", "m"),
        ("trans_sq_mean_m2", "translation^2 mean", "m^2"),
        ("trans_sq_std_m2", "translation^2 std", "m^2"),
        ("rot_mean_deg", "rotation mean", "deg"),
        ("rot_std_deg", "rotation std", "deg"),
        ("rot_sq_mean_deg2", "rotation^2 mean", "deg^2"),
        ("rot_sq_std_deg2", "rotation^2 std", "deg^2"),
        ("n_used", "relations used", ""), ("n_unmatched", "unmatched", "")]),
]


def score_rows(scores):
    """(section, metric, value text, unit) rows for tables."""
    rows = []
    for key, title, fields in _LABELS:
        sec = scores.get(key)
        if not sec:
            continue
        for fkey, label, unit in fields:
            if fkey not in sec:
                continue
            v = sec[fkey]
            text = ("%.4f" % v) if isinstance(v, float) else str(v)
            rows.append((title, label, text, unit))
    return rows


def format_scores(scores):
    """Plain-text table of the main scores."""
    rows = score_rows(scores)
    if not rows:
        return "(no scores: give --gt, --map/--gt-map or --relations)"
    w0 = max(len(r[0]) for r in rows)
    w1 = max(len(r[1]) for r in rows)
    w2 = max(len(r[2]) for r in rows)
    lines, last = [], None
    for sec, label, text, unit in rows:
        lines.append("%-*s  %-*s  %*s %s" % (w0, sec if sec != last else "", w1,
                                             label, w2, text, unit))
        last = sec
    return "\n".join(lines)


def build_parser():
    p = argparse.ArgumentParser(
        prog="evaluate", description="Score a SLAM run: ATE/RPE against ground "
        "truth, map precision/recall/F1, Kuemmerle et al. 2009 relations.")
    p.add_argument("--traj", required=True,
                   help="estimated trajectory (CSV t,x,y,theta or TUM), map frame")
    p.add_argument("--traj-format", choices=["auto", "csv", "tum"], default="auto")
    p.add_argument("--gt", help="ground-truth trajectory (CSV or TUM), world frame")
    p.add_argument("--assoc", choices=["interpolate", "nearest"],
                   default="interpolate",
                   help="ground truth interpolated at estimate stamps (default) "
                   "or nearest stamp within --max-dt")
    p.add_argument("--max-dt", type=float, default=0.02,
                   help="nearest-stamp tolerance, s (default 0.02)")
    p.add_argument("--max-gap", type=float, default=0.5,
                   help="longest ground-truth gap to interpolate over, s")
    p.add_argument("--segment", type=float, default=1.0,
                   help="RPE segment length of true travel, m (default 1)")
    p.add_argument("--map", help="estimated map YAML (map frame)")
    p.add_argument("--gt-map", help="ground-truth map YAML (world frame)")
    p.add_argument("--map-to-world", type=float, nargs=3, metavar=("X", "Y", "YAW"),
                   help="pose of the map frame in the world (m, m, rad); used for "
                   "the map and the unaligned ATE")
    p.add_argument("--tolerance-cells", type=int, default=1)
    p.add_argument("--relations", help="Kuemmerle .relations file")
    p.add_argument("--relations-max-dt", type=float, default=1e-3,
                   help="stamp matching tolerance for relations, s (default 0.001)")
    p.add_argument("--json", help="write the scores as JSON here")
    p.add_argument("--report", metavar="DIR",
                   help="also write report.md and figures into DIR")
    p.add_argument("--title", default="Run report")
    return p


def main(argv=None):
    args = build_parser().parse_args(argv)
    if bool(args.map) != bool(args.gt_map):
        print("evaluate: --map and --gt-map go together", file=sys.stderr)
        return 2
    est = load_trajectory(args.traj, args.traj_format)
    gt = load_trajectory(args.gt) if args.gt else None
    est_map = gt_map = None
    if args.map:
        from minor.map_io import load_map
        est_map, gt_map = load_map(args.map), load_map(args.gt_map)
    rel = load_relations(args.relations) if args.relations else None
    scores = evaluate(est, gt, est_map, gt_map, args.map_to_world, rel,
                      assoc=args.assoc, max_dt=args.max_dt, max_gap=args.max_gap,
                      segment_length=args.segment,
                      relations_max_dt=args.relations_max_dt,
                      tolerance_cells=args.tolerance_cells)
    print(format_scores(scores))
    if args.json:
        d = os.path.dirname(os.path.abspath(args.json))
        os.makedirs(d, exist_ok=True)
        with open(args.json, "w") as f:
            json.dump(scores, f, indent=2, sort_keys=True)
    if args.report:
        from minor.report import write_report
        path = write_report(args.report, est, gt, est_map, gt_map, scores,
                            args.map_to_world, args.title)
        print("report: %s" % path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
