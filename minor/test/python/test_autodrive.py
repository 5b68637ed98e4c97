"""The route follower drives every shipped world's route without touching anything."""

import glob
import math
import os

import numpy as np
import pytest

from minor.sim.autodrive import RouteFollower, targets_for
from minor.sim.robot import FOOTPRINT_RADIUS
from minor.sim.simulator import SimConfig, Simulator
from minor.sim.world import is_world_file, load_world, parse_world

WORLDS = os.path.join(os.path.dirname(__file__), "..", "..", "worlds")
SHIPPED = sorted(p for p in glob.glob(os.path.join(WORLDS, "*.yaml")) if is_world_file(p))


def test_target_order():
    route = [(0, 0), (1, 0), (1, 1)]
    assert targets_for(route, 1) == [(0, 0), (1, 0), (1, 1), (0, 0)]
    assert targets_for(route, 2) == [(0, 0), (1, 0), (1, 1), (0, 0), (1, 0), (1, 1), (0, 0)]
    with pytest.raises(ValueError):
        targets_for(route, 0)


def test_turns_in_place_then_drives():
    f = RouteFollower([(1.0, 0.0), (2.0, 0.0)])
    v, w = f.command(0.0, 0.0, math.pi / 2)       # facing away by 90 deg
    assert v == 0.0 and w < 0
    v, w = f.command(0.0, 0.0, 0.0)               # facing the goal
    assert v == pytest.approx(0.2) and w == pytest.approx(0.0)


def test_slows_down_near_obstacles():
    world = parse_world("start: [0, 0, 0]\nwalls:\n  - {points: [[0.6, -1], [0.6, 1]]}\n"
                        "route: [[0.3, 0.0], [0.0, 0.3]]\n", "wall.yaml", check_route=False)
    far = RouteFollower([(3.0, 0.0)], linear_speed=0.2)
    near = RouteFollower([(3.0, 0.0)], linear_speed=0.2, world=world)
    assert far.command(0.0, 0.0, 0.0)[0] == pytest.approx(0.2)
    v = near.command(0.0, 0.0, 0.0)[0]
    assert 0.05 <= v < 0.2


def run_route(world, loops=1, limit=2000.0, noise=0.03):
    sim = Simulator(world, SimConfig(seed=5, odom_noise_trans=noise, odom_noise_rot=noise),
                    lidar=None)
    follower = RouteFollower(world.route, loops=loops, world=world)
    min_clear = math.inf
    reached = []
    ctrl_every = int(round(sim.config.rate / 20))   # 20 Hz, like the node
    while not follower.done and sim.time < limit:
        if sim.steps % ctrl_every == 0:
            before = follower.index
            sim.set_cmd(*follower.command(*sim.true_pose))
            if follower.index != before:
                reached.append(sim.true_pose[:2])
        sim.step()
        min_clear = min(min_clear, world.clearance(*sim.true_pose[:2]))
    return sim, follower, min_clear, reached


@pytest.mark.parametrize("path", SHIPPED, ids=[os.path.basename(p) for p in SHIPPED])
def test_route_is_driven_without_collision(path):
    world = load_world(path)
    sim, follower, min_clear, reached = run_route(world)
    assert follower.done, "stuck before waypoint %d at %s" % (follower.index, sim.true_pose)
    assert sim.collisions == 0
    assert min_clear > FOOTPRINT_RADIUS
    # Every waypoint was actually visited, in order, within the tolerance.
    assert len(reached) == len(follower.targets)
    for (x, y), (tx, ty) in zip(reached, follower.targets):
        assert math.hypot(x - tx, y - ty) <= follower.tolerance + 0.02
    # It ends where one loop ends: back at route[0], stopped once commands go quiet.
    assert np.hypot(*(np.array(sim.true_pose[:2]) - world.route[0])) <= 0.15


def test_two_loops_in_the_smallest_world():
    world = load_world(os.path.join(WORLDS, "room.yaml"))
    _, one, _, _ = run_route(world, loops=1)
    sim, two, _, reached = run_route(world, loops=2)
    assert two.done and sim.collisions == 0
    assert len(reached) == 2 * len(one.targets) - 1
