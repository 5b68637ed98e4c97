"""Map scores against a ground-truth map: occupied-cell precision, recall and
F1 within a cell tolerance, free-space agreement and coverage.

Pure numpy (no ROS). The estimated map lives in the SLAM ``map`` frame;
``map_to_world`` is the pose (x, y, yaw) of that frame in the world, the
ground-truth map's frame.
"""

import numpy as np

from minor.trajectory import se2_compose, se2_relative, transform_points

OCC_THRESHOLD = 65   # occupancy >= this counts as occupied (map_saver's 0.65)
FREE_THRESHOLD = 19  # 0 <= occupancy <= this counts as free (map_saver's 0.196)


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
