"""The lidars the simulator emulates: one table of published figures, one model.

Each profile holds what a data sheet gives: range, beams and the full turn they
are taken from (hence field of view and time increment), scan rate, range noise
by bands, and the range left on dark surfaces. Where a sheet gives an accuracy
bound (+-a), we treat it as 2 sigma of a Gaussian error, as for the LDS-01.

Sources (the maker's data sheets, figures as published):
  lds01      ROBOTIS LDS-01 (HLS-LFCD2) spec, ROBOTIS e-Manual: 360 samples per
             turn, 300 rpm (5 Hz), 0.12-3.5 m, +-15 mm below 0.5 m, +-5 % above.
  lds02      ROBOTIS LDS-02 (LD08) spec, ROBOTIS e-Manual: 1 deg resolution
             (360 beams), 300 +-10 rpm (5 Hz), 0.16-8 m, +-10 mm to 0.3 m,
             +-3 % to 6 m, +-5 % to 8 m.
  rplidar_a1 Slamtec RPLIDAR A1M8 data sheet: 0.15-12 m, 8000 samples/s at a
             typical 5.5 Hz (we take 1440 per turn: 7920/s, 0.25 deg), accuracy
             1 % of range to 3 m, 2 % to 5 m, 2.5 % to 12 m.
  rplidar_s1 Slamtec RPLIDAR S1 data sheet: 0.1-40 m on white, 10 m on black,
             9200 samples/s at 10 Hz (920 per turn, 0.391 deg), accuracy +-5 cm.
  urg04lx    Hokuyo URG-04LX data sheet: 240 deg of a 1024-step turn (682
             beams, 0.352 deg), 100 ms per scan (10 Hz), guaranteed 0.06-4.095 m,
             +-30 mm to 1 m, +-3 % of the range above.
  utm30lx    Hokuyo UTM-30LX data sheet: 270 deg of a 1440-step turn (1081
             beams, 0.25 deg), 25 ms per scan (40 Hz), 0.1-30 m, +-30 mm to
             10 m, +-50 mm to 30 m.
  long_range SICK LMS291 data sheet: 180 deg at 1 deg (181 beams) in 13.3 ms
             (75 Hz), 80 m, 30 m at 10 % reflectivity, statistical error
             1 sigma = 10 mm (we take the sheet's sigma as it is).

Dropouts. The worlds carry no surface colour, so a beam meets a dark surface
with probability DARK_FRACTION (an assumption of the simulator, not a sensor
figure); a dark hit farther than the profile's dark_range has no echo. And
returns thin out near the end of the range: the no-echo probability grows
linearly from 0 at FAR_FADE_START of range_max to FAR_FADE_MAX at range_max
(also an assumption: no sheet gives it). The LDS-01 keeps today's model, without
dropouts, so that its runs stay bit-identical for a seed.

Angle conventions (sensor_msgs/LaserScan, beam i at angle_min + i * increment):
  "report": a 360 deg lidar starts at -pi; a partial one is centred on 0.
  "driver": a 360 deg lidar starts at 0 (hls_lfcd_lds_driver); a partial one
            is centred on 0 as urg_node and the SICK drivers publish it.
"""

import math
from dataclasses import dataclass
from typing import Optional, Tuple

import numpy as np

ANGLE_CONVENTIONS = ("report", "driver")
NO_ECHO = ("zero", "inf")

DARK_FRACTION = 0.1       # share of beams that meet a dark surface
FAR_FADE_START = 0.9      # of range_max, where returns start thinning out
FAR_FADE_MAX = 0.5        # no-echo probability at range_max


@dataclass(frozen=True)
class LidarProfile:
    name: str
    model: str                  # the sensor(s) it stands for
    driver: str                 # the ROS package that publishes its scans
    beams: int                  # beams per scan
    steps_per_turn: int         # angular steps in a full turn (== beams for 360 deg)
    rate: float                 # Hz, scans per second
    range_min: float            # m
    range_max: float            # m
    # Noise bands (upper limit m, sigma m, sigma as a fraction of the range):
    # sigma = sigma_m + fraction * r for the first band with r < upper limit.
    noise: Tuple[Tuple[float, float, float], ...]
    dark_range: Optional[float] = None   # m reached on dark surfaces; None: no dropouts
    far_fade: bool = False      # returns thin out near range_max
    no_echo: str = "zero"       # how the driver reports a beam without an echo
    source: str = ""

    @property
    def angle_increment(self):
        return 2 * math.pi / self.steps_per_turn

    @property
    def fov(self):
        """Field of view (rad) covered by the beams' directions."""
        return (self.beams - 1) * self.angle_increment if self.beams < self.steps_per_turn \
            else 2 * math.pi

    @property
    def samples_per_second(self):
        return self.beams * self.rate


