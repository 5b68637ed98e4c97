"""The ROBOTIS LDS-01 (HLS-LFCD2) 360 degree lidar: the lidars.py profile "lds01".

Data sheet: 360 samples per turn (1 deg), 300 rpm (5 Hz), range 0.12-3.5 m,
accuracy +-15 mm for 0.12-0.499 m and +-5.0 % for 0.5-3.5 m. We treat each
accuracy bound as 2 sigma of a Gaussian error: sigma = 7.5 mm below 0.5 m,
sigma = 2.5 % of the range from 0.5 m up. Noisy ranges are clipped into
[range_min, range_max]; whether a beam has an echo at all is decided by the
true distance (inside [range_min, range_max]); no dropouts.

Angle conventions (sensor_msgs/LaserScan, beam i at angle_min + i * increment):
  "report": angle_min = -pi, angle_max = pi - increment (first beam backwards)
  "driver": angle_min = 0,   angle_max = 2 pi - increment (hls_lfcd_lds_driver)
Both give exactly 360 beams with no duplicated direction.

No-echo beams (nothing within range, or closer than range_min) read 0.0 as
the real driver reports them ("zero") or +inf as Gazebo's ray sensor does
("inf").
"""

from dataclasses import dataclass

from . import lidars
from .lidars import ANGLE_CONVENTIONS, NO_ECHO, Lidar, LidarConfig  # noqa: F401 (re-exported)

PROFILE = lidars.PROFILES["lds01"]
BEAMS = PROFILE.beams
RANGE_MIN = PROFILE.range_min          # m
RANGE_MAX = PROFILE.range_max          # m
NEAR_LIMIT = PROFILE.noise[0][0]       # m, where the accuracy spec switches
NEAR_SIGMA = PROFILE.noise[0][1]       # m
FAR_SIGMA_FRACTION = PROFILE.noise[1][2]


@dataclass(frozen=True)
class LDS01Config(LidarConfig):
    """A LidarConfig for the LDS-01 with its own defaults spelled out."""
    rate: float = PROFILE.rate
    no_echo: str = "zero"
    profile: str = "lds01"

    def __post_init__(self):
        super().__post_init__()
        if self.profile != "lds01":
            raise ValueError("LDS01Config is the lds01 profile; use LidarConfig for %r"
                             % self.profile)


def range_sigma(r):
    """Gaussian std (m) of the LDS-01's range error at true range r (m)."""
    return lidars.range_sigma(PROFILE, r)


class LDS01(Lidar):
    """The lds01 Lidar (beam geometry and measurement model)."""

    def __init__(self, config=None, rng=None):
        super().__init__(config or LDS01Config(), rng)
