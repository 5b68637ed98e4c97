"""The tests' one sys.path set-up, so that they run without a catkin devel space:
the package under <repo>/minor/src, and minor/test/support for make_test_bag (a rostest
node that the offline tests import too)."""
import os
import pathlib
import shutil
import sys
import tempfile

import pytest

_PKG = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
for _path in (os.path.join(_PKG, "test", "support"), os.path.join(_PKG, "src")):
    if _path not in sys.path:
        sys.path.insert(0, _path)


# Every test writes under its own folder and removes it: pytest's own tmp_path
# folders outlive the run (the last three runs are kept), so both fixtures are
# replaced by folders that go when their test, or the session, ends.
@pytest.fixture
def tmp_path():
    folder = tempfile.mkdtemp(prefix="minor_test_")
    yield pathlib.Path(folder)
    shutil.rmtree(folder, ignore_errors=True)


class _SessionFolders:
    """tmp_path_factory's mktemp, in one folder removed when the session ends."""

    def __init__(self):
        self.root = tempfile.mkdtemp(prefix="minor_tests_")

    def mktemp(self, basename, numbered=True):
        if not numbered:
            path = pathlib.Path(self.root) / basename
            path.mkdir()
            return path
        return pathlib.Path(tempfile.mkdtemp(prefix=basename, dir=self.root))


@pytest.fixture(scope="session")
def tmp_path_factory():
    folders = _SessionFolders()
    yield folders
    shutil.rmtree(folders.root, ignore_errors=True)
