"""Occupancy maps in map_server's format (PGM + YAML), no ROS needed.

Arrays follow nav_msgs/OccupancyGrid: int8, row 0 is the lowest y (the map
origin's row), values -1 (unknown), 0 (free) .. 100 (occupied). The PGM on disk
is stored top row first, as map_server and map_saver do.
"""

import os
from dataclasses import dataclass

import numpy as np
import yaml

# map_saver's trinary convention: cells >= 65 % occupied are written 0, cells
# <= 25 % are written 254, the rest 205; its YAML says 0.65 / 0.196.
PGM_FREE = 254
PGM_OCCUPIED = 0
PGM_UNKNOWN = 205
SAVER_OCCUPIED = 65
SAVER_FREE = 25
OCCUPIED_THRESH = 0.65
FREE_THRESH = 0.196


@dataclass
class MapData:
    occupancy: np.ndarray  # (rows, cols) int8, row 0 at origin y
    resolution: float      # m/cell
    origin: tuple          # (x, y, yaw) of cell (0, 0)'s lower-left corner, m and rad

    @property
    def shape(self):
        return self.occupancy.shape

    def world_to_cell(self, x, y):
        """(row, col) index arrays of world points; may be out of bounds."""
        col = np.floor((np.asarray(x) - self.origin[0]) / self.resolution).astype(int)
        row = np.floor((np.asarray(y) - self.origin[1]) / self.resolution).astype(int)
        return row, col

    def cell_centres(self):
        """World x and y of every cell centre, each shaped like the map."""
        rows, cols = self.occupancy.shape
        xs = self.origin[0] + (np.arange(cols) + 0.5) * self.resolution
        ys = self.origin[1] + (np.arange(rows) + 0.5) * self.resolution
        return np.meshgrid(xs, ys)


def write_map(basename, occupancy, resolution, origin):
    """Write basename.pgm and basename.yaml; returns the YAML path."""
    occ = np.asarray(occupancy)
    img = np.full(occ.shape, PGM_UNKNOWN, dtype=np.uint8)
    img[(occ >= 0) & (occ <= SAVER_FREE)] = PGM_FREE
    img[occ >= SAVER_OCCUPIED] = PGM_OCCUPIED
    img = np.flipud(img)
    os.makedirs(os.path.dirname(os.path.abspath(basename)), exist_ok=True)
    pgm_path = basename + ".pgm"
    with open(pgm_path, "wb") as f:
        f.write(b"P5\n# CREATOR: minor %.3f m/pix\n%d %d\n255\n"
                % (resolution, img.shape[1], img.shape[0]))
        f.write(img.tobytes())
    yaml_path = basename + ".yaml"
    ox, oy = float(origin[0]), float(origin[1])
    oyaw = float(origin[2]) if len(origin) > 2 else 0.0
    with open(yaml_path, "w") as f:
        f.write("image: %s\nresolution: %.6f\norigin: [%.6f, %.6f, %.6f]\n"
                "negate: 0\noccupied_thresh: %.3f\nfree_thresh: %.3f\n"
                % (os.path.basename(pgm_path), resolution, ox, oy, oyaw,
                   OCCUPIED_THRESH, FREE_THRESH))
    return yaml_path


def read_pgm(path):
    """Read a binary (P5) or ASCII (P2) PGM as a uint8/uint16 array, top row first."""
    with open(path, "rb") as f:
        data = f.read()
    tokens = []
    pos = 0
    # Header: magic, width, height, maxval, with '#' comments anywhere.
    while len(tokens) < 4:
        while pos < len(data) and data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            while pos < len(data) and data[pos:pos + 1] not in (b"\n", b"\r"):
                pos += 1
            continue
        start = pos
        while pos < len(data) and not data[pos:pos + 1].isspace():
            pos += 1
        tokens.append(data[start:pos])
    magic = tokens[0]
    width, height, maxval = int(tokens[1]), int(tokens[2]), int(tokens[3])
    if magic == b"P5":
        pos += 1  # exactly one whitespace byte ends the header
        dtype = np.uint8 if maxval < 256 else np.dtype(">u2")
        count = width * height
        arr = np.frombuffer(data, dtype=dtype, count=count, offset=pos)
        return arr.reshape(height, width).astype(np.uint16 if maxval >= 256 else np.uint8)
    if magic == b"P2":
        values = np.array(data[pos:].split(), dtype=np.int64)[: width * height]
        return values.reshape(height, width).astype(np.uint16)
    raise ValueError("%s: not a PGM (magic %r)" % (path, magic))


def load_map(yaml_path):
    """Load a map_server YAML + image the way map_server's trinary mode does."""
    with open(yaml_path) as f:
        meta = yaml.safe_load(f)
    for key in ("image", "resolution", "origin"):
        if key not in meta:
            raise ValueError("%s: missing '%s'" % (yaml_path, key))
    image = meta["image"]
    if not os.path.isabs(image):
        image = os.path.join(os.path.dirname(os.path.abspath(yaml_path)), image)
    img = read_pgm(image).astype(np.float64)
    maxval = 255.0 if img.max() <= 255 else 65535.0
    negate = int(meta.get("negate", 0))
    occ_t = float(meta.get("occupied_thresh", OCCUPIED_THRESH))
    free_t = float(meta.get("free_thresh", FREE_THRESH))
    p = img / maxval if negate else (maxval - img) / maxval
    occ = np.full(img.shape, -1, dtype=np.int8)
    occ[p > occ_t] = 100
    occ[p < free_t] = 0
    origin = tuple(float(v) for v in meta["origin"])
    return MapData(np.flipud(occ).copy(), float(meta["resolution"]), origin)
