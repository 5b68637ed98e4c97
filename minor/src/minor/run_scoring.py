"""Scoring a finished simulated run: files in, scores and a report out (no ROS)."""

import json
import os

from minor import map_io
from minor import report
from minor.map_metrics import map_quality
from minor.scores import evaluate
from minor.trajectory import load_csv, save_csv, Trajectory
from minor.trajectory_metrics import map_to_world_from_truth


def score_run(out_dir, est_csv, gt_csv, world_start, gt_map_yaml=None, map_yaml=None,
              title="minor run"):
    """Scores an estimated trajectory (map frame) and map against the ground truth
    (world frame); the unaligned scores use the true pose at the first scan as the
    map-to-world transform (the world's start pose if the ground truth has no pose
    then). Writes scores.json and report.md."""
    est = load_csv(est_csv)
    gt = load_csv(gt_csv)
    # The recorder may start a little after the first scan: then the true pose at the
    # first estimated stamp it has (map_to_world_from_truth).
    found = map_to_world_from_truth(est, gt)
    world_start = tuple(found[0]) if found is not None else tuple(world_start)
    est_map = map_io.load_map(map_yaml) if map_yaml and os.path.exists(map_yaml) else None
    gt_map = map_io.load_map(gt_map_yaml) if gt_map_yaml and os.path.exists(gt_map_yaml) else None
    scores = evaluate(est, gt_traj=gt, est_map=est_map, gt_map=gt_map,
                      map_to_world=tuple(world_start))
    if est_map is not None and gt_map is not None and "ate" in scores:
        # The map is compared in the frame that best fits the whole trajectory
        # (the ATE's SE(2) alignment), not through the single first pose.
        aligned = tuple(scores["ate"]["alignment"])
        scores["map"] = map_quality(est_map, gt_map, aligned)
        scores["map"]["map_to_world"] = [float(v) for v in aligned]
    with open(os.path.join(out_dir, "scores.json"), "w") as f:
        json.dump(scores, f, indent=2, default=float)
    report.write_report(out_dir, est, gt, est_map, gt_map, scores,
                        map_to_world=tuple(world_start), title=title)
    return scores


def save_stamped(path, rows):
    """rows of (t, x, y, theta) to a CSV trajectory."""
    rows = sorted(rows)
    save_csv(path, Trajectory.from_arrays([r[0] for r in rows], [r[1] for r in rows],
                                          [r[2] for r in rows], [r[3] for r in rows]))
