"""The slam_offline the tests run (minor.binaries finds it), and a marker for
the tests that need it."""

import os

import pytest

from minor.binaries import find_slam_offline

_FOUND = find_slam_offline()
# A $MINOR_SLAM_OFFLINE that points at nothing skips, as an unbuilt binary does.
SLAM_OFFLINE = _FOUND if _FOUND and os.access(_FOUND, os.X_OK) else None
needs_binary = pytest.mark.skipif(
    SLAM_OFFLINE is None,
    reason="slam_offline is not built (run tools/setup.sh, or set MINOR_SLAM_OFFLINE)")
