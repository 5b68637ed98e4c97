"""World files: YAML descriptions of 2D worlds, validated, and their ground-truth maps.

Format (all lengths in metres, angles in radians, REP-103 axes)::

    name: room                # optional; default: the file name without .yaml
    frame: world              # optional; the world's tf frame (ground truth)
    resolution: 0.05          # optional; m/cell of the rasterised ground-truth map
    margin: 0.5               # optional; m of map border around the geometry
    description: "..."        # optional free text
    start: [x, y, yaw]        # required; the robot's initial pose
    walls:                    # thin walls: polylines, or polygons if closed
      - {points: [[x, y], [x, y], ...], closed: false}
    pillars:                  # round solids
      - {centre: [x, y], radius: r}
    boxes:                    # rectangular solids
      - {centre: [x, y], size: [length_x, width_y], yaw: 0.0}
    route:                    # required; autodrive's waypoints, driven as a loop
      - [x, y]

At least one wall, pillar or box is required; unknown keys are errors. The
start pose, every waypoint and every straight leg of the route (start -> first
waypoint, each waypoint -> next, last -> first) must keep the burger's round
footprint plus ROUTE_MARGIN clear of obstacles. Errors raise WorldError with
"file:line: what is wrong", the line taken from the YAML node marks.

Ground-truth map (rasterise()): cells have the world resolution and are
centred on multiples of it (so walls on round coordinates are one cell thick).
A cell is occupied (100) when a wall, a pillar's circle or a box's outline
passes through it; free (0) when it is reachable from the start pose through
unoccupied cells (4-connected); unknown (-1) otherwise, i.e. inside solid
pillars and boxes beyond their boundary cells, and outside the outer walls.
That is what a perfect laser mapper could know.
"""

import glob
import math
import os
from dataclasses import dataclass, field

import numpy as np
import yaml

from .robot import FOOTPRINT_RADIUS

ROUTE_MARGIN = 0.05   # m of clearance beyond the footprint that routes must keep

_TOP_KEYS = ("name", "frame", "resolution", "margin", "description", "start",
             "walls", "pillars", "boxes", "route")


class WorldError(ValueError):
    """A world file is malformed; the message starts with "file:line:"."""


@dataclass
class World:
    path: str
    name: str
    frame: str
    resolution: float
    margin: float
    start: tuple                    # (x, y, yaw)
    route: np.ndarray               # (N, 2) waypoints
    segments: np.ndarray            # (M, 4) x1, y1, x2, y2: walls and box sides
    circles: np.ndarray             # (K, 3) cx, cy, r: pillars
    description: str = ""
    route_lines: list = field(default_factory=list)   # YAML line of each waypoint

    def bounds(self):
        """(xmin, ymin, xmax, ymax) of all geometry."""
        xs = [self.segments[:, 0], self.segments[:, 2],
              self.circles[:, 0] - self.circles[:, 2],
              self.circles[:, 0] + self.circles[:, 2]]
        ys = [self.segments[:, 1], self.segments[:, 3],
              self.circles[:, 1] - self.circles[:, 2],
              self.circles[:, 1] + self.circles[:, 2]]
        xs = np.concatenate(xs)
        ys = np.concatenate(ys)
        return float(xs.min()), float(ys.min()), float(xs.max()), float(ys.max())

    def clearance(self, x, y):
        """Distance (m) from each point to the nearest obstacle surface.

        Negative inside a pillar. Works on scalars or arrays of points.
        """
        px = np.atleast_1d(np.asarray(x, dtype=float))[:, None]
        py = np.atleast_1d(np.asarray(y, dtype=float))[:, None]
        best = np.full(px.shape[0], np.inf)
        if len(self.segments):
            ax, ay, bx, by = self.segments.T
            ex, ey = bx - ax, by - ay
            t = ((px - ax) * ex + (py - ay) * ey) / (ex * ex + ey * ey)
            t = np.clip(t, 0.0, 1.0)
            d = np.hypot(px - (ax + t * ex), py - (ay + t * ey))
            best = np.minimum(best, d.min(axis=1))
        if len(self.circles):
            cx, cy, r = self.circles.T
            d = np.hypot(px - cx, py - cy) - r
            best = np.minimum(best, d.min(axis=1))
        return best if np.ndim(x) else float(best[0])

    def collides(self, x, y, radius=FOOTPRINT_RADIUS):
        """True if a round footprint of that radius at (x, y) touches an obstacle."""
        return self.clearance(x, y) < radius


