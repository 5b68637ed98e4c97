"""First-run checks of a robot for minor, without ROS: findings from what was seen.

check_robot (minor/scripts/check_robot) listens to the scan topic and tf for a
few seconds and hands what it saw to the functions here; each returns findings,
one line each, that say what is wrong and what to do. The expectations come from
the chosen lidar profile (minor.sim.lidars, the same table the simulator uses).
"""

import math
from dataclasses import dataclass
from typing import List, Optional, Sequence, Tuple

from minor.sim.lidars import PROFILES

OK, WARN, ERROR = "OK", "WARN", "ERROR"

# How each driver is installed on ROS Noetic (Ubuntu 20.04); none is a Debian package.
INSTALL = {
    "hls_lfcd_lds_driver": "sudo apt install ros-noetic-hls-lfcd-lds-driver",
    "ld08_driver": "git clone -b noetic https://github.com/ROBOTIS-GIT/ld08_driver.git "
                   "into your catkin workspace's src, then catkin_make",
    "rplidar_ros": "sudo apt install ros-noetic-rplidar-ros",
    "urg_node": "sudo apt install ros-noetic-urg-node",
    "sick_scan": "sudo apt install ros-noetic-sick-scan (LMS1xx/5xx), or "
                 "sicktoolbox_wrapper from source for an LMS2xx",
}

RATE_TOLERANCE = 0.25       # share of the profile's rate a measured rate may be off
BEAMS_TOLERANCE = 0.10      # share of the profile's beam count
RANGE_TOLERANCE = 0.25      # share of the profile's range_max
FOV_TOLERANCE = math.radians(10.0)
MIN_VALID_SHARE = 0.2       # fewer valid readings than this: blocked or wrong limits
MAX_STAMP_AGE = 1.0         # s between a scan's end (stamp + scan_time) and its arrival
LEVEL_TOLERANCE = 0.05      # rad of roll or pitch off 0 / pi before a laser is tilted


@dataclass
class Finding:
    level: str      # OK, WARN or ERROR
    text: str       # what was seen and what to do, one line

    def __str__(self):
        return "%-5s %s" % (self.level, self.text)


@dataclass
class ScanSample:
    """The fields of one sensor_msgs/LaserScan that the checks need."""
    stamp: float            # s, header stamp
    received: float         # s, when it arrived (same clock as stamp)
    frame_id: str
    angle_min: float
    angle_max: float
    angle_increment: float
    time_increment: float
    scan_time: float
    range_min: float
    range_max: float
    ranges: Sequence[float]

    @classmethod
    def from_msg(cls, msg, received):
        return cls(msg.header.stamp.to_sec(), received, msg.header.frame_id, msg.angle_min,
                   msg.angle_max, msg.angle_increment, msg.time_increment, msg.scan_time,
                   msg.range_min, msg.range_max, list(msg.ranges))

    def valid_share(self):
        """Share of beams that are hits the REP 117 way."""
        if not self.ranges:
            return 0.0
        n = sum(1 for r in self.ranges
                if math.isfinite(r) and self.range_min <= r <= self.range_max)
        return n / len(self.ranges)


def driver_advice(lidar):
    prof = PROFILES[lidar]
    return "%s (%s)" % (prof.driver, INSTALL.get(prof.driver, "see its documentation"))


