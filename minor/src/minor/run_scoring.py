"""Scoring a finished simulated run: files in, scores and a report out (no ROS)."""

import json
import os

from minor import evaluate as ev
from minor import map_io
from minor import report
from minor.trajectory import load_csv, save_csv, Trajectory


def ground_truth_map_path(world_path):
    """The map_server YAML shipped beside a world file (<name>_map.yaml)."""
    base, _ = os.path.splitext(world_path)
    return base + "_map.yaml"


def score_run(out_dir, est_csv, gt_csv, world_start, gt_map_yaml=None, map_yaml=None,
              title="minor run"):
    """Scores an estimated trajectory (map frame) and map against the ground truth
    (world frame). The map frame starts at the robot's true start pose, which is
    therefore the map-to-world transform. Writes scores.json and report.md."""
    est = load_csv(est_csv)
    gt = load_csv(gt_csv)
    est_map = map_io.load_map(map_yaml) if map_yaml and os.path.exists(map_yaml) else None
    gt_map = map_io.load_map(gt_map_yaml) if gt_map_yaml and os.path.exists(gt_map_yaml) else None
    scores = ev.evaluate(est, gt_traj=gt, est_map=est_map, gt_map=gt_map,
                         map_to_world=tuple(world_start))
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
