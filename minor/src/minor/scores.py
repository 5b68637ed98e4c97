"""All the scores of a run in one dict, and that dict as table rows and text.

The sections come from minor.trajectory_metrics (ate, ate_unaligned, rpe),
minor.map_metrics (map) and minor.relations (relations).
"""

from minor.map_metrics import map_quality
from minor.relations import relations_error
from minor.trajectory import associate
from minor.trajectory_metrics import ate_aligned, ate_unaligned, rpe_per_metre


def evaluate(est_traj=None, gt_traj=None, est_map=None, gt_map=None,
             map_to_world=None, relations=None, assoc="interpolate",
             max_dt=0.02, max_gap=0.5, segment_length=1.0,
             relations_max_dt=1e-3, tolerance_cells=1):
    """All applicable scores as a nested dict (sections: ate, ate_unaligned,
    rpe, map, relations); sections whose inputs are missing are left out.

    A map alone (no est_traj) scores the map section only; ground truth and
    relations score a trajectory, so they need est_traj.
    """
    if est_traj is None and (gt_traj is not None or relations is not None):
        raise ValueError("ground truth and relations score a trajectory: est_traj is None")
    scores = {} if est_traj is None else {"n_est_poses": int(len(est_traj))}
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
    ("map_first_scan", "Map, first-scan frame", [("precision", "precision", ""),
                                                ("recall", "recall", ""), ("f1", "F1", "")]),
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


def headline(scores):
    """One line of the scores a run is judged by: the SE(2)-aligned ATE RMSE and
    the map's precision, recall and F1 (those present), e.g. for a console."""
    parts = []
    if "ate" in scores:
        parts.append("ATE %.3f m" % scores["ate"]["rmse_m"])
    m = scores.get("map")
    if m:
        parts.append("precision %.3f, recall %.3f, F1 %.3f"
                     % (m["precision"], m["recall"], m["f1"]))
    return ", ".join(parts) if parts else "no scores"
