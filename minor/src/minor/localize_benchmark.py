"""Localization in a saved map, scored against the mapping run: slam_offline
maps a log, then localizes over it (or over its second half, in the map of
its first half) with no initial pose. No ROS master needed; the half logs are
cut with the rosbag API.

Figures: the bag time it took to localize (from the first scan), the distance
of every localized pose from the mapping run's at the same stamp (median and
95th percentile, the same frame), the Kuemmerle error of both runs and the
real-time factor."""

import os
import subprocess

import numpy as np
import yaml

from minor.relations import load_relations, relations_error
from minor.trajectory import Trajectory, load_csv, nearest_indices, wrap_angle

# The figures to reach, and AMCL's, measured with its defaults on ACES.
BARS = {"localized_s": 10.0, "median_m": 0.03, "p95_m": 0.10, "kuemmerle_extra_m": 0.005,
        "rtf": 300.0}
AMCL = {"localized_s": 46.5, "median_m": 0.085, "p95_m": 0.172}


def run_offline(offline, args, out_dir):
    """slam_offline with ``args``, writing into ``out_dir``; its summary as a dict."""
    os.makedirs(out_dir, exist_ok=True)
    cmd = [offline] + list(args) + ["--out", out_dir, "--quiet"]
    res = subprocess.run(cmd, capture_output=True, text=True, check=False)
    # 3: a localization run that never localized; its summary says so.
    if res.returncode != 0 and not (res.returncode == 3 and "--localize" in args):
        raise RuntimeError("%s failed (%d): %s" % (" ".join(cmd), res.returncode,
                                                   res.stderr[-2000:]))
    with open(os.path.join(out_dir, "summary.yaml")) as f:
        return yaml.safe_load(f)


def split_bag(bag, first_out, second_out):
    """Cuts ``bag`` at the middle of its scans' time span into two bags; both
    keep /tf_static. Returns the stamp of the cut."""
    import rosbag  # only here: the scoring needs no ROS
    with rosbag.Bag(bag) as b:
        stamps = [m.header.stamp.to_sec() for _, m, _ in b.read_messages(topics=["/scan"])]
        cut = 0.5 * (stamps[0] + stamps[-1])
        with rosbag.Bag(first_out, "w") as a, rosbag.Bag(second_out, "w") as c:
            for topic, msg, t in b.read_messages():
                if topic == "/tf_static":
                    a.write(topic, msg, t)
                    c.write(topic, msg, t)
                    continue
                (a if t.to_sec() < cut else c).write(topic, msg, t)
    return cut


def pose_errors(loc, ref, max_dt=1e-3):
    """Distances (m) and heading errors (rad) of ``loc``'s poses from ``ref``'s
    at the same stamps."""
    idx = nearest_indices(ref.t, loc.t, max_dt)
    ok = idx >= 0
    d = np.hypot(loc.x[ok] - ref.x[idx[ok]], loc.y[ok] - ref.y[idx[ok]])
    a = np.abs(wrap_angle(loc.theta[ok] - ref.theta[idx[ok]]))
    return d, a


def rigid_fit(a, b):
    """The rotation and translation (2D) that best carry points ``a`` onto ``b``
    (least squares, Umeyama without scale): (R, t)."""
    ca, cb = a.mean(axis=0), b.mean(axis=0)
    u, _, vt = np.linalg.svd((a - ca).T @ (b - cb))
    r = (u @ vt).T
    if np.linalg.det(r) < 0:
        vt[-1] *= -1
        r = (u @ vt).T
    return r, cb - r @ ca


def aligned_distances(loc, ref, max_dt=1e-3):
    """Distances after the best rigid fit of ``loc`` onto ``ref``: for a map made
    from part of a log, whose frame agrees with the whole log's map only where
    the two maps agree."""
    idx = nearest_indices(ref.t, loc.t, max_dt)
    ok = idx >= 0
    a, b = loc.xy[ok], ref.xy[idx[ok]]
    if len(a) < 3:
        return np.zeros(0)
    r, t = rigid_fit(a, b)
    return np.hypot(*((a @ r.T + t) - b).T)


