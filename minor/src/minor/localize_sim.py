"""Localization in the simulated worlds, scored against the simulator's truth.

The pure parts of benchmark_localize_sim (no ROS): where a robot may start or be
kidnapped to (uniformly in free space, well away from walls), a drive from any
such pose onto the world's route (a shortest path on the free space, cut into
straight legs that keep clear of walls), the figures of one run from what it
heard (the truth, the node's poses and states, the teleports), and the tables.

A pose of the node is in the map frame of the mapping run; ``map_to_world`` is
that frame's pose in the world (the SE(2) fit of the mapping run onto the truth),
so that a pose's error is its distance from the truth carried into the map frame.
"""

import heapq
import math
import statistics

import numpy as np

from minor.sim.world import rasterise
from minor.trajectory import Trajectory, interpolate, se2_compose, se2_inverse, wrap_angle
from minor.trajectory_metrics import ate_aligned

START_CLEARANCE = 0.35   # m from the nearest obstacle for a start or a kidnap pose
DRIVE_CLEARANCE = 0.20   # m the planned legs keep from obstacles (footprint 0.105)
KIDNAP_MIN_DISTANCE = 2.0  # m between the pose a robot is taken from and where to
WRONG_XY = 0.3           # m: a confident pose farther from the truth is a wrong place
WRONG_YAW = 0.2          # rad: the same in heading
CONFIDENT = 100.0        # m^2: a pose with a larger x variance is not confident (lost: 1e4)
SCAN_PERIOD = 0.2        # s, the LDS-01's: a scan begun before a jump sweeps over it
LOST_GRACE = 5.0         # s after a kidnap a node that never says "lost" may keep its old pose