def check_scans(samples: List[ScanSample], topic: str, lidar: str, listened: float,
                other_scan_topics: Sequence[str] = ()) -> List[Finding]:
    """Is the scan arriving, at what rate, in which frame, and is it the profile's laser?"""
    prof = PROFILES[lidar]
    if not samples:
        if other_scan_topics:
            # A driver's own topic is called scan: suggest that one first.
            best = sorted(other_scan_topics, key=lambda t: t.rsplit("/", 1)[-1] != "scan")[0]
            return [Finding(ERROR, "no LaserScan on %s in %.0f s, but %s publish(es) one: "
                            "remap it (robot.launch scan_topic:=%s, check_robot --scan-topic %s)"
                            % (topic, listened, ", ".join(other_scan_topics), best, best))]
        return [Finding(ERROR, "no LaserScan on %s in %.0f s and none on any topic: start the "
                        "laser's driver, %s, or robot.launch lidar:=%s" %
                        (topic, listened, driver_advice(lidar), lidar))]
    out = []
    last = samples[-1]
    frames = sorted({s.frame_id for s in samples})
    if len(samples) >= 2 and last.stamp > samples[0].stamp:
        rate = (len(samples) - 1) / (last.stamp - samples[0].stamp)
        if abs(rate - prof.rate) > RATE_TOLERANCE * prof.rate:
            out.append(Finding(WARN, "%s arrives at %.1f Hz, the %s profile expects %.1f Hz: set "
                               "the driver's scan rate (motor speed) or pick the matching lidar:="
                               % (topic, rate, lidar, prof.rate)))
        else:
            out.append(Finding(OK, "%s arrives at %.1f Hz (%s: %.1f Hz)"
                               % (topic, rate, lidar, prof.rate)))
    else:
        out.append(Finding(WARN, "only %d scan(s) with rising stamps on %s in %.0f s: the driver "
                           "stalls or stamps scans with a fixed time; listen longer "
                           "(--duration) or fix its clock" % (len(samples), topic, listened)))
    if any(not f for f in frames):
        out.append(Finding(ERROR, "scans on %s have an empty frame_id: set the driver's frame_id "
                           "param (robot.launch laser_frame:=...)" % topic))
    elif len(frames) > 1:
        out.append(Finding(WARN, "scans on %s come in several frames (%s): one driver per topic"
                           % (topic, ", ".join(frames))))
    else:
        out.append(Finding(OK, "scans are in frame %s" % frames[0]))
    # A scan is stamped at its first beam and complete one turn later.
    age = last.received - last.stamp - max(last.scan_time, 0.0)
    if abs(age) > MAX_STAMP_AGE:
        out.append(Finding(WARN, "scans arrive %.1f s %s their stamp: synchronise the clocks of "
                           "the laser's computer and this one (chrony), or set /use_sim_time "
                           "only with a bag" % (abs(age), "after" if age > 0 else "before")))
    n = len(last.ranges)
    inc = last.angle_increment
    if n == 0 or not math.isfinite(inc) or inc == 0.0:
        out.append(Finding(ERROR, "scans on %s have %d beams and angle_increment %g: the driver "
                           "is misconfigured" % (topic, n, inc)))
        return out
    end = last.angle_min + (n - 1) * inc
    if abs(end - last.angle_max) > 1.5 * abs(inc):
        out.append(Finding(WARN, "angle_min + (n-1) * increment is %.3f rad, angle_max %.3f: "
                           "minor trusts angle_min and the increment; check the driver's angle "
                           "params" % (end, last.angle_max)))
    if abs(n - prof.beams) > BEAMS_TOLERANCE * prof.beams:
        out.append(Finding(WARN, "%d beams a scan, the %s profile expects %d: pick the matching "
                           "lidar:= (or the driver's resolution settings)"
                           % (n, lidar, prof.beams)))
    full_turn = abs(n * abs(inc) - 2 * math.pi) < abs(inc)
    fov = 2 * math.pi if full_turn else abs(inc) * (n - 1)
    if abs(fov - prof.fov) > FOV_TOLERANCE:
        out.append(Finding(WARN, "the beams cover %.0f deg, the %s profile %.0f deg: pick the "
                           "matching lidar:= or check the driver's angle limits"
                           % (math.degrees(fov), lidar, math.degrees(prof.fov))))
    else:
        out.append(Finding(OK, "%d beams over %.0f deg" % (n, math.degrees(fov))))
    if abs(last.range_max - prof.range_max) > RANGE_TOLERANCE * prof.range_max:
        out.append(Finding(WARN, "range_max is %.1f m, the %s profile's %.1f m: pick the "
                           "matching lidar:= (params file) for this laser"
                           % (last.range_max, lidar, prof.range_max)))
    if not 0.0 <= last.range_min < last.range_max:
        out.append(Finding(ERROR, "range_min %.3f / range_max %.3f m make every reading "
                           "invalid: fix the driver's range params" %
                           (last.range_min, last.range_max)))
    share = sum(s.valid_share() for s in samples) / len(samples)
    if share < MIN_VALID_SHARE:
        out.append(Finding(WARN, "only %.0f %% of the readings are valid hits: the laser is "
                           "blocked (cover, cable, robot parts), in open space, or its "
                           "range_min/range_max are wrong" % (100 * share)))
    else:
        out.append(Finding(OK, "%.0f %% of the readings are valid hits" % (100 * share)))
    if last.time_increment < 0:
        out.append(Finding(OK, "time_increment < 0: the laser spins clockwise (handled)"))
    return out


Transform = Tuple[float, float, float, float, float, float]   # x y z roll pitch yaw


def check_tf(laser_frame: str, base_frame: str, odom_frame: str,
             laser_in_base: Optional[Transform], base_in_odom: Optional[Transform],
             use_odom: bool = True) -> List[Finding]:
    """Is there a tf from the laser to the base and from the base to odom (REP 105)?"""
    out = []
    if laser_in_base is None:
        out.append(Finding(ERROR, "no tf from %s to %s: publish the laser's mount, "
                           "robot.launch laser_x:= laser_y:= laser_z:= laser_yaw:= (or your "
                           "URDF through robot_state_publisher)" % (base_frame, laser_frame)))
    else:
        x, y, z, roll, pitch, yaw = laser_in_base
        upside_down = abs(abs(roll) - math.pi) < LEVEL_TOLERANCE
        level = (abs(roll) < LEVEL_TOLERANCE or upside_down) and abs(pitch) < LEVEL_TOLERANCE
        if not level:
            out.append(Finding(WARN, "the laser is tilted (roll %.2f, pitch %.2f rad) on %s: "
                               "minor maps in 2D; mount it level or fix the transform"
                               % (roll, pitch, base_frame)))
        else:
            out.append(Finding(OK, "tf %s -> %s: x %.3f y %.3f z %.3f yaw %.2f%s"
                               % (base_frame, laser_frame, x, y, z, yaw,
                                  ", upside down (handled)" if upside_down else "")))
    if base_in_odom is None:
        if use_odom:
            out.append(Finding(ERROR, "no tf from %s to %s: start the robot's odometry "
                               "(e.g. turtlebot3_bringup) or map without it, use_odom:=false"
                               % (odom_frame, base_frame)))
        else:
            out.append(Finding(OK, "no odometry tf, and use_odom is false"))
    else:
        out.append(Finding(OK, "tf %s -> %s" % (odom_frame, base_frame)))
    return out


def has_error(findings):
    return any(f.level == ERROR for f in findings)
