"""The ROBOTIS LDS-01 (HLS-LFCD2) 360 degree lidar: beam geometry, noise, no-echo.

Data sheet: 360 samples per turn (1 deg), 300 rpm (5 Hz), range 0.12-3.5 m,
accuracy +-15 mm for 0.12-0.499 m and +-5.0 % for 0.5-3.5 m. We treat each
accuracy bound as 2 sigma of a Gaussian error: sigma = 7.5 mm below 0.5 m,
sigma = 2.5 % of the range from 0.5 m up. Noisy ranges are clipped into
[range_min, range_max]; whether a beam has an echo at all is decided by the
true distance (inside [range_min, range_max]).

Angle conventions (sensor_msgs/LaserScan, beam i at angle_min + i * increment):
  "report": angle_min = -pi, angle_max = pi - increment (first beam backwards)
  "driver": angle_min = 0,   angle_max = 2 pi - increment (hls_lfcd_lds_driver)
Both give exactly 360 beams with no duplicated direction.

No-echo beams (nothing within range, or closer than range_min) read 0.0 as
the real driver reports them ("zero") or +inf as Gazebo's ray sensor does
("inf").
"""

import math
from dataclasses import dataclass

import numpy as np

BEAMS = 360
RANGE_MIN = 0.12            # m
RANGE_MAX = 3.5             # m
NEAR_LIMIT = 0.5            # m, where the accuracy spec switches
NEAR_SIGMA = 0.015 / 2      # m
FAR_SIGMA_FRACTION = 0.05 / 2

ANGLE_CONVENTIONS = ("report", "driver")
NO_ECHO = ("zero", "inf")


@dataclass(frozen=True)
class LDS01Config:
    rate: float = 5.0               # Hz, scans per second (the motor's turn rate)
    angle_convention: str = "report"
    no_echo: str = "zero"
    range_noise: bool = True
    sweep_skew: bool = True         # cast beams from the pose at their own time

    def __post_init__(self):
        if self.angle_convention not in ANGLE_CONVENTIONS:
            raise ValueError("angle_convention must be one of %s, not %r"
                             % (ANGLE_CONVENTIONS, self.angle_convention))
        if self.no_echo not in NO_ECHO:
            raise ValueError("no_echo must be one of %s, not %r" % (NO_ECHO, self.no_echo))
        if not self.rate > 0:
            raise ValueError("scan rate must be > 0 Hz")


def range_sigma(r):
    """Gaussian std (m) of the LDS-01's range error at true range r (m)."""
    r = np.asarray(r, dtype=float)
    return np.where(r < NEAR_LIMIT, NEAR_SIGMA, FAR_SIGMA_FRACTION * r)


class LDS01:
    """Beam geometry and measurement model; the simulator does the casting."""

    def __init__(self, config=None, rng=None):
        self.config = config or LDS01Config()
        self.rng = rng if rng is not None else np.random.default_rng()
        self.angle_increment = 2 * math.pi / BEAMS
        self.angle_min = -math.pi if self.config.angle_convention == "report" else 0.0
        self.angle_max = self.angle_min + (BEAMS - 1) * self.angle_increment
        self.angles = self.angle_min + np.arange(BEAMS) * self.angle_increment
        self.scan_time = 1.0 / self.config.rate
        # Beams are measured in order over one turn; with skew off the scan is
        # an instant snapshot and says so (time_increment 0).
        self.time_increment = self.scan_time / BEAMS if self.config.sweep_skew else 0.0
        self.range_min = RANGE_MIN
        self.range_max = RANGE_MAX
        self.no_echo_value = 0.0 if self.config.no_echo == "zero" else math.inf

    def beam_times(self):
        """Offset (s) of each beam's measurement after the scan's stamp."""
        return np.arange(BEAMS) * self.time_increment

    def measure(self, true_ranges):
        """Readings (float32) from true distances (inf = nothing hit)."""
        r = np.asarray(true_ranges, dtype=float)
        echo = (r >= self.range_min) & (r <= self.range_max)
        out = np.full(r.shape, self.no_echo_value)
        hit = r[echo]
        if self.config.range_noise and hit.size:
            hit = hit + self.rng.normal(0.0, 1.0, hit.shape) * range_sigma(hit)
        out[echo] = np.clip(hit, self.range_min, self.range_max)
        return out.astype(np.float32)
