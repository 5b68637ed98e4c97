"""World files: loading, every error message (file:line: what), shipped maps."""

import glob
import os
import subprocess
import sys

import numpy as np
import pytest

from minor import map_io
from minor.sim import raycast
from minor.sim.lds01 import LDS01
from minor.sim.robot import FOOTPRINT_RADIUS, LASER_X
from minor.sim.world import (WorldError, ground_truth_map_path, is_world_file, load_world,
                             map_basename, package_worlds_dir, rasterise, resolve_world,
                             shipped_worlds)

PKG = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
WORLDS = os.path.join(PKG, "worlds")
SHIPPED = sorted(p for p in glob.glob(os.path.join(WORLDS, "*.yaml")) if is_world_file(p))
NAMES = [os.path.splitext(os.path.basename(p))[0] for p in SHIPPED]

GOOD = """\
name: test room
resolution: 0.05
start: [-1.5, 0.0, 0.0]
walls:
  - points: [[-2.5, -2.0], [2.5, -2.0], [2.5, 2.0], [-2.5, 2.0]]
    closed: true
pillars:
  - {centre: [0.0, 1.6], radius: 0.2}
boxes:
  - {centre: [1.0, -1.0], size: [0.6, 0.4], yaw: 0.3}
route:
  - [-1.5, -1.0]
  - [1.5, 0.0]
  - [-1.0, 1.2]
"""


def line_of(text, needle):
    for i, line in enumerate(text.splitlines(), 1):
        if needle in line:
            return i
    raise AssertionError("%r not in the text" % needle)


