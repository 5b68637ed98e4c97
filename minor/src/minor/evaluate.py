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
from minor.map_metrics import map_quality
from minor.relations import load_relations
from minor.scores import evaluate, format_scores, headline
from minor.run_anchor import (FIRST_SCAN_KEY, GROUND_TRUTH_TOPIC, first_scan_stamp,
                              load_bag_truth)
from minor.trajectory import interpolate, load_trajectory
from minor.trajectory_metrics import map_to_world_from_truth


def build_parser():
    p = argparse.ArgumentParser(
        prog="evaluate", description="Score a SLAM run: ATE/RPE against ground "
        "truth, map precision/recall/F1, Kuemmerle et al. 2009 relations.",
        formatter_class=argparse.RawDescriptionHelpFormatter, epilog="""\
examples:
  evaluate --bag run.bag --map off/map.yaml --traj off/trajectory.csv \\
           --gt-map minor/worlds/turtlebot3_world_map.yaml
  evaluate --traj out/trajectory.csv --gt ground_truth.csv \\
           [--map out/map.yaml --gt-map minor/worlds/room_map.yaml]
  evaluate --map out/map.yaml --gt-map minor/worlds/room_map.yaml --map-to-world X Y YAW
  evaluate --traj out/trajectory.csv --relations aces.relations""")
    p.add_argument("--traj",
                   help="estimated trajectory (CSV t,x,y,theta or TUM), map frame; "
                   "needed by --gt and --relations, not by map-only scoring")
    p.add_argument("--traj-format", choices=["auto", "csv", "tum"], default="auto")
    p.add_argument("--gt", help="ground-truth trajectory (CSV or TUM), world frame")
    p.add_argument("--bag", help="take the ground truth from this bag's --gt-topic "
                   "(a recorded simulator run: its own ground truth); needs ROS's rosbag")
    p.add_argument("--gt-topic", default=GROUND_TRUTH_TOPIC,
                   help="nav_msgs/Odometry topic of --bag holding the true pose "
                   "(default %s)" % GROUND_TRUTH_TOPIC)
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
                   "first scan. Default with ground truth (--gt or --bag): the ground "
                   "truth at that scan's stamp, read from --traj, else from the map "
                   "YAML's first_scan_stamp, else from the trajectory saved beside "
                   "the map; without ground truth the identity (the map frame is "
                   "the world frame)")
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
    first processed scan, so that nobody has to know which pose the map frame
    is (see map_to_world_from_truth and minor.run_anchor); (None, None) if
    neither. Raises ValueError when there is ground truth but no stamp for it."""
    if args.map_to_world is not None:
        return list(args.map_to_world), "--map-to-world"
    if gt is None:
        return None, None
    if est is not None:
        found = map_to_world_from_truth(est, gt)
        if found is None:
            raise ValueError("the ground truth covers no stamp of the trajectory "
                             "(%.3f .. %.3f s against %.3f .. %.3f s)"
                             % (gt.t[0], gt.t[-1], est.t[0], est.t[-1]))
        pose, t = found
        which = ("the trajectory's first stamp" if t == est.t[0]
                 else "the first trajectory stamp it covers")
        return [float(v) for v in pose], "the ground truth at t = %.3f s, %s" % (t, which)
    t, where = first_scan_stamp(args.map)
    if t is None:
        raise ValueError("%s does not say when its first scan was (no %s, no "
                         "trajectory beside it): give --traj or --map-to-world"
                         % (args.map, FIRST_SCAN_KEY))
    poses, valid = interpolate(gt, [t])
    if not valid[0]:
        raise ValueError("the ground truth (%.3f .. %.3f s) does not cover the first "
                         "scan at %.3f s (%s)" % (gt.t[0], gt.t[-1], t, where))
    return ([float(v) for v in poses[0]],
            "the ground truth at t = %.3f s, %s" % (t, where))


def main(argv=None):
    args = build_parser().parse_args(argv)
    if bool(args.map) != bool(args.gt_map):
        print("evaluate: --map and --gt-map go together", file=sys.stderr)
        return 2
    if args.gt and args.bag:
        print("evaluate: give the ground truth once: --gt or --bag", file=sys.stderr)
        return 2
    if not args.traj and (args.gt or args.relations):
        print("evaluate: --gt and --relations score a trajectory: give --traj",
              file=sys.stderr)
        return 2
    if args.bag and not args.traj and not args.map:
        print("evaluate: --bag is the ground truth: give --traj or --map and --gt-map "
              "to score against it", file=sys.stderr)
        return 2
    if not args.traj and not args.map:
        print("evaluate: nothing to score: give --traj (with --gt or --relations) "
              "or --map and --gt-map", file=sys.stderr)
        return 2
    est = load_trajectory(args.traj, args.traj_format) if args.traj else None
    try:
        gt = (load_trajectory(args.gt) if args.gt else
              load_bag_truth(args.bag, args.gt_topic) if args.bag else None)
    except (OSError, ValueError) as e:
        print("evaluate: %s" % e, file=sys.stderr)
        return 2
    est_map = gt_map = None
    if args.map:
        est_map, gt_map = load_map(args.map), load_map(args.gt_map)
    rel = load_relations(args.relations) if args.relations else None
    try:
        map_to_world, source = _map_to_world(args, est, gt)
    except ValueError as e:
        print("evaluate: %s" % e, file=sys.stderr)
        return 2
    if source:
        print("map to world: x %.3f m, y %.3f m, yaw %.3f rad (%s)"
              % (tuple(map_to_world) + (source,)))
    elif est_map is not None:
        print("map to world: not given, so the map frame is taken as the world frame")
    # Without a trajectory the ground truth only places the map.
    scores = evaluate(est, gt if est is not None else None, est_map, gt_map, map_to_world, rel,
                      assoc=args.assoc, max_dt=args.max_dt, max_gap=args.max_gap,
                      segment_length=args.segment,
                      relations_max_dt=args.relations_max_dt,
                      tolerance_cells=args.tolerance_cells)
    if source:
        scores["map_to_world"] = {"pose": [float(v) for v in map_to_world],
                                  "source": source}
    if "map" in scores and "ate" in scores and args.map_to_world is None:
        # With a trajectory the map is compared in the frame that fits the whole
        # trajectory (the ATE's SE(2) alignment), as the demo and the end-to-end
        # tests do: one pose's heading error would turn the map about it.
        aligned = [float(v) for v in scores["ate"]["alignment"]]
        scores["map_first_scan"] = scores["map"]
        scores["map"] = map_quality(est_map, gt_map, aligned,
                                    tolerance_cells=args.tolerance_cells)
        scores["map"]["map_to_world"] = aligned
        print("map scored in the frame of the trajectory's SE(2) alignment: x %.3f m, "
              "y %.3f m, yaw %.3f rad" % tuple(aligned))
    print(format_scores(scores))
    if "ate" in scores or "map" in scores:
        print("scores: %s" % headline(scores))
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
