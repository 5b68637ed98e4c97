"""The simulator core stays ROS-free, and the benchmark script runs."""

import os
import subprocess
import sys

PKG = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
ENV = dict(os.environ, PYTHONPATH=os.path.join(PKG, "src"))


def test_core_imports_no_ros():
    code = ("import sys\n"
            "import minor.sim.world, minor.sim.raycast, minor.sim.robot, minor.sim.lds01\n"
            "import minor.sim.simulator, minor.sim.autodrive, minor.teleop\n"
            "bad = [m for m in sys.modules if m.split('.')[0] in "
            "('rospy', 'rosgraph', 'genpy', 'tf2_ros')]\n"
            "assert not bad, bad\n")
    res = subprocess.run([sys.executable, "-c", code], env=ENV, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr


def test_benchmark_prints_figures():
    res = subprocess.run([sys.executable, os.path.join(PKG, "scripts", "benchmark_sim"),
                          os.path.join(PKG, "worlds", "room.yaml"), "--seconds", "0.2",
                          "--sim-seconds", "1"], env=ENV, capture_output=True, text=True,
                         timeout=120)
    assert res.returncode == 0, res.stderr
    row = [line for line in res.stdout.splitlines() if line.startswith("room")]
    assert len(row) == 1
    scans_per_s = float(row[0].split()[3])
    assert scans_per_s > 50      # 5 Hz needs 5; anything slower is a regression
