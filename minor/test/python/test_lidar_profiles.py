"""The lidar profiles in minor/config/ (no ROS master): each loads, names only
parameters the node knows, and its comment's sensor figures (range, field of view,
beams, rate) are the ones the simulator emulates for that lidar (minor.sim.lidars).
The last tests check that the comparisons catch a real mismatch."""

import math
import os
import re
import subprocess

import pytest
import yaml

from minor.sim.lidars import PROFILES
from offline_tool import SLAM_OFFLINE, needs_binary

HERE = os.path.dirname(os.path.realpath(__file__))
CONFIG = os.path.abspath(os.path.join(HERE, "..", "..", "config"))
# "# Sensor: MODEL; range 0.12-3.5 m; field of view 360 deg; 360 beams; 5 Hz;"
SENSOR = re.compile(r"^# Sensor: [^;]+; range ([\d.]+)-([\d.]+) m; field of view ([\d.]+) deg; "
                    r"(\d+) beams; ([\d.]+) Hz;", re.M)


def profile_path(name):
    return os.path.join(CONFIG, name + ".yaml")


def sensor_line(text):
    m = SENSOR.search(text)
    assert m, "no '# Sensor: ...; range A-B m; field of view F deg; N beams; R Hz;' line"
    lo, hi, fov, beams, rate = m.groups()
    return float(lo), float(hi), float(fov), int(beams), float(rate)


def assert_matches_simulator(name, text):
    lo, hi, fov, beams, rate = sensor_line(text)
    p = PROFILES[name]
    assert lo == pytest.approx(p.range_min), "range_min"
    assert hi == pytest.approx(p.range_max), "range_max"
    # Sheets round the field of view (the URG-04LX's 240 deg are 681 steps, 239.4 deg).
    assert fov == pytest.approx(math.degrees(p.fov), abs=1.0), "field of view"
    assert beams == p.beams, "beams"
    assert rate == pytest.approx(p.rate), "rate"


def known_params():
    out = subprocess.run([SLAM_OFFLINE, "--print-params"], capture_output=True, text=True,
                         check=True).stdout
    return {ln.split(":", 1)[0].strip() for ln in out.splitlines() if ":" in ln}


def test_every_simulated_lidar_has_a_profile_and_back():
    files = {f[:-5] for f in os.listdir(CONFIG) if f.endswith(".yaml")} - {"slam"}
    assert files == set(PROFILES)


@pytest.mark.parametrize("name", sorted(PROFILES))
def test_profile_loads_and_states_the_simulated_sensor(name):
    with open(profile_path(name)) as f:
        text = f.read()
    params = yaml.safe_load(text)
    assert isinstance(params, dict) and params
    assert_matches_simulator(name, text)
    assert "Source:" in text, "the comment names its data sheet"


@needs_binary
@pytest.mark.parametrize("name", sorted(PROFILES))
def test_profile_names_only_known_parameters(name):
    with open(profile_path(name)) as f:
        params = yaml.safe_load(f)
    unknown = set(params) - known_params()
    assert not unknown, "unknown to the node: %s" % sorted(unknown)


@pytest.mark.parametrize("name", sorted(PROFILES))
def test_scan_queue_holds_two_seconds_of_the_sensor(name):
    with open(profile_path(name)) as f:
        params = yaml.safe_load(f)
    with open(os.path.join(CONFIG, "slam.yaml")) as f:
        default = yaml.safe_load(f)["scan_queue_size"]
    assert params.get("scan_queue_size", default) >= 2 * PROFILES[name].rate - 0.5


def test_lds01_profile_is_the_defaults():
    with open(profile_path("lds01")) as f:
        lds01 = yaml.safe_load(f)
    with open(os.path.join(CONFIG, "slam.yaml")) as f:
        defaults = yaml.safe_load(f)
    assert {k: defaults[k] for k in lds01} == lds01


def test_a_wrong_range_in_the_comment_is_caught():
    with open(profile_path("urg04lx")) as f:
        text = f.read()
    bad = text.replace("range 0.06-4.095 m", "range 0.06-5.6 m")
    assert bad != text
    with pytest.raises(AssertionError, match="range_max"):
        assert_matches_simulator("urg04lx", bad)
    bad = text.replace("; 10 Hz;", "; 40 Hz;")
    assert bad != text
    with pytest.raises(AssertionError, match="rate"):
        assert_matches_simulator("urg04lx", bad)


@needs_binary
def test_an_unknown_parameter_is_caught():
    assert "hole_width" in known_params()
    assert "hole_widht" not in known_params()
