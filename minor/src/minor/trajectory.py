"""2D trajectories: file formats, SE(2) algebra and time association.

A trajectory is a time-sorted sequence of planar poses (t [s], x, y [m],
theta [rad]). Files:

* CSV: header line ``t,x,y,theta`` then one pose per line (what the SLAM
  tools write). Ground-truth CSVs use the same columns; columns are found by
  header name, so extra columns or another order are fine.
* TUM: ``t x y z qx qy qz qw`` separated by spaces, ``#`` comments. The yaw is
  taken from the quaternion; z, roll and pitch are dropped on load and written
  as zero on save.

Association (see :func:`associate`): by default the reference trajectory is
*linearly interpolated* at the query stamps (position linear, heading along the
shortest arc, i.e. with angle wrap), refusing to bridge reference gaps longer
than ``max_gap``; ``method="nearest"`` instead pairs every query stamp with the
nearest reference stamp within ``max_dt``.
"""

from dataclasses import dataclass

import numpy as np

CSV_HEADER = "t,x,y,theta"


def wrap_angle(a):
    """Angle(s) wrapped to [-pi, pi)."""
    return (np.asarray(a, dtype=float) + np.pi) % (2.0 * np.pi) - np.pi


# --- SE(2) on (..., 3) arrays of (x, y, theta) -----------------------------

def se2_compose(a, b):
    """a * b: pose b (expressed in frame a) expressed in a's parent frame."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    c, s = np.cos(a[..., 2]), np.sin(a[..., 2])
    x = a[..., 0] + c * b[..., 0] - s * b[..., 1]
    y = a[..., 1] + s * b[..., 0] + c * b[..., 1]
    return np.stack([x, y, wrap_angle(a[..., 2] + b[..., 2])], axis=-1)


def se2_inverse(a):
    """inv(a), so that se2_compose(inv(a), a) is the identity."""
    a = np.asarray(a, dtype=float)
    c, s = np.cos(a[..., 2]), np.sin(a[..., 2])
    x = -c * a[..., 0] - s * a[..., 1]
    y = s * a[..., 0] - c * a[..., 1]
    return np.stack([x, y, wrap_angle(-a[..., 2])], axis=-1)


def se2_relative(a, b):
    """inv(a) * b: pose b expressed in the frame of pose a."""
    return se2_compose(se2_inverse(a), b)


def quaternion_yaw(x, y, z, w):
    """Yaw (rad) of unit quaternion(s) (x, y, z, w), scalars or arrays: the
    rotation about z, as a planar robot's pose keeps it (roll, pitch dropped)."""
    return np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def yaw_of(q):
    """Yaw (rad, a float) of a geometry_msgs/Quaternion, or anything with x, y, z, w."""
    return float(quaternion_yaw(q.x, q.y, q.z, q.w))


def transform_points(pose, xy):
    """Points (N, 2) given in frame ``pose`` expressed in the parent frame."""
    pose = np.asarray(pose, dtype=float)
    xy = np.asarray(xy, dtype=float).reshape(-1, 2)
    c, s = np.cos(pose[2]), np.sin(pose[2])
    return xy @ np.array([[c, s], [-s, c]]) + pose[:2]


# --- trajectory container --------------------------------------------------