class FreeSpace:
    """The world's free space reachable from its start, and each cell's clearance."""

    def __init__(self, world):
        self.world = world
        occ, self.spec = rasterise(world)
        xs, ys = self.spec.centres()
        self.xs, self.ys = xs * 1.0, ys * 1.0
        gx, gy = np.meshgrid(self.xs, self.ys)
        clear = world.clearance(gx.ravel(), gy.ravel()).reshape(gx.shape)
        self.clear = np.where(occ == 0, clear, -np.inf)

    def cell(self, x, y):
        """(row, col) of the cell holding (x, y)."""
        res = self.spec.resolution
        return (int(round(y / res)) - self.spec.j0, int(round(x / res)) - self.spec.i0)

    def centre(self, rc):
        return float(self.xs[rc[1]]), float(self.ys[rc[0]])

    def sample_pose(self, rng, min_clearance=START_CLEARANCE, away_from=None,
                    min_distance=0.0):
        """A pose uniformly in the free space at least ``min_clearance`` from any
        obstacle (and ``min_distance`` from ``away_from``'s x, y), random yaw."""
        ok = self.clear >= min_clearance
        if away_from is not None and min_distance > 0:
            gx, gy = np.meshgrid(self.xs, self.ys)
            ok &= np.hypot(gx - away_from[0], gy - away_from[1]) >= min_distance
        cells = np.argwhere(ok)
        if len(cells) == 0:
            raise ValueError("no free cell %.2f m from obstacles" % min_clearance)
        half = self.spec.resolution / 2
        while True:
            r, c = cells[rng.integers(len(cells))]
            x = self.xs[c] + rng.uniform(-half, half)
            y = self.ys[r] + rng.uniform(-half, half)
            if self.world.clearance(x, y) >= min_clearance and (
                    away_from is None or
                    math.hypot(x - away_from[0], y - away_from[1]) >= min_distance):
                return (float(x), float(y), float(rng.uniform(-math.pi, math.pi)))

    def distances_from(self, x, y, clearance=DRIVE_CLEARANCE):
        """Path lengths (m) over cells at least ``clearance`` from obstacles from
        (x, y) to every cell (inf where unreachable), and each cell's predecessor."""
        rows, cols = self.clear.shape
        passable = self.clear >= clearance
        dist = np.full((rows, cols), np.inf)
        prev = np.full((rows, cols, 2), -1, dtype=int)
        s = self.cell(x, y)
        dist[s] = 0.0
        heap = [(0.0, s)]
        res = self.spec.resolution
        steps = [(dr, dc, res * math.hypot(dr, dc)) for dr in (-1, 0, 1) for dc in (-1, 0, 1)
                 if dr or dc]
        while heap:
            d, (r, c) = heapq.heappop(heap)
            if d > dist[r, c]:
                continue
            for dr, dc, step in steps:
                rr, cc = r + dr, c + dc
                if 0 <= rr < rows and 0 <= cc < cols and passable[rr, cc] and \
                        d + step < dist[rr, cc]:
                    dist[rr, cc] = d + step
                    prev[rr, cc] = (r, c)
                    heapq.heappush(heap, (d + step, (rr, cc)))
        return dist, prev

    def leg_is_clear(self, a, b, clearance):
        n = max(2, int(math.hypot(b[0] - a[0], b[1] - a[1]) / 0.02) + 1)
        px = np.linspace(a[0], b[0], n)
        py = np.linspace(a[1], b[1], n)
        return bool(np.all(self.world.clearance(px, py) >= clearance))

    def simplify(self, points, clearance):
        """Straight legs through ``points`` (a path), each as long as it stays clear."""
        out = [points[0]]
        i = 0
        while i < len(points) - 1:
            j = len(points) - 1
            while j > i + 1 and not self.leg_is_clear(points[i], points[j], clearance):
                j -= 1
            out.append(points[j])
            i = j
        return out

    def drive_onto_route(self, pose, route, loops=20, clearance=DRIVE_CLEARANCE):
        """Waypoints from ``pose`` to the nearest (by path) waypoint of ``route``,
        then round the route from there ``loops`` times."""
        dist, prev = self.distances_from(pose[0], pose[1], clearance)
        cells = [self.cell(*p) for p in route]
        reach = [dist[rc] for rc in cells]
        k = int(np.argmin(reach))
        if not math.isfinite(reach[k]):
            raise ValueError("no route waypoint reachable from (%.2f, %.2f)" % pose[:2])
        path = []
        rc = cells[k]
        while rc[0] >= 0:
            path.append(self.centre(rc))
            rc = tuple(prev[rc])
        path = [tuple(pose[:2])] + path[::-1][1:-1] + [tuple(map(float, route[k]))]
        # The start leg may begin closer to a wall than the planning clearance.
        legs = self.simplify(path, min(clearance, 0.9 * self.world.clearance(*pose[:2])))
        tour = [tuple(map(float, p)) for p in list(route[k + 1:]) + list(route[:k + 1])]
        return legs[1:] + tour * loops


# --- scoring one run --------------------------------------------------------

def _traj(rows):
    rows = sorted(rows)
    return Trajectory.from_arrays([r[0] for r in rows], [r[1] for r in rows],
                                  [r[2] for r in rows], [r[3] for r in rows])


def truth_in_map(truth, map_to_world):
    """The truth (t, x, y, yaw rows in the world) as a Trajectory in the map frame."""
    traj = _traj(truth)
    poses = se2_compose(se2_inverse(np.asarray(map_to_world, float))[None, :], traj.poses)
    return Trajectory(traj.t, poses)


def errors(poses, truth_map):
    """Per pose (t, x, y, yaw, ...): (distance m, |heading| rad) from the truth at its
    stamp, NaN where the truth does not cover it."""
    if not poses:
        return np.zeros(0), np.zeros(0)
    t = np.array([p[0] for p in poses])
    est = np.array([p[1:4] for p in poses], float)
    gt, valid = interpolate(truth_map, t, max_gap=0.1)
    d = np.hypot(est[:, 0] - gt[:, 0], est[:, 1] - gt[:, 1])
    a = np.abs(wrap_angle(est[:, 2] - gt[:, 2]))
    d[~valid] = np.nan
    a[~valid] = np.nan
    return d, a


def travel(truth, t0, t1):
    """Metres the truth drove from t0 to t1 (teleports, steps > 0.5 m, not counted)."""
    pts = [(x, y) for t, x, y, _ in sorted(truth) if t0 <= t <= t1]
    total = 0.0
    for a, b in zip(pts, pts[1:]):
        step = math.hypot(b[0] - a[0], b[1] - a[1])
        total += step if step < 0.5 else 0.0
    return total


