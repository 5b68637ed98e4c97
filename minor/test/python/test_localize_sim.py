"""The pure parts of the simulated-world localization benchmark (minor.localize_sim):
start and kidnap poses in free space, the drive onto the route, the scoring of a
run against the truth, and the soak's figures."""

import math

import numpy as np
import pytest

from minor import localize_sim as ls
from minor.sim.world import load_world, resolve_world
from minor.trajectory import se2_compose, se2_inverse


@pytest.fixture(scope="module", params=["turtlebot3_house", "turtlebot3_world"])
def free(request):
    return ls.FreeSpace(load_world(resolve_world(request.param)))


def test_sampled_poses_are_free_far_from_walls_and_seeded(free):
    a = [free.sample_pose(np.random.default_rng(3)) for _ in range(1)]
    rng = np.random.default_rng(3)
    poses = [free.sample_pose(rng) for _ in range(30)]
    assert poses[0] == a[0]                       # the same seed, the same start
    assert len(set(poses)) == 30
    for x, y, yaw in poses:
        assert free.world.clearance(x, y) >= ls.START_CLEARANCE
        assert free.clear[free.cell(x, y)] > -np.inf   # inside, reachable from the start
        assert -math.pi <= yaw <= math.pi
    # Spread over the world, not in one corner.
    xs = [p[0] for p in poses]
    xmin, _, xmax, _ = free.world.bounds()
    assert max(xs) - min(xs) > 0.4 * (xmax - xmin)


def test_kidnap_pose_keeps_its_distance(free):
    rng = np.random.default_rng(5)
    here = free.sample_pose(rng)
    for _ in range(20):
        to = free.sample_pose(rng, away_from=here, min_distance=2.0)
        assert math.hypot(to[0] - here[0], to[1] - here[1]) >= 2.0


def test_drive_onto_route_keeps_clear_and_joins_the_route(free):
    rng = np.random.default_rng(11)
    route = [tuple(p) for p in free.world.route.tolist()]
    for _ in range(8):
        pose = free.sample_pose(rng)
        legs = free.drive_onto_route(pose, free.world.route, loops=2)
        assert set(legs[-len(route):]) == set(route)       # then round the route
        first_clear = min(ls.DRIVE_CLEARANCE, 0.9 * free.world.clearance(*pose[:2]))
        points = [pose[:2]] + legs
        for n, (a, b) in enumerate(zip(points, points[1:])):
            if tuple(a) in route and tuple(b) in route:
                continue   # the world's own legs, checked by its loader
            assert free.leg_is_clear(a, b, first_clear if n == 0 else 0.99 * first_clear), \
                "leg %s -> %s hits a wall" % (a, b)


def _run(truth_fn, pose_fn, t_end=40.0, kidnaps=(), states=None):
    """A synthetic run: truth at 50 Hz, poses at 5 Hz from pose_fn(t, truth) or None."""
    truth = [(t,) + truth_fn(t) for t in np.arange(0.0, t_end, 0.02)]
    poses = []
    for t in np.arange(0.1, t_end, 0.2):
        p = pose_fn(t, truth_fn(t))
        if p is not None:
            poses.append((t,) + p)
    return {"truth": truth, "poses": poses, "states": states or [], "t0": 0.0,
            "kidnaps": list(kidnaps), "cpu": {"first_scan": 1.0, "localized": 1.4},
            "end": t_end, "start": truth_fn(0.0)}


M2W = (1.0, -2.0, 0.3)   # the map frame in the world
W2M = tuple(se2_inverse(np.array(M2W)))


def to_map(p):
    return tuple(se2_compose(np.array([W2M]), np.array([p]))[0])


def line(t):
    return (0.2 * t, 0.0, 0.0)


def test_localized_tracking_and_no_wrong_place():
    def pose(t, world):
        if t < 5.0:
            return None                                  # searching: no pose
        x, y, yaw = to_map(world)
        return (x + 0.01, y, yaw, 0.01)
    r = ls.score_run(_run(line, pose), M2W)
    assert r["localized"]
    assert r["after_s"] == pytest.approx(5.1, abs=1e-6)
    assert r["travel_m"] == pytest.approx(1.0, abs=0.03)
    assert r["error_m"] == pytest.approx(0.01, abs=1e-6)
    assert r["cpu_s"] == pytest.approx(0.4)
    assert r["map_frame_median_m"] == pytest.approx(0.01, abs=1e-6)
    assert r["ate_m"] < 0.001       # a constant offset is taken out by the SE(2) fit
    assert r["wrong"] == []
    s = ls.summary("w", [r])
    assert (s["localized"], s["wrong_places"]) == (1, 0)


def test_a_confident_pose_at_a_wrong_place_is_counted():
    def pose(t, world):
        if t < 5.0:
            return None
        x, y, yaw = to_map(world)
        return (x + (1.0 if 10.0 < t < 11.0 else 0.0), y, yaw, 0.01)
    r = ls.score_run(_run(line, pose), M2W)
    assert len(r["wrong"]) == 5
    assert ls.summary("w", [r])["wrong_places"] == 1
    # A pose that says "lost" (large variance) is not confident: not a wrong place.

    def lost_pose(t, world):
        x, y, yaw = to_map(world)
        return (x + (1.0 if 10.0 < t < 11.0 else 0.0), y, yaw,
                1e4 if 10.0 < t < 11.0 else 0.01)
    assert ls.score_run(_run(line, lost_pose), M2W)["wrong"] == []


