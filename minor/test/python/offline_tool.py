"""Where the tests find the built slam_offline, and a marker for tests that need it."""

import os
import shutil
import subprocess

import pytest

# realpath: the tests also run through the catkin workspace's link to the package.
REPO = os.path.abspath(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "..", ".."))


def find_slam_offline():
    env = os.environ.get("MINOR_SLAM_OFFLINE")
    if env:
        return env if os.access(env, os.X_OK) else None
    built = os.path.join(REPO, "build", "ws", "devel", "lib", "minor", "slam_offline")
    if os.access(built, os.X_OK):
        return built
    if shutil.which("catkin_find"):
        try:
            out = subprocess.run(["catkin_find", "minor", "slam_offline"], stdout=subprocess.PIPE,
                                 stderr=subprocess.DEVNULL, universal_newlines=True, timeout=30)
            for line in out.stdout.split():
                if os.access(line, os.X_OK):
                    return line
        except (OSError, subprocess.SubprocessError):
            pass
    return None


SLAM_OFFLINE = find_slam_offline()
needs_binary = pytest.mark.skipif(
    SLAM_OFFLINE is None,
    reason="slam_offline is not built (run tools/setup.sh, or set MINOR_SLAM_OFFLINE)")