def first(rows, since, state):
    return next((t for t, s in rows if t >= since and s == state), None)


def score_run(run, map_to_world):
    """The figures of one run.

    ``run`` holds: ``truth`` [(t, x, y, yaw)] (world), ``poses`` [(t, x, y, yaw,
    var_x)] (map), ``states`` [(t, state)] (each localization_quality message, t
    the newest truth stamp when heard), ``t0`` (sim s the drive began),
    ``kidnaps`` [{"t": jump stamp, "to": pose, "cpu_jump", "cpu_recovered": the node's
    CPU s then}], ``cpu`` {"first_scan", "localized"}: the node's CPU s, ``end``."""
    truth_map = truth_in_map(run["truth"], map_to_world)
    poses = sorted(run["poses"])
    states = sorted(run["states"])
    conf = [p for p in poses if p[4] < CONFIDENT]
    d, a = errors(conf, truth_map)
    t0 = run["t0"]
    out = {"start": run.get("start"), "kidnaps": []}
    searches = run.get("searches", [])   # (sim s, the node's global searches so far)

    def searches_until(t):
        n = [c for s, c in searches if s <= t]
        return n[-1] if n else None
    loc = next((p for p in conf if p[0] >= t0), None)
    # Windows in which a confident pose is not scored: from a jump to the node's "lost"
    # (a node that never says it is confident at the old place: wrong from LOST_GRACE on).
    gaps = []
    for k in run.get("kidnaps", []):
        t_lost = first(states, k["t"], "lost")
        gaps.append((k["t"] - SCAN_PERIOD, t_lost if t_lost is not None else
                     k["t"] + LOST_GRACE))
    scored = [not any(g0 <= p[0] < g1 for g0, g1 in gaps) for p in conf]
    wrong = [(p[0], float(e), float(h)) for p, e, h, s in zip(conf, d, a, scored)
             if s and math.isfinite(e) and (e > WRONG_XY or h > WRONG_YAW)]
    out["wrong"] = wrong
    seeded = run.get("seeded_at")   # not found alone: given an initialpose then
    # (the scan that takes it may have begun a little before it was sent)
    if loc is None or (seeded is not None and loc[0] >= seeded - SCAN_PERIOD):
        gave_up = seeded if seeded is not None else run["end"]
        out.update(localized=False, end_s=gave_up - t0, travel_m=travel(run["truth"], t0,
                                                                        gave_up),
                   seeded=seeded is not None)
        if loc is None:
            return out
    else:
        i = conf.index(loc)
        out.update(localized=True, after_s=loc[0] - t0,
                   travel_m=travel(run["truth"], t0, loc[0]),
                   error_m=float(d[i]), error_rad=float(a[i]),
                   cpu_s=run["cpu"].get("localized", math.nan) -
                   run["cpu"].get("first_scan", 0.0),
                   cpu_start_s=run["cpu"].get("first_scan", math.nan),
                   searches=searches_until(loc[0] + 1.0))
    # Tracking: from localized to the first jump (or the end).
    t_end = min([k["t"] - SCAN_PERIOD for k in run.get("kidnaps", [])] + [run["end"]])
    seg = [(p, e) for p, e in zip(conf, d) if loc[0] <= p[0] < t_end and math.isfinite(e)]
    if len(seg) >= 3:
        est = np.array([p[1:4] for p, _ in seg])
        gt, _ = interpolate(truth_map, np.array([p[0] for p, _ in seg]))
        ate = ate_aligned(est, gt)
        errs = np.array([e for _, e in seg])
        out.update(ate_m=ate["rmse_m"], ate_max_m=ate["max_m"],
                   map_frame_median_m=float(np.median(errs)),
                   map_frame_rmse_m=float(np.sqrt(np.mean(errs ** 2))),
                   map_frame_max_m=float(np.max(errs)), tracked_s=seg[-1][0][0] - seg[0][0][0],
                   tracked_poses=len(seg))
    for k in run.get("kidnaps", []):
        r = {"t": k["t"] - t0, "to": k["to"]}
        t_lost = first(states, k["t"], "lost")
        r["lost_after_s"] = None if t_lost is None else t_lost - k["t"]
        back = None if t_lost is None else next((j for j, p in enumerate(conf)
                                                 if p[0] >= t_lost), None)
        if back is None:
            r["recovered"] = False
        else:
            p = conf[back]
            r.update(recovered=True, recovered_after_s=p[0] - k["t"],
                     travel_m=travel(run["truth"], k["t"], p[0]),
                     error_m=float(d[back]), error_rad=float(a[back]))
            r["right_place"] = bool(d[back] <= WRONG_XY and a[back] <= WRONG_YAW)
            r["right_position"] = bool(d[back] <= WRONG_XY)
            a0, a1 = searches_until(k["t"]), searches_until(p[0] + 1.0)
            r["searches"] = None if a0 is None or a1 is None else a1 - a0
            if "cpu_recovered" in k and "cpu_jump" in k:
                r["cpu_s"] = k["cpu_recovered"] - k["cpu_jump"]
        out["kidnaps"].append(r)
    return out