def test_never_localized():
    r = ls.score_run(_run(line, lambda t, w: None), M2W)
    assert not r["localized"]
    assert r["travel_m"] == pytest.approx(8.0, abs=0.05)
    assert ls.summary("w", [r])["localized"] == 0


def kidnapped(t):
    return (0.2 * t, 0.0, 0.0) if t < 20.0 else (5.0 + 0.2 * (t - 20.0), 3.0, 0.0)


def _kidnap_run(found_at):
    """Tracking; a jump at 20 s; the node keeps the old track until lost at 22.5 s,
    then no confident pose until 26 s, then ``found_at(t, world)``."""
    def pose(t, world):
        if t < 20.0:
            return to_map(world) + (0.01,)
        if t < 22.5:
            return to_map(kidnapped(19.9)) + (0.01,)      # still believes the old place
        if t < 26.0:
            return to_map(world) + (1e4,)                  # lost: "anywhere"
        return found_at(t, world)
    states = [(0.0, "searching"), (0.3, "tracking"), (22.5, "lost"), (26.0, "tracking")]
    return _run(kidnapped, pose, kidnaps=[{"t": 20.0, "to": (5.0, 3.0, 0.0), "cpu_jump": 2.0,
                                           "cpu_recovered": 2.5}], states=states)


def test_kidnap_found_again_at_the_right_place():
    r = ls.score_run(_kidnap_run(lambda t, w: to_map(w) + (0.01,)), M2W)
    (k,) = r["kidnaps"]
    assert k["lost_after_s"] == pytest.approx(2.5)
    assert k["recovered"] and k["right_place"]
    assert k["recovered_after_s"] == pytest.approx(6.1, abs=1e-6)
    assert k["cpu_s"] == pytest.approx(0.5)
    assert r["wrong"] == []          # the poses between the jump and "lost" are not scored
    assert "tracked_s" in r and r["tracked_s"] < 20.0   # tracking scored before the jump only
    s = ls.summary("w", [r])
    assert (s["kidnaps"], s["recovered"], s["lost_reported"]) == (1, 1, 1)


def test_kidnap_found_again_at_a_wrong_place():
    def elsewhere(t, w):
        x, y, yaw = to_map(w)
        return (x + 2.0, y, yaw, 0.01)
    r = ls.score_run(_kidnap_run(elsewhere), M2W)
    (k,) = r["kidnaps"]
    assert k["recovered"] and not k["right_place"]
    assert r["wrong"]
    s = ls.summary("w", [r])
    assert (s["recovered"], s["wrong_places"]) == (0, 1)


def test_kidnap_never_noticed():
    def keeps_old(t, w):
        return to_map(kidnapped(19.9)) + (0.01,) if t >= 20.0 else to_map(w) + (0.01,)
    run = _run(kidnapped, keeps_old, kidnaps=[{"t": 20.0, "to": (5.0, 3.0, 0.0)}],
               states=[(0.0, "tracking")])
    r = ls.score_run(run, M2W)
    (k,) = r["kidnaps"]
    assert k["lost_after_s"] is None and not k["recovered"]
    assert r["wrong"]                # confident at the old place: a wrong place
    assert "never" in ls.kidnap_row("w", 0, k)


def test_soak_figures():
    # 1 % of a core, RSS growing 1 MB per hour.
    samples = [(60.0 * i, 0.6 * i, 20.0 + i / 60.0) for i in range(61)]
    f = ls.soak_figures(samples)
    assert f["cpu_percent"] == pytest.approx(1.0)
    assert f["rss_slope_mb_per_h"] == pytest.approx(1.0)
    rows = ls.soak_rows(samples)
    assert len(rows) == 60 and rows[0][1] == pytest.approx(1.0)
    flat = ls.soak_figures([(60.0 * i, 0.0, 30.0) for i in range(10)])
    assert flat["rss_slope_mb_per_h"] == pytest.approx(0.0, abs=1e-9)
    # A start-up step before the first minute, flat after it.
    step = ls.soak_figures([(0.0, 0.0, 20.0)] + [(60.0 * i, 0.0, 25.0) for i in range(1, 10)])
    assert step["rss_slope_mb_per_h"] > 1.0
    assert step["rss_slope_after_first_mb_per_h"] == pytest.approx(0.0, abs=1e-9)


def test_given_an_initialpose_is_not_localized_but_still_tracked():
    def pose(t, world):
        return None if t < 10.0 else to_map(world) + (0.01,)
    run = _run(line, pose)
    run["seeded_at"] = 10.0
    r = ls.score_run(run, M2W)
    assert not r["localized"] and r["seeded"]
    assert r["end_s"] == pytest.approx(10.0)
    assert r["map_frame_median_m"] == pytest.approx(0.0, abs=1e-6)   # tracking still scored
    s = ls.summary("w", [r])
    assert s["localized"] == 0 and math.isnan(s["ate_median_m"])
    assert "initialpose" in ls.start_row("w", 0, r)
