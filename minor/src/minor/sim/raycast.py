"""Vectorised ray casting: all beams against all segments and circles at once.

Each beam has its own origin so that a lidar sweep taken while the robot moves
can be cast in one call. Intersections are analytical (no grid), so ranges
are exact to floating point.
"""

import numpy as np


def _cull(ox, oy, segments, circles, reach):
    """Drop obstacles farther than reach from every origin (cheap bounding test)."""
    cx, cy = ox.mean(), oy.mean()
    spread = np.hypot(ox - cx, oy - cy).max()
    limit = reach + spread
    if len(segments):
        ax, ay, bx, by = segments.T
        ex, ey = bx - ax, by - ay
        t = np.clip(((cx - ax) * ex + (cy - ay) * ey) / (ex * ex + ey * ey), 0.0, 1.0)
        d = np.hypot(cx - (ax + t * ex), cy - (ay + t * ey))
        segments = segments[d <= limit]
    if len(circles):
        d = np.hypot(circles[:, 0] - cx, circles[:, 1] - cy) - circles[:, 2]
        circles = circles[d <= limit]
    return segments, circles


def cast(ox, oy, angles, segments, circles, max_range=np.inf):
    """Distance from each origin along its angle to the nearest surface.

    ox, oy, angles: (N,) arrays (m, m, rad, world frame); segments (M, 4)
    x1, y1, x2, y2; circles (K, 3) cx, cy, r. Returns (N,) distances, inf where
    nothing is hit within max_range. Origins inside a circle see its far side.
    """
    ox = np.asarray(ox, dtype=float).ravel()
    oy = np.asarray(oy, dtype=float).ravel()
    angles = np.asarray(angles, dtype=float).ravel()
    ox = np.broadcast_to(ox, angles.shape)
    oy = np.broadcast_to(oy, angles.shape)
    segments = np.asarray(segments, dtype=float).reshape(-1, 4)
    circles = np.asarray(circles, dtype=float).reshape(-1, 3)
    if np.isfinite(max_range):
        segments, circles = _cull(ox, oy, segments, circles, max_range)
    dx = np.cos(angles)[:, None]
    dy = np.sin(angles)[:, None]
    px = ox[:, None]
    py = oy[:, None]
    best = np.full(angles.shape, np.inf)
    eps = 1e-9
    with np.errstate(divide="ignore", invalid="ignore"):
        if len(segments):
            ax, ay, bx, by = segments.T
            ex, ey = bx - ax, by - ay
            wx, wy = ax - px, ay - py
            denom = dx * ey - dy * ex                 # cross(d, e)
            t = (wx * ey - wy * ex) / denom           # cross(w, e) / cross(d, e)
            s = (wx * dy - wy * dx) / denom           # cross(w, d) / cross(d, e)
            ok = (np.abs(denom) > 1e-12) & (t > eps) & (s >= 0.0) & (s <= 1.0)
            best = np.minimum(best, np.where(ok, t, np.inf).min(axis=1))
        if len(circles):
            cx, cy, r = circles.T
            fx, fy = px - cx, py - cy
            b = dx * fx + dy * fy
            c = fx * fx + fy * fy - r * r
            disc = b * b - c
            root = np.sqrt(np.maximum(disc, 0.0))
            t1 = -b - root
            t2 = -b + root
            t = np.where(t1 > eps, t1, np.where(t2 > eps, t2, np.inf))
            t = np.where(disc >= 0.0, t, np.inf)
            best = np.minimum(best, t.min(axis=1))
    best[best > max_range] = np.inf
    return best