# ---------------------------------------------------------------------------
# Loading with line numbers: compose the YAML (nodes keep their marks), then
# check each node and convert it ourselves.

class _Parser:
    def __init__(self, path):
        self.path = path
        self._constructor = yaml.constructor.SafeConstructor()

    def fail(self, node, what):
        line = node.start_mark.line + 1 if node is not None else 1
        raise WorldError("%s:%d: %s" % (self.path, line, what))

    def mapping(self, node, allowed, required, what):
        """Check a mapping node's keys; returns {key: value node} in file order."""
        if not isinstance(node, yaml.MappingNode):
            self.fail(node, "%s must be a mapping (key: value)" % what)
        out = {}
        for key_node, value_node in node.value:
            key = key_node.value if isinstance(key_node, yaml.ScalarNode) else None
            if not isinstance(key, str) or key_node.tag != "tag:yaml.org,2002:str":
                self.fail(key_node, "%s has a non-text key" % what)
            if key in out:
                self.fail(key_node, "duplicate key '%s' in %s" % (key, what))
            if key not in allowed:
                self.fail(key_node, "unknown key '%s' in %s (allowed: %s)"
                          % (key, what, ", ".join(allowed)))
            out[key] = value_node
        for key in required:
            if key not in out:
                self.fail(node, "%s is missing '%s'" % (what, key))
        return out

    def value(self, node):
        return self._constructor.construct_object(node, deep=True)

    def is_number(self, node):
        return (isinstance(node, yaml.ScalarNode)
                and node.tag in ("tag:yaml.org,2002:int", "tag:yaml.org,2002:float")
                and math.isfinite(self.value(node)))

    def number(self, node, what, positive=False):
        if not self.is_number(node) or (positive and self.value(node) <= 0):
            self.fail(node, "%s must be a %snumber" % (what, "positive " if positive else ""))
        return float(self.value(node))

    def numbers(self, node, count, what, positive=False):
        """A sequence of exactly count finite numbers, or a WorldError saying what."""
        ok = (isinstance(node, yaml.SequenceNode) and len(node.value) == count
              and all(self.is_number(n) for n in node.value))
        if ok:
            vals = [float(self.value(n)) for n in node.value]
            ok = not positive or all(v > 0 for v in vals)
        if not ok:
            self.fail(node, what)
        return vals

    def text(self, node, what):
        if not (isinstance(node, yaml.ScalarNode) and node.tag == "tag:yaml.org,2002:str"
                and node.value.strip()):
            self.fail(node, "%s must be a non-empty text" % what)
        return node.value

    def sequence(self, node, what, min_len=0):
        if not isinstance(node, yaml.SequenceNode) or len(node.value) < min_len:
            self.fail(node, what)
        return node.value