@dataclass
class Trajectory:
    """Planar trajectory; construction sorts by time (stable)."""

    t: np.ndarray       # (N,) s
    poses: np.ndarray   # (N, 3) x, y [m], theta [rad]

    def __post_init__(self):
        t = np.asarray(self.t, dtype=float).reshape(-1)
        poses = np.asarray(self.poses, dtype=float).reshape(-1, 3)
        if len(t) != len(poses):
            raise ValueError("t has %d stamps but poses has %d rows"
                             % (len(t), len(poses)))
        order = np.argsort(t, kind="stable")
        self.t = t[order]
        self.poses = poses[order].copy()
        self.poses[:, 2] = wrap_angle(self.poses[:, 2])

    @classmethod
    def from_arrays(cls, t, x, y, theta):
        return cls(t, np.column_stack([x, y, theta]))

    def __len__(self):
        return len(self.t)

    @property
    def x(self):
        return self.poses[:, 0]

    @property
    def y(self):
        return self.poses[:, 1]

    @property
    def theta(self):
        return self.poses[:, 2]

    @property
    def xy(self):
        return self.poses[:, :2]

    def path_length(self):
        """Total distance travelled (m), summed over consecutive poses."""
        if len(self) < 2:
            return 0.0
        return float(np.sum(np.hypot(*np.diff(self.xy, axis=0).T)))

    def transformed(self, pose):
        """This trajectory expressed in the parent of frame ``pose``.

        E.g. ``est.transformed(map_to_world)`` turns map-frame poses into
        world-frame poses.
        """
        return Trajectory(self.t, se2_compose(np.asarray(pose, float)[None, :],
                                              self.poses))


# --- file formats ----------------------------------------------------------

def _read_rows(path, delimiter):
    rows = []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            rows.append(line.split(delimiter) if delimiter else line.split())
    return rows


def load_csv(path):
    """Load a ``t,x,y,theta`` CSV (columns located by header name).

    A file without a header is read as t, x, y, theta in that order.
    ``yaw`` is accepted as an alias of ``theta`` so that ground-truth files
    from other tools load too.
    """
    rows = _read_rows(path, ",")
    if not rows:
        return Trajectory(np.zeros(0), np.zeros((0, 3)))
    header = [h.strip().lower() for h in rows[0]]
    try:
        float(header[0])
        idx = [0, 1, 2, 3]
        data = rows
    except ValueError:
        aliases = {"t": ("t", "time", "stamp", "timestamp"),
                   "x": ("x",), "y": ("y",), "theta": ("theta", "yaw")}
        idx = []
        for key, names in aliases.items():
            found = [header.index(n) for n in names if n in header]
            if not found:
                raise ValueError("%s: header %r lacks column '%s'"
                                 % (path, rows[0], key))
            idx.append(found[0])
        data = rows[1:]
    arr = np.array([[float(r[i]) for i in idx] for r in data], dtype=float)
    arr = arr.reshape(-1, 4)
    return Trajectory(arr[:, 0], arr[:, 1:4])


def load_gt_csv(path):
    """Ground truth in the CSV format (same columns as :func:`load_csv`)."""
    return load_csv(path)


def save_csv(path, traj):
    """Write ``t,x,y,theta`` with enough digits for ns stamps and um poses."""
    arr = np.column_stack([traj.t, traj.poses])
    np.savetxt(path, arr, delimiter=",", header=CSV_HEADER, comments="",
               fmt=["%.9f", "%.6f", "%.6f", "%.6f"])


def load_tum(path):
    """Load TUM ``t x y z qx qy qz qw``; yaw from the quaternion."""
    rows = _read_rows(path, None)
    arr = np.array([[float(v) for v in r[:8]] for r in rows], dtype=float)
    arr = arr.reshape(-1, 8)
    yaw = quaternion_yaw(arr[:, 4], arr[:, 5], arr[:, 6], arr[:, 7])
    return Trajectory(arr[:, 0], np.column_stack([arr[:, 1], arr[:, 2], yaw]))


def save_tum(path, traj):
    """Write TUM with z = 0 and a yaw-only quaternion."""
    n = len(traj)
    half = traj.theta / 2.0
    arr = np.column_stack([traj.t, traj.x, traj.y, np.zeros(n), np.zeros(n),
                           np.zeros(n), np.sin(half), np.cos(half)])
    np.savetxt(path, arr, fmt=["%.9f"] + ["%.6f"] * 3 + ["%.9f"] * 4)


def load_trajectory(path, fmt="auto"):
    """Load CSV or TUM; ``fmt="auto"`` decides from the first data line."""
    if fmt == "csv":
        return load_csv(path)
    if fmt == "tum":
        return load_tum(path)
    if fmt != "auto":
        raise ValueError("unknown trajectory format %r" % fmt)
    rows = _read_rows(path, None)
    if rows and "," in rows[0][0]:
        return load_csv(path)
    if rows and len(rows[0]) >= 8:
        return load_tum(path)
    if not rows:
        return Trajectory(np.zeros(0), np.zeros((0, 3)))
    raise ValueError("%s: neither CSV (t,x,y,theta) nor TUM" % path)