# --- tables -----------------------------------------------------------------

def _f(v, fmt="%.2f"):
    return "-" if v is None or (isinstance(v, float) and not math.isfinite(v)) else fmt % v


def wrong_count(r):
    """'N (M by position)': confident poses at a wrong place, and those off in position
    (the rest are off in heading only)."""
    wrong = r.get("wrong", [])
    return "%d (%d by position)" % (len(wrong), sum(1 for _, e, _ in wrong if e > WRONG_XY))


def searches_note(r):
    n = r.get("searches")
    return "" if n is None else " (%d search%s)" % (n, "" if n == 1 else "es")


def start_row(world, i, r):
    s = r.get("start") or (math.nan, math.nan, math.nan)
    pose = "(%.2f, %.2f, %.2f)" % tuple(s)
    if not r.get("localized"):
        why = ", ambiguous (said %d times)" % r["ambiguous_logged"] \
            if r.get("ambiguous_logged") else ""
        why += "; then given an initialpose" if r.get("seeded") else ""
        return "| %s | %d | %s | no (%.1f s, %.2f m driven%s) | - | - | - | - | %s |" % (
            world, i, pose, r.get("end_s", math.nan), r.get("travel_m", math.nan), why,
            wrong_count(r))
    return "| %s | %d | %s | %s s, %s m%s | %s m, %s rad | %s s | %s m | %s / %s / %s m | %s |" % (
        world, i, pose, _f(r["after_s"]), _f(r["travel_m"]), searches_note(r), _f(r["error_m"], "%.3f"),
        _f(r["error_rad"], "%.3f"), _f(r["cpu_s"]), _f(r.get("ate_m"), "%.4f"),
        _f(r.get("map_frame_rmse_m"), "%.4f"), _f(r.get("map_frame_median_m"), "%.4f"),
        _f(r.get("map_frame_max_m"), "%.3f"), wrong_count(r))


START_HEADER = ("| world | start | pose (x, y, yaw) | localized after (sim s, m) | error then "
                "| CPU to localize | tracking ATE (SE(2) fit, RMSE) | in the map's frame: RMSE "
                "/ median / max | wrong-place poses |\n|---|---|---|---|---|---|---|---|---|")


def kidnap_row(world, i, k):
    to = "(%.2f, %.2f, %.2f)" % tuple(k["to"])
    lost = _f(k.get("lost_after_s")) + " s" if k.get("lost_after_s") is not None else "never"
    if not k.get("recovered"):
        return "| %s | %d | %s | %s | no | - | - |" % (world, i, to, lost)
    return "| %s | %d | %s | %s | %s s, %s m%s | %s m, %s rad | %s |" % (
        world, i, to, lost, _f(k["recovered_after_s"]), _f(k["travel_m"]), searches_note(k),
        _f(k["error_m"], "%.3f"), _f(k["error_rad"], "%.3f"),
        "yes" if k["right_place"] else "heading off (position right)"
        if k.get("right_position") else "WRONG PLACE")