def _box_segments(cx, cy, sx, sy, yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    corners = [(cx + c * dx - s * dy, cy + s * dx + c * dy)
               for dx, dy in ((sx / 2, sy / 2), (-sx / 2, sy / 2),
                              (-sx / 2, -sy / 2), (sx / 2, -sy / 2))]
    return [corners[i] + corners[(i + 1) % 4] for i in range(4)]


def load_world(path, check_route=True):
    """Read and validate a world file; returns a World or raises WorldError."""
    try:
        with open(path) as f:
            text = f.read()
    except OSError as e:
        raise WorldError("%s:1: cannot read the world file: %s" % (path, e.strerror))
    return parse_world(text, path, check_route)


def parse_world(text, path="<world>", check_route=True):
    """Validate world YAML text; path only names the file in error messages."""
    p = _Parser(path)
    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None) or getattr(e, "context_mark", None)
        line = mark.line + 1 if mark is not None else 1
        problem = getattr(e, "problem", None) or str(e)
        raise WorldError("%s:%d: invalid YAML: %s" % (path, line, problem))
    if root is None:
        raise WorldError("%s:1: the world file is empty" % path)
    top = p.mapping(root, _TOP_KEYS, ("start", "route"), "world")

    name = os.path.splitext(os.path.basename(path))[0]
    if "name" in top:
        name = p.text(top["name"], "world 'name'")
    frame = p.text(top["frame"], "world 'frame'") if "frame" in top else "world"
    description = p.text(top["description"], "world 'description'") \
        if "description" in top else ""
    resolution = p.number(top["resolution"], "world 'resolution'", positive=True) \
        if "resolution" in top else 0.05
    margin = p.number(top["margin"], "world 'margin'") if "margin" in top else 0.5
    if margin < 0:
        p.fail(top["margin"], "world 'margin' must be >= 0")
    start = tuple(p.numbers(top["start"], 3, "world 'start' must be [x, y, yaw] (three numbers)"))

    segments = []
    if "walls" in top:
        for wall in p.sequence(top["walls"], "world 'walls' must be a list of walls"):
            w = p.mapping(wall, ("points", "closed"), ("points",), "wall")
            pts_nodes = p.sequence(w["points"], "wall 'points' must be a list of at least "
                                   "2 [x, y] points", min_len=2)
            pts = [p.numbers(n, 2, "wall point must be [x, y] (two numbers)") for n in pts_nodes]
            closed = False
            if "closed" in w:
                closed = p.value(w["closed"])
                if not isinstance(closed, bool):
                    p.fail(w["closed"], "wall 'closed' must be true or false")
            if closed and len(pts) < 3:
                p.fail(w["points"], "a closed wall needs at least 3 points")
            pairs = list(zip(range(len(pts) - 1), range(1, len(pts))))
            if closed:
                pairs.append((len(pts) - 1, 0))
            for i, j in pairs:
                if pts[i] == pts[j]:
                    p.fail(pts_nodes[j], "wall 'points' has a zero-length segment "
                           "(the same point twice in a row)")
                segments.append(tuple(pts[i]) + tuple(pts[j]))

    circles = []
    if "pillars" in top:
        for pillar in p.sequence(top["pillars"], "world 'pillars' must be a list of pillars"):
            m = p.mapping(pillar, ("centre", "radius"), ("centre", "radius"), "pillar")
            cx, cy = p.numbers(m["centre"], 2, "pillar 'centre' must be [x, y] (two numbers)")
            r = p.number(m["radius"], "pillar 'radius'", positive=True)
            circles.append((cx, cy, r))

    if "boxes" in top:
        for box in p.sequence(top["boxes"], "world 'boxes' must be a list of boxes"):
            m = p.mapping(box, ("centre", "size", "yaw"), ("centre", "size"), "box")
            cx, cy = p.numbers(m["centre"], 2, "box 'centre' must be [x, y] (two numbers)")
            sx, sy = p.numbers(m["size"], 2, "box 'size' must be two positive numbers",
                               positive=True)
            yaw = p.number(m["yaw"], "box 'yaw' (radians)") if "yaw" in m else 0.0
            segments.extend(_box_segments(cx, cy, sx, sy, yaw))

    if not segments and not circles:
        p.fail(root, "world has no walls, pillars or boxes")

    route_nodes = p.sequence(top["route"], "world 'route' must be a list of at least "
                             "2 [x, y] waypoints", min_len=2)
    route = [p.numbers(n, 2, "route waypoint must be [x, y] (two numbers)") for n in route_nodes]

    world = World(path=path, name=name, frame=frame, resolution=resolution, margin=margin,
                  start=start, route=np.array(route, dtype=float).reshape(-1, 2),
                  segments=np.array(segments, dtype=float).reshape(-1, 4),
                  circles=np.array(circles, dtype=float).reshape(-1, 3),
                  description=description,
                  route_lines=[n.start_mark.line + 1 for n in route_nodes])

    c = world.clearance(start[0], start[1])
    if c < FOOTPRINT_RADIUS:
        p.fail(top["start"], "start pose (%.2f, %.2f) is %.3f m from an obstacle: the "
               "burger (radius %.3f m) would collide" % (start[0], start[1], c, FOOTPRINT_RADIUS))
    if check_route:
        _check_route(p, world, route_nodes)
    return world