def score(loc_dir, map_dir, relations):
    """The figures of one localization run against its mapping run."""
    with open(os.path.join(loc_dir, "summary.yaml")) as f:
        s = yaml.safe_load(f)
    try:
        loc = load_csv(os.path.join(loc_dir, "trajectory.csv"))
    except Exception:  # no pose at all: a header only
        loc = Trajectory(np.zeros(0), np.zeros((0, 3)))
    ref = load_csv(os.path.join(map_dir, "trajectory.csv"))
    d, a = pose_errors(loc, ref)
    d_aligned = aligned_distances(loc, ref)
    rel = load_relations(relations)
    # Both scored on the same relations: those inside the localized span.
    keep = (rel.t1 >= loc.t[0]) & (rel.t2 <= loc.t[-1]) if len(loc) else rel.t1 < 0
    sub = type(rel)(rel.t1[keep], rel.t2[keep], rel.poses[keep])
    k_loc = relations_error(loc, sub) if len(sub) else {}
    k_map = relations_error(ref, sub) if len(sub) else {}
    localized = s["localized_at_s"]
    return {
        "localized_s": s["localized_after_s"] if localized >= 0 else float("nan"),
        "median_m": float(np.median(d)) if len(d) else float("nan"),
        "p95_m": float(np.percentile(d, 95)) if len(d) else float("nan"),
        "max_m": float(np.max(d)) if len(d) else float("nan"),
        "median_aligned_m": float(np.median(d_aligned)) if len(d_aligned) else float("nan"),
        "p95_aligned_m": float(np.percentile(d_aligned, 95)) if len(d_aligned) else float("nan"),
        "median_deg": float(np.degrees(np.median(a))) if len(a) else float("nan"),
        "kuemmerle_loc_m": k_loc.get("trans_mean_m", float("nan")),
        "kuemmerle_map_m": k_map.get("trans_mean_m", float("nan")),
        "relations": k_loc.get("n_used", 0),
        "data_s": s["data_duration_s"], "rtf": s["real_time_factor"], "wall_s": s["wall_time_s"], "cpu_s": s.get("cpu_time_s"),
        "lost": s["lost_count"], "relocalizations": s["relocalizations"],
        "scans": s["scans"], "localized_scans": s["scans_localized"],
        "max_step_m": s.get("max_map_odom_step_m"), "rss_mb": s["peak_rss_mb"],
    }


def verdicts(r):
    """Which bars a result meets: {name: bool}."""
    return {
        "localized_s": r["localized_s"] <= BARS["localized_s"],
        "median_m": r["median_m"] <= BARS["median_m"],
        "p95_m": r["p95_m"] <= BARS["p95_m"],
        "kuemmerle": r["kuemmerle_loc_m"] <= r["kuemmerle_map_m"] + BARS["kuemmerle_extra_m"],
        "rtf": r["rtf"] >= BARS["rtf"],
    }


def format_row(name, r):
    v = verdicts(r)
    mark = lambda k: "" if v[k] else " (!)"  # noqa: E731
    return ("%-14s localized after %5.2f s%s | median %.4f m%s  p95 %.4f m%s  max %.3f m "
            "(rigidly aligned: median %.4f m, p95 %.4f m) | "
            "Kuemmerle %.4f m vs mapping %.4f m%s (%d relations) | %.0fx real time%s "
            "(wall %.2f s, CPU %.2f s) | lost %d, relocalized %d"
            % (name, r["localized_s"], mark("localized_s"), r["median_m"], mark("median_m"),
               r["p95_m"], mark("p95_m"), r["max_m"], r["median_aligned_m"], r["p95_aligned_m"],
               r["kuemmerle_loc_m"], r["kuemmerle_map_m"],
               mark("kuemmerle"), r["relations"], r["rtf"], mark("rtf"), r["wall_s"],
               r["cpu_s"] or float("nan"), r["lost"], r["relocalizations"]))