def write(tmp_path, text, name="room.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_shipped_worlds_present():
    assert {"turtlebot3_world", "turtlebot3_house", "room", "corridor_loop"} <= set(NAMES)


def test_good_world_loads(tmp_path):
    w = load_world(write(tmp_path, GOOD))
    assert w.name == "test room" and w.frame == "world"
    assert w.start == (-1.5, 0.0, 0.0)
    assert w.segments.shape == (4 + 4, 4)            # the polygon and the box sides
    assert w.circles.tolist() == [[0.0, 1.6, 0.2]]
    assert w.route.tolist() == [[-1.5, -1.0], [1.5, 0.0], [-1.0, 1.2]]
    assert w.route_lines == [12, 13, 14]
    assert w.clearance(0.0, 2.0) == pytest.approx(0.0)
    assert w.clearance(0.0, 1.0) == pytest.approx(0.4)
    assert w.collides(0.0, 1.35) and not w.collides(0.0, 1.25)


def test_name_defaults_to_the_file_name(tmp_path):
    w = load_world(write(tmp_path, GOOD.replace("name: test room\n", ""), "kitchen.yaml"))
    assert w.name == "kitchen"


# (replace this, with that, error on the line containing marker, message part)
ERRORS = [
    ("size: [0.6, 0.4]", "size: [0.6, -0.4]", "size:", "box 'size' must be two positive numbers"),
    ("size: [0.6, 0.4]", "size: [0.6]", "size:", "box 'size' must be two positive numbers"),
    ("size: [0.6, 0.4]", "size: [0.6, 0.4], colour: red", "colour",
     "unknown key 'colour' in box (allowed: centre, size, yaw)"),
    ("yaw: 0.3", "yaw: north", "yaw:", "box 'yaw' (radians) must be a number"),
    ("{centre: [1.0, -1.0], ", "{", "size:", "box is missing 'centre'"),
    ("radius: 0.2", "radius: 0", "radius", "pillar 'radius' must be a positive number"),
    ("radius: 0.2", "radius: .inf", "radius", "pillar 'radius' must be a positive number"),
    ("centre: [0.0, 1.6]", "centre: [0.0, 1.6, 2.0]", "radius",
     "pillar 'centre' must be [x, y] (two numbers)"),
    ("resolution: 0.05", "resolution: -0.05", "resolution",
     "world 'resolution' must be a positive number"),
    ("resolution: 0.05", "resolutoin: 0.05", "resolutoin",
     "unknown key 'resolutoin' in world"),
    ("name: test room", "name: test room\nname: again", "name: again",
     "duplicate key 'name' in world"),
    ("start: [-1.5, 0.0, 0.0]", "start: [-1.5, 0.0]", "start:",
     "world 'start' must be [x, y, yaw] (three numbers)"),
    ("start: [-1.5, 0.0, 0.0]", "start: [-2.45, 0.0, 0.0]", "start:",
     "start pose (-2.45, 0.00) is 0.050 m from an obstacle"),
    ("    closed: true", "    closed: maybe", "closed:", "wall 'closed' must be true or false"),
    ("    closed: true", "    closed: true\n    height: 1", "height",
     "unknown key 'height' in wall (allowed: points, closed)"),
    ("[2.5, -2.0], [2.5, 2.0]", "[2.5, -2.0], [2.5, -2.0], [2.5, 2.0]", "points:",
     "wall 'points' has a zero-length segment"),
    ("[2.5, -2.0], [2.5, 2.0]", "[2.5, -2.0, 1], [2.5, 2.0]", "points:",
     "wall point must be [x, y] (two numbers)"),
    ("  - [1.5, 0.0]\n", "  - [1.5]\n", "[1.5]", "route waypoint must be [x, y] (two numbers)"),
    ("  - [1.5, 0.0]\n", "  - [2.45, 0.0]\n", "[2.45, 0.0]",
     "route waypoint 2 (2.45, 0.00) is 0.050 m from an obstacle; the burger needs 0.155 m"),
    ("  - [1.5, 0.0]\n", "  - [1.5, 0.0]\n  - [-0.5, 0.0]\n  - [0.5, 1.8]\n", "[0.5, 1.8]",
     "route leg from waypoint 3 to waypoint 4 passes"),
    ("route:\n  - [-1.5, -1.0]", "route:\n  - [1.0, -1.0]", "  - [1.0, -1.0]",
     "route leg from the start to waypoint 1 passes"),
    ("  - [1.5, 0.0]\n  - [-1.0, 1.2]\n", "", "  - [-1.5, -1.0]",
     "world 'route' must be a list of at least 2 [x, y] waypoints"),
    ("boxes:\n  - {", "boxes:\n  - 3\n  - {", "  - 3", "box must be a mapping"),
]


@pytest.mark.parametrize("old,new,marker,message", ERRORS, ids=[e[3][:40] for e in ERRORS])
def test_error_names_file_line_and_problem(tmp_path, old, new, marker, message):
    assert old in GOOD
    text = GOOD.replace(old, new, 1)
    path = write(tmp_path, text)
    with pytest.raises(WorldError) as err:
        load_world(path)
    line = line_of(text, marker)
    assert str(err.value).startswith("%s:%d: " % (path, line)), str(err.value)
    assert message in str(err.value)


def test_the_issue_example_message(tmp_path):
    text = GOOD.replace("size: [0.6, 0.4]", "size: [0, 0.4]")
    with pytest.raises(WorldError, match=r"room\.yaml:10: box 'size' must be two positive "
                                         r"numbers$"):
        load_world(write(tmp_path, text))


@pytest.mark.parametrize("text,line,message", [
    ("", 1, "the world file is empty"),
    ("- 1\n- 2\n", 1, "world must be a mapping"),
    ("start: [0, 0, 0]\nroute: [[1, 1], [2, 2]\n", 3, "invalid YAML"),
    ("start: [0, 0, 0]\nwalls: []\nroute: [[1, 0], [0, 1]]\n", 1,
     "world has no walls, pillars or boxes"),
    ("walls:\n  - {points: [[0, 0], [1, 0]]}\nroute: [[1, 0], [0, 1]]\n", 1,
     "world is missing 'start'"),
    ("start: [0, 0, 0]\nwalls:\n  - {points: [[0, 0], [1, 0]], closed: true}\n"
     "route: [[1, 0], [0, 1]]\n", 3, "a closed wall needs at least 3 points"),
    ("3: x\n", 1, "world has a non-text key"),
    ("start: [0, 0, 0]\nwalls: 3\nroute: [[1, 0], [0, 1]]\n", 2,
     "world 'walls' must be a list of walls"),
    ("start: [0, 0, 0]\npillars:\n  - {centre: [2, 2]}\nroute: [[1, 0], [0, 1]]\n", 3,
     "pillar is missing 'radius'"),
])
def test_more_errors(tmp_path, text, line, message):
    path = write(tmp_path, text, "bad.yaml")
    with pytest.raises(WorldError) as err:
        load_world(path)
    assert str(err.value).startswith("%s:%d: " % (path, line)), str(err.value)
    assert message in str(err.value)


def test_missing_file_is_a_world_error(tmp_path):
    with pytest.raises(WorldError, match="nothere.yaml:1: cannot read"):
        load_world(str(tmp_path / "nothere.yaml"))


def test_unenclosed_world_is_refused_by_the_rasteriser(tmp_path):
    text = "start: [0, 0, 0]\nwalls:\n  - {points: [[-1, -1], [1, -1], [1, 1]]}\n" \
           "route: [[0.5, 0.3], [0.0, 0.5]]\n"
    world = load_world(write(tmp_path, text, "open.yaml"))
    with pytest.raises(WorldError, match="open.yaml:1: .*not enclosed"):
        rasterise(world)


# --- shipped worlds -----------------------------------------------------------

@pytest.fixture(scope="module", params=SHIPPED, ids=NAMES)
def shipped(request):
    world = load_world(request.param)
    occ, spec = rasterise(world)
    return request.param, world, occ, spec


def test_sizes_and_start_poses():
    w = {n: load_world(p) for n, p in zip(NAMES, SHIPPED)}

    def extent(world):
        x0, y0, x1, y1 = world.bounds()
        return x1 - x0, y1 - y0

    tw = w["turtlebot3_world"]
    assert tw.start == (-2.0, -0.5, 0.0)
    assert len(tw.circles) == 9 and np.allclose(tw.circles[:, 2], 0.15)
    xs = np.unique(np.round(tw.circles[:, 0], 3))
    assert np.allclose(np.diff(xs), 1.1)
    assert 4.3 <= min(extent(tw)) <= 5.5
    assert extent(w["turtlebot3_house"]) == pytest.approx((10.0, 7.0), abs=0.5)
    assert extent(w["room"]) == pytest.approx((5.0, 4.0), abs=0.3)
    assert extent(w["corridor_loop"]) == pytest.approx((15.0, 11.0), abs=0.3)


def test_shipped_maps_match_regeneration(shipped, tmp_path):
    path, world, occ, spec = shipped
    base = map_basename(path)
    assert base == os.path.join(WORLDS, world.name + "_map")
    fresh = str(tmp_path / os.path.basename(base))
    map_io.write_map(fresh, occ, spec.resolution, spec.origin)
    for ext in (".pgm", ".yaml"):
        with open(base + ext, "rb") as a, open(fresh + ext, "rb") as b:
            assert a.read() == b.read(), \
                "%s%s is stale: rosrun minor make_world_maps regenerates it" % (base, ext)
    loaded = map_io.load_map(base + ".yaml")
    assert np.array_equal(loaded.occupancy, occ)
    assert loaded.resolution == pytest.approx(world.resolution)
    assert loaded.origin == pytest.approx(spec.origin, abs=1e-6)


def test_worlds_resolve_by_path_or_name(tmp_path, monkeypatch):
    worlds = package_worlds_dir()
    assert os.path.realpath(worlds) == os.path.realpath(WORLDS)
    assert [os.path.realpath(p) for p in shipped_worlds()] == \
        [os.path.realpath(p) for p in SHIPPED]
    room = os.path.join(worlds, "room.yaml")
    assert resolve_world("room") == room
    assert resolve_world("room.yaml") == room
    own = tmp_path / "room.yaml"
    own.write_text(GOOD)
    assert resolve_world(str(own)) == str(own)   # a path wins over a shipped name
    monkeypatch.chdir(tmp_path)
    assert resolve_world("room.yaml") == "room.yaml"
    (tmp_path / "corridor_loop").mkdir()   # a folder is not a world file
    assert resolve_world("corridor_loop") == os.path.join(worlds, "corridor_loop.yaml")
    # Unknown: returned as given, so that the error names it.
    assert resolve_world("no_such_world") == "no_such_world"
    with pytest.raises(WorldError, match="^no_such_world:1: cannot read"):
        load_world(resolve_world("no_such_world"))


def test_ground_truth_map_beside_world():
    for path in shipped_worlds():
        gt = ground_truth_map_path(path)
        assert gt == map_basename(path) + ".yaml" and os.path.isfile(gt)
    assert ground_truth_map_path("/a/b/room.yaml") == "/a/b/room_map.yaml"


def test_make_world_maps_check_mode():
    script = os.path.join(PKG, "scripts", "make_world_maps")
    env = dict(os.environ, PYTHONPATH=os.path.join(PKG, "src"))
    res = subprocess.run([sys.executable, script, "--check"], capture_output=True, text=True,
                         env=env)
    assert res.returncode == 0, res.stdout + res.stderr
    assert res.stdout.count("up to date") == len(SHIPPED)


def test_map_cells(shipped):
    _, world, occ, spec = shipped
    m = map_io.MapData(occ, spec.resolution, spec.origin)

    def cell(x, y):
        r, c = m.world_to_cell(x, y)
        return occ[r, c]

    assert cell(*world.start[:2]) == 0
    for x, y in world.route:
        assert cell(x, y) == 0
    for cx, cy, r in world.circles:
        for dx, dy in ((r, 0), (-r, 0), (0, r), (0, -r)):
            assert cell(cx + dx, cy + dy) == 100, "pillar boundary not occupied"
        if r >= 2 * spec.resolution:
            assert cell(cx, cy) == -1, "a pillar's inside is unknown"
        assert cell(cx + r + 0.1, cy) == 0 or world.clearance(cx + r + 0.1, cy) < 0.1
    # Every wall and box side: points along it are occupied.
    for ax, ay, bx, by in world.segments:
        s = np.linspace(0, 1, 25)
        assert np.all(cell(ax + s * (bx - ax), ay + s * (by - ay)) == 100)
    # Free cells keep away from obstacles: none is closer than a cell diagonal.
    xs, ys = m.cell_centres()
    free = occ == 0
    assert np.all(world.clearance(xs[free], ys[free]) > 0)
    # Outside the map's frame of walls is unknown.
    assert occ[0, 0] == -1 and occ[-1, -1] == -1


def test_routes_keep_walls_in_lidar_range(shipped):
    """SLAM needs features: along the route most beams must see something."""
    _, world, _, _ = shipped
    pts = np.vstack([world.start[:2], world.route, world.route[:1]])
    lid = LDS01()
    worst = 1.0
    for a, b in zip(pts[:-1], pts[1:]):
        heading = np.arctan2(*(b - a)[::-1])
        for s in np.linspace(0, 1, 8):
            x, y = a + s * (b - a)
            lx, ly = x + LASER_X * np.cos(heading), y + LASER_X * np.sin(heading)
            d = raycast.cast(np.full(360, lx), np.full(360, ly), heading + lid.angles,
                             world.segments, world.circles, max_range=lid.range_max)
            worst = min(worst, np.mean(np.isfinite(d) & (d >= lid.range_min)))
    assert worst >= 0.4


def test_routes_are_clear_of_obstacles(shipped):
    """Independent of the loader's check: sample every leg finely."""
    _, world, _, _ = shipped
    pts = np.vstack([world.start[:2], world.route, world.route[:1]])
    for a, b in zip(pts[:-1], pts[1:]):
        s = np.linspace(0, 1, 400)[:, None]
        line = a + s * (b - a)
        assert world.clearance(line[:, 0], line[:, 1]).min() > FOOTPRINT_RADIUS + 0.05