def _check_route(p, world, route_nodes):
    need = FOOTPRINT_RADIUS + ROUTE_MARGIN
    pts = world.route
    for i, (x, y) in enumerate(pts):
        c = world.clearance(x, y)
        if c < need:
            p.fail(route_nodes[i], "route waypoint %d (%.2f, %.2f) is %.3f m from an obstacle; "
                   "the burger needs %.3f m" % (i + 1, x, y, c, need))
    legs = [(np.array(world.start[:2]), pts[0], "the start", "waypoint 1", route_nodes[0])]
    for i in range(len(pts)):
        j = (i + 1) % len(pts)
        legs.append((pts[i], pts[j], "waypoint %d" % (i + 1), "waypoint %d" % (j + 1),
                     route_nodes[j]))
    for a, b, na, nb, node in legs:
        n = max(2, int(math.ceil(np.hypot(*(b - a)) / 0.01)) + 1)
        s = np.linspace(0.0, 1.0, n)[:, None]
        line = a + s * (b - a)
        c = world.clearance(line[:, 0], line[:, 1])
        k = int(np.argmin(c))
        if c[k] < need:
            p.fail(node, "route leg from %s to %s passes %.3f m from an obstacle at "
                   "(%.2f, %.2f); the burger needs %.3f m" % (na, nb, c[k], line[k, 0],
                                                           line[k, 1], need))


# ---------------------------------------------------------------------------
# Ground-truth map.

@dataclass
class GridSpec:
    resolution: float
    origin: tuple       # (x, y, 0) of cell (0, 0)'s lower-left corner
    shape: tuple        # (rows, cols)
    i0: int             # index of column 0's centre in multiples of resolution
    j0: int             # same for row 0

    def centres(self):
        xs = (self.i0 + np.arange(self.shape[1])) * self.resolution
        ys = (self.j0 + np.arange(self.shape[0])) * self.resolution
        return xs, ys


def grid_spec(world):
    """The map grid: cell centres on multiples of the resolution, margin around."""
    res = world.resolution
    xmin, ymin, xmax, ymax = world.bounds()
    i0 = int(math.floor((xmin - world.margin) / res))
    j0 = int(math.floor((ymin - world.margin) / res))
    i1 = int(math.ceil((xmax + world.margin) / res))
    j1 = int(math.ceil((ymax + world.margin) / res))
    origin = ((i0 - 0.5) * res, (j0 - 0.5) * res, 0.0)
    return GridSpec(res, origin, (j1 - j0 + 1, i1 - i0 + 1), i0, j0)


def _occupied(world, spec):
    """Cells crossed by any obstacle boundary (walls, box outlines, circles)."""
    res = spec.resolution
    h = res / 2 * (1 + 1e-9)   # a boundary on a cell edge marks both cells: no gaps
    xs, ys = spec.centres()
    rows, cols = spec.shape
    occ = np.zeros((rows, cols), dtype=bool)

    def span(lo, hi, first, count):
        a = max(int(math.floor((lo - h) / res)) - first, 0)
        b = min(int(math.ceil((hi + h) / res)) - first, count - 1)
        return a, b

    for ax, ay, bx, by in world.segments:
        c0, c1 = span(min(ax, bx), max(ax, bx), spec.i0, cols)
        r0, r1 = span(min(ay, by), max(ay, by), spec.j0, rows)
        if c0 > c1 or r0 > r1:
            continue
        cx, cy = np.meshgrid(xs[c0:c1 + 1], ys[r0:r1 + 1])
        # Separating axes: the box axes (done by the span) and the segment's normal.
        nx, ny = -(by - ay), bx - ax
        hit = np.abs(nx * (cx - ax) + ny * (cy - ay)) <= h * (abs(nx) + abs(ny))
        hit &= (cx + h >= min(ax, bx)) & (cx - h <= max(ax, bx))
        hit &= (cy + h >= min(ay, by)) & (cy - h <= max(ay, by))
        occ[r0:r1 + 1, c0:c1 + 1] |= hit

    for px, py, r in world.circles:
        c0, c1 = span(px - r, px + r, spec.i0, cols)
        r0, r1 = span(py - r, py + r, spec.j0, rows)
        cx, cy = np.meshgrid(xs[c0:c1 + 1], ys[r0:r1 + 1])
        dx, dy = np.abs(cx - px), np.abs(cy - py)
        near = np.hypot(np.maximum(dx - h, 0), np.maximum(dy - h, 0))
        far = np.hypot(dx + h, dy + h)
        occ[r0:r1 + 1, c0:c1 + 1] |= (near <= r) & (far >= r)
    return occ


