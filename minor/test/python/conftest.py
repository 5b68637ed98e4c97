"""The tests' one sys.path set-up, so that they run without a catkin devel space:
the package under <repo>/minor/src, and minor/test/support for make_test_bag (a rostest
node that the offline tests import too)."""
import os
import sys

_PKG = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
for _path in (os.path.join(_PKG, "test", "support"), os.path.join(_PKG, "src")):
    if _path not in sys.path:
        sys.path.insert(0, _path)