KIDNAP_HEADER = ("| world | start | teleported to | lost reported after | found again after "
                 "(sim s, m) | error then | right place |\n|---|---|---|---|---|---|---|")


def summary(world, results):
    """One world's summary line from its runs' figures."""
    n = len(results)
    loc = [r for r in results if r.get("localized")]
    kid = [k for r in results for k in r.get("kidnaps", [])]
    rec = [k for k in kid if k.get("recovered")]
    ates = [r["ate_m"] for r in loc if "ate_m" in r]   # the runs that found themselves

    def worst(vals):
        return max(vals) if vals else math.nan
    return {
        "world": world, "starts": n, "localized": len(loc),
        "worst_after_s": worst([r["after_s"] for r in loc]),
        "worst_travel_m": worst([r["travel_m"] for r in loc]),
        "worst_cpu_s": worst([r["cpu_s"] for r in loc]),
        "ate_median_m": statistics.median(ates) if ates else math.nan,
        "ate_worst_m": worst(ates),
        "kidnaps": len(kid), "recovered": sum(1 for k in rec if k["right_place"]),
        "recovered_position": sum(1 for k in rec if k.get("right_position")),
        "lost_reported": sum(1 for k in kid if k.get("lost_after_s") is not None),
        "worst_recovery_s": worst([k["recovered_after_s"] for k in rec]),
        # Runs with any confident pose at a wrong place (a kidnap's found pose included).
        "wrong_places": sum(1 for r in results if r.get("wrong")),
        "wrong_positions": sum(1 for r in results
                               if any(e > WRONG_XY for _, e, _ in r.get("wrong", []))),
    }


def format_summary(s):
    return ("%s: localized %d of %d (worst %s sim s, %s m of driving, %s CPU s); tracking ATE "
            "median %s m, worst %s m; kidnaps: lost reported %d of %d, found again at the right "
            "place %d of %d (at the right position %d; worst %s sim s); runs with a wrong place: %d (%d off in position, the "
            "rest in heading only)" % (
                s["world"], s["localized"], s["starts"], _f(s["worst_after_s"]),
                _f(s["worst_travel_m"]), _f(s["worst_cpu_s"]), _f(s["ate_median_m"], "%.4f"),
                _f(s["ate_worst_m"], "%.4f"), s["lost_reported"], s["kidnaps"], s["recovered"],
                s["kidnaps"], s["recovered_position"], _f(s["worst_recovery_s"]),
                s["wrong_places"],
                s["wrong_positions"]))


# --- soak -------------------------------------------------------------------

def soak_figures(samples):
    """samples: [(wall s, CPU s, RSS MB)] of the node. CPU as % of one core over the
    whole run, and the RSS slope (MB per hour, least squares) and its range."""
    if len(samples) < 2:
        return {}
    t = np.array([s[0] for s in samples], float)
    cpu = np.array([s[1] for s in samples], float)
    rss = np.array([s[2] for s in samples], float)
    slope = float(np.polyfit(t - t[0], rss, 1)[0]) * 3600.0 if np.ptp(t) > 0 else math.nan
    # The first sample is taken as the node starts, before its first scans.
    steady = float(np.polyfit(t[1:] - t[1], rss[1:], 1)[0]) * 3600.0 \
        if len(t) > 2 and np.ptp(t[1:]) > 0 else math.nan
    span = float(t[-1] - t[0])
    return {"wall_s": span, "cpu_s": float(cpu[-1] - cpu[0]),
            "cpu_percent": 100.0 * float(cpu[-1] - cpu[0]) / span if span > 0 else math.nan,
            "rss_first_mb": float(rss[0]), "rss_last_mb": float(rss[-1]),
            "rss_max_mb": float(rss.max()), "rss_slope_mb_per_h": slope,
            "rss_slope_after_first_mb_per_h": steady}


def soak_rows(samples):
    """Per interval: (minute, CPU % of one core in it, RSS MB at its end)."""
    rows = []
    for a, b in zip(samples, samples[1:]):
        dt = b[0] - a[0]
        rows.append((b[0] - samples[0][0], 100.0 * (b[1] - a[1]) / dt if dt > 0 else math.nan,
                     b[2]))
    return rows