def rasterise(world):
    """Ground-truth occupancy (int8, row 0 at the lowest y) and its GridSpec.

    Raises WorldError if the start pose's free space is not enclosed by walls.
    """
    spec = grid_spec(world)
    occ = _occupied(world, spec)
    rows, cols = spec.shape
    sc = int(round(world.start[0] / spec.resolution)) - spec.i0
    sr = int(round(world.start[1] / spec.resolution)) - spec.j0
    passable = ~occ
    reached = np.zeros_like(occ)
    reached[sr, sc] = True
    while True:
        grown = reached.copy()
        grown[1:, :] |= reached[:-1, :]
        grown[:-1, :] |= reached[1:, :]
        grown[:, 1:] |= reached[:, :-1]
        grown[:, :-1] |= reached[:, 1:]
        grown &= passable
        if np.array_equal(grown, reached):
            break
        reached = grown
    if reached[0, :].any() or reached[-1, :].any() or reached[:, 0].any() or reached[:, -1].any():
        raise WorldError("%s:1: the free space around the start pose is not enclosed by "
                         "walls (it reaches the map's edge)" % world.path)
    out = np.full((rows, cols), -1, dtype=np.int8)
    out[occ] = 100
    out[reached] = 0
    return out, spec


def map_basename(world_path):
    """Where a world's ground-truth map lives: <dir>/<name>_map(.pgm|.yaml)."""
    stem = os.path.splitext(world_path)[0]
    return stem + "_map"


def ground_truth_map_path(world_path):
    """The map_server YAML of a world's ground-truth map, beside the world file."""
    return map_basename(world_path) + ".yaml"


def is_world_file(path):
    """World files are the *.yaml in worlds/ that are not *_map.yaml maps."""
    return path.endswith(".yaml") and not path.endswith("_map.yaml")


# ---------------------------------------------------------------------------
# Finding world files: every tool takes a world as a YAML path or by name.

def package_worlds_dir():
    """The package's worlds/ folder.

    In a checkout, and in a devel space (which imports this very source), it is
    <pkg>/worlds beside this file; an installed package has no such folder here
    and finds its share/minor/worlds through rospkg.
    """
    here = os.path.normpath(os.path.join(os.path.dirname(os.path.realpath(__file__)),
                                         "..", "..", "..", "worlds"))
    if os.path.isdir(here):
        return here
    try:
        import rospkg   # imported only here: the simulator core stays ROS-free
        return os.path.join(rospkg.RosPack().get_path("minor"), "worlds")
    except Exception:   # no rospkg, or minor not on ROS_PACKAGE_PATH
        return here


def shipped_worlds():
    """Paths of the package's world files, sorted."""
    return sorted(p for p in glob.glob(os.path.join(package_worlds_dir(), "*.yaml"))
                  if is_world_file(p))


def resolve_world(value):
    """The world file ``value`` names: a world YAML's path as given, else the
    shipped world of that name ("room" or "room.yaml"). Anything else comes
    back unchanged, so that load_world's error names what was given."""
    if os.path.isfile(value):
        return value
    named = os.path.join(package_worlds_dir(),
                         value if value.endswith(".yaml") else value + ".yaml")
    return named if os.path.isfile(named) else value