INF = math.inf

PROFILES = {p.name: p for p in (
    LidarProfile("lds01", "ROBOTIS LDS-01 (HLS-LFCD2)", "hls_lfcd_lds_driver",
                 beams=360, steps_per_turn=360, rate=5.0, range_min=0.12, range_max=3.5,
                 noise=((0.5, 0.015 / 2, 0.0), (INF, 0.0, 0.05 / 2)),
                 source="ROBOTIS e-Manual, LDS-01 specifications"),
    LidarProfile("lds02", "ROBOTIS LDS-02 (LD08)", "ld08_driver",
                 beams=360, steps_per_turn=360, rate=5.0, range_min=0.16, range_max=8.0,
                 noise=((0.3, 0.010 / 2, 0.0), (6.0, 0.0, 0.03 / 2), (INF, 0.0, 0.05 / 2)),
                 dark_range=4.0, far_fade=True,
                 source="ROBOTIS e-Manual, LDS-02 specifications (dark range assumed: "
                        "half the range, the sheet gives none)"),
    LidarProfile("rplidar_a1", "Slamtec RPLIDAR A1/A2 (12 m)", "rplidar_ros",
                 beams=1440, steps_per_turn=1440, rate=5.5, range_min=0.15, range_max=12.0,
                 noise=((3.0, 0.0, 0.01 / 2), (5.0, 0.0, 0.02 / 2), (INF, 0.0, 0.025 / 2)),
                 dark_range=6.0, far_fade=True, no_echo="inf",
                 source="Slamtec RPLIDAR A1M8 data sheet (dark range assumed: half the "
                        "range, the A1 sheet gives white-target figures only)"),
    LidarProfile("rplidar_s1", "Slamtec RPLIDAR S1/S2 (30-40 m)", "rplidar_ros",
                 beams=920, steps_per_turn=920, rate=10.0, range_min=0.1, range_max=40.0,
                 noise=((INF, 0.05 / 2, 0.0),),
                 dark_range=10.0, far_fade=True, no_echo="inf",
                 source="Slamtec RPLIDAR S1 data sheet (40 m white, 10 m black)"),
    LidarProfile("urg04lx", "Hokuyo URG-04LX", "urg_node",
                 beams=682, steps_per_turn=1024, rate=10.0, range_min=0.06, range_max=4.095,
                 noise=((1.0, 0.030 / 2, 0.0), (INF, 0.0, 0.03 / 2)),
                 dark_range=2.0, far_fade=True,
                 source="Hokuyo URG-04LX data sheet (dark range assumed: half the "
                        "guaranteed range, the sheet gives white paper only)"),
    LidarProfile("utm30lx", "Hokuyo UTM-30LX", "urg_node",
                 beams=1081, steps_per_turn=1440, rate=40.0, range_min=0.1, range_max=30.0,
                 noise=((10.0, 0.030 / 2, 0.0), (INF, 0.050 / 2, 0.0)),
                 dark_range=15.0, far_fade=True,
                 source="Hokuyo UTM-30LX data sheet (dark range assumed: half the range)"),
    LidarProfile("long_range", "SICK LMS291 class (80 m)", "sick_scan",
                 beams=181, steps_per_turn=360, rate=75.0, range_min=0.1, range_max=80.0,
                 noise=((INF, 0.010, 0.0),),
                 dark_range=30.0, far_fade=True,
                 source="SICK LMS291 data sheet (80 m, 30 m at 10 % reflectivity; "
                        "range_min assumed)"),
)}


def profile(name):
    """The profile called name; ValueError naming the known ones otherwise."""
    try:
        return PROFILES[name]
    except KeyError:
        raise ValueError("unknown lidar %r; known: %s" % (name, ", ".join(PROFILES))) from None


