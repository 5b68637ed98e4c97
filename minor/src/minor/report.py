"""One-page run report (Markdown + PNG figures) and a map renderer.

matplotlib with the Agg backend only, so it works headless (CI, ssh, docker).
Figures are drawn in world coordinates: the estimated map and path are moved
from the ``map`` frame with ``map_to_world`` (x, y, yaw), as in
:mod:`minor.trajectory_metrics`.
"""

import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.transforms import Affine2D  # noqa: E402
import numpy as np  # noqa: E402

from minor.scores import score_rows  # noqa: E402
from minor.trajectory import Trajectory, associate, se2_compose  # noqa: E402
from minor.trajectory_metrics import (align_se2, pose_errors,  # noqa: E402
                                      unaligned_transform)

_COLOURS = ["tab:green", "tab:red", "tab:blue", "tab:orange", "tab:purple"]


def _as_map(m):
    if m is None or hasattr(m, "occupancy"):
        return m
    from minor.map_io import load_map
    return load_map(m)


def _map_image(occ):
    """Grey levels: free white, occupied black, unknown light grey."""
    occ = np.asarray(occ)
    img = np.full(occ.shape, 0.8)
    known = occ >= 0
    img[known] = 1.0 - np.clip(occ[known], 0, 100) / 100.0
    return img


def _traj_items(trajectories):
    """Normalise to (label, xy array, colour) tuples."""
    items = []
    for k, item in enumerate(trajectories or []):
        label, colour = None, _COLOURS[k % len(_COLOURS)]
        if isinstance(item, (tuple, list)) and len(item) in (2, 3) \
                and isinstance(item[0], str):
            label, data = item[0], item[1]
            if len(item) == 3:
                colour = item[2]
        else:
            data = item
        xy = data.xy if isinstance(data, Trajectory) else \
            np.asarray(data, dtype=float)[:, :2]
        items.append((label, xy, colour))
    return items


def draw_map(ax, map_data, map_to_world=None, trajectories=None, crop=True,
             margin_cells=10):
    """Draw a map (and paths, already in the drawing frame) on ``ax``.

    The map is placed with ``map_to_world`` * origin; with ``crop`` only the
    bounding box of its known cells (plus a margin) is shown, since saved
    maps are mostly unknown space.
    """
    bounds = []
    if map_data is not None:
        occ = np.asarray(map_data.occupancy)
        res = map_data.resolution
        r0, c0, r1, c1 = 0, 0, occ.shape[0], occ.shape[1]
        if crop and np.any(occ >= 0):
            rr, cc = np.nonzero(occ >= 0)
            r0 = max(rr.min() - margin_cells, 0)
            r1 = min(rr.max() + 1 + margin_cells, occ.shape[0])
            c0 = max(cc.min() - margin_cells, 0)
            c1 = min(cc.max() + 1 + margin_cells, occ.shape[1])
        origin = tuple(map_data.origin) + (0.0,) * (3 - len(map_data.origin))
        pose = se2_compose(np.zeros(3) if map_to_world is None
                           else np.asarray(map_to_world, float),
                           np.asarray(origin[:3], float))
        tr = Affine2D().rotate(pose[2]).translate(pose[0], pose[1])
        im = ax.imshow(_map_image(occ[r0:r1, c0:c1]), cmap="gray", vmin=0.0,
                       vmax=1.0, origin="lower", interpolation="nearest",
                       extent=(c0 * res, c1 * res, r0 * res, r1 * res))
        im.set_transform(tr + ax.transData)
        corners = np.array([[c0, r0], [c1, r0], [c1, r1], [c0, r1]], float) * res
        bounds.append(tr.transform(corners))
    for label, xy, colour in _traj_items(trajectories):
        if len(xy):
            ax.plot(xy[:, 0], xy[:, 1], "-", color=colour, lw=1.2, label=label)
            ax.plot(xy[0, 0], xy[0, 1], "o", color=colour, ms=4)
            bounds.append(xy)
    if bounds:
        pts = np.vstack(bounds)
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        pad = 0.02 * max(float(np.max(hi - lo)), 1.0)
        ax.set_xlim(lo[0] - pad, hi[0] + pad)
        ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    if any(label for label, _, _ in _traj_items(trajectories)):
        ax.legend(loc="best", fontsize="small")


def render_map_png(map_data, png_path, trajectories=None, map_to_world=None,
                   title=None, crop=True, dpi=150):
    """Render a map (MapData or YAML path; may be None) to a PNG.

    ``trajectories``: Trajectory objects, (N, >=2) arrays, or
    (label, trajectory[, colour]) tuples, in the frame the map is drawn in
    (the world if ``map_to_world`` is given, else the map frame).
    Returns ``png_path``.
    """
    map_data = _as_map(map_data)
    fig, ax = plt.subplots(figsize=(7, 7))
    try:
        draw_map(ax, map_data, map_to_world, trajectories, crop=crop)
        if title:
            ax.set_title(title)
        fig.tight_layout()
        d = os.path.dirname(os.path.abspath(png_path))
        os.makedirs(d, exist_ok=True)
        fig.savefig(png_path, dpi=dpi)
    finally:
        plt.close(fig)
    return png_path