# --- time association ------------------------------------------------------

def nearest_indices(t_ref, t_query, max_dt):
    """Index into sorted ``t_ref`` of the stamp nearest each query, -1 if
    none lies within ``max_dt`` seconds."""
    t_ref = np.asarray(t_ref, dtype=float)
    t_query = np.asarray(t_query, dtype=float)
    if len(t_ref) == 0:
        return np.full(t_query.shape, -1, dtype=int)
    hi = np.clip(np.searchsorted(t_ref, t_query), 1, len(t_ref) - 1) \
        if len(t_ref) > 1 else np.zeros(t_query.shape, dtype=int)
    lo = np.maximum(hi - 1, 0)
    pick = np.where(np.abs(t_ref[lo] - t_query) <= np.abs(t_ref[hi] - t_query),
                    lo, hi)
    pick = np.where(np.abs(t_ref[pick] - t_query) <= max_dt, pick, -1)
    return pick.astype(int)


def interpolate(traj, t_query, max_gap=np.inf):
    """Poses of ``traj`` at ``t_query`` by linear interpolation.

    Heading is interpolated along the shortest arc. Returns (poses, valid):
    queries outside the trajectory's time span, or between two samples more
    than ``max_gap`` s apart, are invalid (their pose rows are NaN).
    """
    t_query = np.asarray(t_query, dtype=float)
    out = np.full((len(t_query), 3), np.nan)
    t = traj.t
    if len(t) == 0:
        return out, np.zeros(len(t_query), dtype=bool)
    # Exact hits are valid even for a single-sample trajectory.
    inside = (t_query >= t[0]) & (t_query <= t[-1])
    hi = np.clip(np.searchsorted(t, t_query, side="left"), 1, max(len(t) - 1, 1))
    lo = hi - 1
    if len(t) == 1:
        lo = hi = np.zeros(len(t_query), dtype=int)
    span = t[hi] - t[lo]
    exact_lo = t_query == t[lo]
    exact_hi = t_query == t[hi]
    valid = inside & ((span <= max_gap) | exact_lo | exact_hi)
    with np.errstate(invalid="ignore", divide="ignore"):
        w = np.where(span > 0, (t_query - t[lo]) / span, 0.0)
    w = np.where(exact_hi & ~exact_lo, 1.0, w)
    p0, p1 = traj.poses[lo], traj.poses[hi]
    xy = p0[:, :2] + w[:, None] * (p1[:, :2] - p0[:, :2])
    th = wrap_angle(p0[:, 2] + w * wrap_angle(p1[:, 2] - p0[:, 2]))
    res = np.column_stack([xy, th])
    out[valid] = res[valid]
    return out, valid


def associate(query, reference, method="interpolate", max_dt=0.02,
              max_gap=0.5):
    """Pair poses of two trajectories in time.

    For every stamp of ``query`` (normally the estimate) find the
    ``reference`` pose (normally ground truth) at that time:

    * ``"interpolate"`` (default): linear interpolation of the reference with
      angle wrap, valid inside its time span and where consecutive reference
      samples are at most ``max_gap`` s apart;
    * ``"nearest"``: the reference sample nearest in time, if within
      ``max_dt`` s.

    Returns (t, query_poses, reference_poses), all restricted to the pairs
    that matched.
    """
    if method == "interpolate":
        ref, valid = interpolate(reference, query.t, max_gap=max_gap)
        return query.t[valid], query.poses[valid], ref[valid]
    if method == "nearest":
        idx = nearest_indices(reference.t, query.t, max_dt)
        valid = idx >= 0
        return query.t[valid], query.poses[valid], reference.poses[idx[valid]]
    raise ValueError("unknown association method %r" % method)
