"""Runs slam_offline on every log that has a .relations file and scores it with the
relation metric of Kuemmerle et al. (2009). No ROS needed beyond the binary."""

import glob
import os
import subprocess
import time

import yaml

from minor import map_io
from minor import report
from minor.relations import load_relations, relations_error
from minor.trajectory import load_csv

# Published mean translational errors (m) on these logs, with their sources.
REFERENCES = {
    "aces": [("GMapping", 0.060, 0.049, "Kuemmerle et al. 2009"),
             ("graph mapping", 0.044, 0.044, "Kuemmerle et al. 2009"),
             ("Cartographer", 0.0375, 0.0426, "Hess et al. 2016")],
    "fr079": [("GMapping", 0.061, 0.044, "Kuemmerle et al. 2009"),
              ("graph mapping", 0.056, 0.042, "Kuemmerle et al. 2009"),
              ("Cartographer", 0.0452, 0.0354, "Hess et al. 2016")],
}


def find_logs(data_dir):
    """(name, bag, relations) for every <name>.bag beside a <name>.relations."""
    logs = []
    for rel in sorted(glob.glob(os.path.join(data_dir, "*.relations"))):
        bag = rel[: -len(".relations")] + ".bag"
        if os.path.exists(bag):
            logs.append((os.path.basename(bag)[:-4], bag, rel))
    return logs


def run_log(offline, bag, relations, out_dir, params=None, overrides=()):
    """One slam_offline run, scored. Returns a dict of figures."""
    os.makedirs(out_dir, exist_ok=True)
    cmd = [offline, "--bag", bag, "--out", out_dir]
    if params:
        cmd += ["--params", params]
    cmd += ["_%s:=%s" % kv for kv in overrides]
    start = time.time()
    res = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if res.returncode != 0:
        raise RuntimeError("slam_offline failed on %s: %s" % (bag, res.stderr[-2000:]))
    with open(os.path.join(out_dir, "summary.yaml")) as f:
        summary = yaml.safe_load(f)
    est = load_csv(os.path.join(out_dir, "trajectory.csv"))
    scores = relations_error(est, load_relations(relations))
    try:
        report.render_map_png(map_io.load_map(os.path.join(out_dir, "map.yaml")),
                              os.path.join(out_dir, "map_trajectory.png"),
                              trajectories=[("estimate", est, "tab:red")],
                              title=os.path.basename(bag))
    except Exception as e:  # a figure must not lose the figures
        print("warning: no map image for %s: %s" % (bag, e))
    return {
        "particles": summary["particles"],
        "trans_mean": scores["trans_mean_m"], "trans_std": scores["trans_std_m"],
        "rot_mean": scores["rot_mean_deg"], "rot_std": scores["rot_std_deg"],
        "used": scores["n_used"], "wall": summary["wall_time_s"],
        "rtf": summary["real_time_factor"], "rss": summary["peak_rss_mb"],
        "processed": summary["scans_processed"], "scans": summary["scans"],
        "elapsed": time.time() - start,
    }


def format_row(name, r):
    return ("| %s | %d | %.4f ± %.4f | %.2f ± %.2f | %d | %.1f | %.0f× | %.0f |"
            % (name, r["particles"], r["trans_mean"], r["trans_std"], r["rot_mean"],
               r["rot_std"], r["used"], r["wall"], r["rtf"], r["rss"]))


HEADER = ("| log | particles | translation (m) | rotation (deg) | relations | wall (s) "
          "| real-time factor | peak RSS (MB) |\n|---|---|---|---|---|---|---|---|")