def _error_figure(png_path, est_traj, gt_traj, map_to_world, method):
    t, est, gt = associate(est_traj, gt_traj, method=method)
    if len(t) == 0:
        return False
    T = unaligned_transform(est, gt, map_to_world)
    pos_u, head_u = pose_errors(est, gt, T)
    pos_a, head_a = pose_errors(est, gt, align_se2(est[:, :2], gt[:, :2]))
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    try:
        ax1.plot(t - t[0], pos_u, label="unaligned")
        ax1.plot(t - t[0], pos_a, "--", label="SE(2)-aligned")
        ax1.set_ylabel("position error [m]")
        ax1.legend(loc="best", fontsize="small")
        ax1.grid(True, alpha=0.3)
        ax2.plot(t - t[0], np.degrees(head_u), label="unaligned")
        ax2.plot(t - t[0], np.degrees(head_a), "--", label="SE(2)-aligned")
        ax2.set_ylabel("heading error [deg]")
        ax2.set_xlabel("time since start [s]")
        ax2.grid(True, alpha=0.3)
        fig.tight_layout()
        fig.savefig(png_path, dpi=120)
    finally:
        plt.close(fig)
    return True


def write_report(out_dir, est_traj, gt_traj, est_map, gt_map, scores,
                 map_to_world=None, title="Run report"):
    """Write ``out_dir/report.md`` with figures; returns the report path.

    Any of gt_traj, est_map, gt_map may be None; the figures that need them
    are then left out. Maps may be MapData or YAML paths. ``scores`` is the
    dict from :func:`minor.scores.evaluate`.
    """
    os.makedirs(out_dir, exist_ok=True)
    est_map, gt_map = _as_map(est_map), _as_map(gt_map)
    figures = []
    paths = []
    if gt_traj is not None and len(gt_traj):
        paths.append(("ground truth", gt_traj.xy, "tab:green"))
    if est_traj is not None and len(est_traj):
        if gt_traj is not None and len(gt_traj):
            method = scores.get("association", {}).get("method", "interpolate")
            _, est_m, gt_m = associate(est_traj, gt_traj, method=method)
            T = unaligned_transform(est_m, gt_m, map_to_world) if len(est_m) \
                else np.asarray(map_to_world if map_to_world is not None
                                else (0.0, 0.0, 0.0), float)
        else:
            T = np.asarray(map_to_world if map_to_world is not None
                           else (0.0, 0.0, 0.0), float)
        paths.append(("estimate", est_traj.transformed(T).xy, "tab:red"))
    if est_map is not None or paths:
        render_map_png(est_map, os.path.join(out_dir, "map_estimate.png"), paths,
                       map_to_world, "Estimated map with true and estimated paths")
        figures.append(("Estimated map (world frame) with paths", "map_estimate.png"))
    if gt_map is not None:
        render_map_png(gt_map, os.path.join(out_dir, "map_gt.png"),
                       paths[:1] if gt_traj is not None else None, None,
                       "Ground-truth map")
        figures.append(("Ground-truth map", "map_gt.png"))
    if est_traj is not None and gt_traj is not None:
        method = scores.get("association", {}).get("method", "interpolate")
        if _error_figure(os.path.join(out_dir, "errors.png"), est_traj, gt_traj,
                         map_to_world, method):
            figures.append(("Error over time", "errors.png"))

    lines = ["# %s" % title, ""]
    facts = []
    if est_traj is not None:
        facts.append("estimated poses: %d" % len(est_traj))
    if gt_traj is not None:
        facts.append("true path length: %.2f m" % gt_traj.path_length())
    if map_to_world is not None:
        facts.append("map to world: x %.3f m, y %.3f m, yaw %.3f rad"
                     % tuple(map_to_world))
    if facts:
        lines += ["; ".join(facts), ""]
    rows = score_rows(scores)
    if rows:
        lines += ["| section | metric | value | unit |", "|---|---|---:|---|"]
        last = None
        for sec, label, text, unit in rows:
            lines.append("| %s | %s | %s | %s |"
                         % (sec if sec != last else "", label, text, unit))
            last = sec
        lines.append("")
    for caption, name in figures:
        lines += ["## %s" % caption, "", "![%s](%s)" % (caption, name), ""]
    path = os.path.join(out_dir, "report.md")
    with open(path, "w") as f:
        f.write("\n".join(lines))
    return path