def range_sigma(prof, r):
    """Gaussian std (m) of the range error at true range r (m)."""
    r = np.asarray(r, dtype=float)
    # s + 0.0 * r and 0.0 + f * r are exactly s and f * r: the LDS-01's two
    # bands give the floats they always gave, so the same noise for a seed.
    return np.select([r < upper for upper, _, _ in prof.noise],
                     [s + f * r for _, s, f in prof.noise], default=np.nan)


@dataclass(frozen=True)
class LidarConfig:
    rate: Optional[float] = None    # Hz; None: the profile's
    angle_convention: str = "report"
    no_echo: Optional[str] = None   # "zero" or "inf"; None: the profile's driver's
    range_noise: bool = True
    sweep_skew: bool = True         # cast beams from the pose at their own time
    profile: str = "lds01"
    dropouts: bool = True           # dark and far surfaces without echo

    def __post_init__(self):
        if self.angle_convention not in ANGLE_CONVENTIONS:
            raise ValueError("angle_convention must be one of %s, not %r"
                             % (ANGLE_CONVENTIONS, self.angle_convention))
        if self.no_echo is not None and self.no_echo not in NO_ECHO:
            raise ValueError("no_echo must be one of %s, not %r" % (NO_ECHO, self.no_echo))
        if self.rate is not None and not self.rate > 0:
            raise ValueError("scan rate must be > 0 Hz")
        profile(self.profile)


class Lidar:
    """Beam geometry and measurement model of one profile; the simulator casts."""

    def __init__(self, config=None, rng=None):
        self.config = config or LidarConfig()
        self.profile = prof = profile(self.config.profile)
        self.rng = rng if rng is not None else np.random.default_rng()
        self.beams = prof.beams
        self.angle_increment = prof.angle_increment
        full_turn = prof.beams >= prof.steps_per_turn
        if full_turn:
            self.angle_min = -math.pi if self.config.angle_convention == "report" else 0.0
        else:
            self.angle_min = -0.5 * (prof.beams - 1) * self.angle_increment
        self.angle_max = self.angle_min + (prof.beams - 1) * self.angle_increment
        self.angles = self.angle_min + np.arange(prof.beams) * self.angle_increment
        rate = self.config.rate if self.config.rate is not None else prof.rate
        self.scan_time = 1.0 / rate
        # Beams are measured in order over one turn (of which a partial field of
        # view uses a part); with skew off the scan is an instant snapshot and
        # says so (time_increment 0).
        self.time_increment = self.scan_time / prof.steps_per_turn \
            if self.config.sweep_skew else 0.0
        self.range_min = prof.range_min
        self.range_max = prof.range_max
        no_echo = self.config.no_echo or prof.no_echo
        self.no_echo_value = 0.0 if no_echo == "zero" else math.inf
        self.dropouts = self.config.dropouts and (prof.dark_range is not None or prof.far_fade)

    def beam_times(self):
        """Offset (s) of each beam's measurement after the scan's stamp."""
        return np.arange(self.beams) * self.time_increment

    def dropout_probability(self, r):
        """Probability (per beam) that a hit at true range r returns no echo."""
        r = np.asarray(r, dtype=float)
        prof = self.profile
        dark = np.zeros(r.shape)
        if prof.dark_range is not None:
            dark = np.where(r > prof.dark_range, DARK_FRACTION, 0.0)
        far = np.zeros(r.shape)
        if prof.far_fade:
            start = FAR_FADE_START * prof.range_max
            far = FAR_FADE_MAX * np.clip((r - start) / (prof.range_max - start), 0.0, 1.0)
        return 1.0 - (1.0 - dark) * (1.0 - far)

    def measure(self, true_ranges):
        """Readings (float32) from true distances (inf = nothing hit)."""
        r = np.asarray(true_ranges, dtype=float)
        echo = (r >= self.range_min) & (r <= self.range_max)
        if self.dropouts:
            p = self.dropout_probability(np.where(echo, r, 0.0))
            echo &= self.rng.random(r.shape) >= p
        out = np.full(r.shape, self.no_echo_value)
        hit = r[echo]
        if self.config.range_noise and hit.size:
            hit = hit + self.rng.normal(0.0, 1.0, hit.shape) * range_sigma(self.profile, hit)
        out[echo] = np.clip(hit, self.range_min, self.range_max)
        return out.astype(np.float32)
