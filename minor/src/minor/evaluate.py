"""The ``evaluate`` command line: scores a SLAM run from its files.

Pure numpy (no ROS), so it runs on bag-processor output, in tests and in CI.
The metrics are in minor.trajectory_metrics, minor.map_metrics and
minor.relations; minor.scores combines them.
"""

import argparse
import json
import os
import sys

from minor.map_io import load_map
from minor.relations import load_relations
from minor.scores import evaluate, format_scores
from minor.trajectory import load_trajectory
from minor.trajectory_metrics import map_to_world_from_truth


def build_parser():
    p = argparse.ArgumentParser(
        prog="evaluate", description="Score a SLAM run: ATE/RPE against ground "
        "truth, map precision/recall/F1, Kuemmerle et al. 2009 relations.",
        formatter_class=argparse.RawDescriptionHelpFormatter, epilog="""\
examples:
  evaluate --traj out/trajectory.csv --gt ground_truth.csv \\
           [--map out/map.yaml --gt-map minor/worlds/room_map.yaml]
  evaluate --map out/map.yaml --gt-map minor/worlds/room_map.yaml --map-to-world X Y YAW
  evaluate --traj out/trajectory.csv --relations aces.relations""")
    p.add_argument("--traj",
                   help="estimated trajectory (CSV t,x,y,theta or TUM), map frame; "
                   "needed by --gt and --relations, not by map-only scoring")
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
                   help="world pose of the map frame (m, m, rad), used for the map "
                   "and the unaligned ATE: the robot's base pose at the FIRST "
                   "PROCESSED scan (the trajectory's first stamp), not the world's "
                   "start pose, which the robot may have left before SLAM took its "
                   "first scan. Default with --traj and --gt: the ground truth at "
                   "the trajectory's first stamp; else the identity (the map "
                   "frame is the world frame)")
    p.add_argument("--tolerance-cells", type=int, default=1)
    p.add_argument("--relations", help="Kuemmerle .relations file")
    p.add_argument("--relations-max-dt", type=float, default=1e-3,
                   help="stamp matching tolerance for relations, s (default 0.001)")
    p.add_argument("--json", help="write the scores as JSON here")
    p.add_argument("--report", metavar="DIR",
                   help="also write report.md and figures into DIR")
    p.add_argument("--title", default="Run report")
    return p


def _map_to_world(args, est, gt):
    """(pose, source): --map-to-world if given, else the ground truth at the
    trajectory's first stamp, so that nobody has to know which pose the map
    frame is (see map_to_world_from_truth); (None, None) if neither."""
    if args.map_to_world is not None:
        return list(args.map_to_world), "--map-to-world"
    found = map_to_world_from_truth(est, gt) if est is not None and gt is not None else None
    if found is None:
        return None, None
    pose, t = found
    which = ("the trajectory's first stamp" if t == est.t[0]
             else "the first trajectory stamp it covers")
    return [float(v) for v in pose], "the ground truth at t = %.3f s, %s" % (t, which)


def main(argv=None):
    args = build_parser().parse_args(argv)
    if bool(args.map) != bool(args.gt_map):
        print("evaluate: --map and --gt-map go together", file=sys.stderr)
        return 2
    if not args.traj and (args.gt or args.relations):
        print("evaluate: --gt and --relations score a trajectory: give --traj",
              file=sys.stderr)
        return 2
    if not args.traj and not args.map:
        print("evaluate: nothing to score: give --traj (with --gt or --relations) "
              "or --map and --gt-map", file=sys.stderr)
        return 2
    est = load_trajectory(args.traj, args.traj_format) if args.traj else None
    gt = load_trajectory(args.gt) if args.gt else None
    est_map = gt_map = None
    if args.map:
        est_map, gt_map = load_map(args.map), load_map(args.gt_map)
    rel = load_relations(args.relations) if args.relations else None
    map_to_world, source = _map_to_world(args, est, gt)
    if source:
        print("map to world: x %.3f m, y %.3f m, yaw %.3f rad (%s)"
              % (tuple(map_to_world) + (source,)))
    elif est_map is not None:
        print("map to world: not given, so the map frame is taken as the world frame")
    scores = evaluate(est, gt, est_map, gt_map, map_to_world, rel,
                      assoc=args.assoc, max_dt=args.max_dt, max_gap=args.max_gap,
                      segment_length=args.segment,
                      relations_max_dt=args.relations_max_dt,
                      tolerance_cells=args.tolerance_cells)
    if source:
        scores["map_to_world"] = {"pose": [float(v) for v in map_to_world],
                                  "source": source}
    print(format_scores(scores))
    if args.json:
        d = os.path.dirname(os.path.abspath(args.json))
        os.makedirs(d, exist_ok=True)
        with open(args.json, "w") as f:
            json.dump(scores, f, indent=2, sort_keys=True)
    if args.report:
        from minor.report import write_report   # matplotlib: only when asked for
        path = write_report(args.report, est, gt, est_map, gt_map, scores,
                            map_to_world, args.title)
        print("report: %s" % path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
