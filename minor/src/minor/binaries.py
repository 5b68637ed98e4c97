"""Where the package's built executables are, for the Python tools and tests.

slam_offline is C++, built by catkin; the benchmarks, the offline tests and the
end-to-end check run it as a subprocess and find it here.
"""

import os
import shutil
import subprocess

ENV_SLAM_OFFLINE = "MINOR_SLAM_OFFLINE"
ENV_SLAM_NODE = "MINOR_SLAM_NODE"

# <repo>/minor/src/minor/binaries.py -> <repo>; realpath: the devel space imports
# this file through its src/minor link, and the build lives in the checkout.
_REPO = os.path.normpath(os.path.join(os.path.dirname(os.path.realpath(__file__)),
                                      "..", "..", ".."))


def checkout_workspace():
    """<repo>/build/ws (where tools/setup.sh builds) when this package is a
    checkout's source, else None (an installed package)."""
    if not os.path.isfile(os.path.join(_REPO, "minor", "package.xml")):
        return None
    return os.path.join(_REPO, "build", "ws")


def _executable(path):
    return os.path.isfile(path) and os.access(path, os.X_OK)


def find_executable(name, env_var):
    """Path of one of the package's built executables, or None if it is not built.

    In this order: $<env_var>, taken as given even if it is wrong (an explicit
    choice, so a typo must not silently run another build); the checkout's own
    workspace, build/ws/devel/lib/minor/<name>, so that the tools run this
    checkout's build whatever workspace is sourced; what the sourced workspaces
    have (`catkin_find minor <name>`, devel or install); the PATH.
    """
    given = os.environ.get(env_var)
    if given:
        return given
    ws = checkout_workspace()
    if ws:
        built = os.path.join(ws, "devel", "lib", "minor", name)
        if _executable(built):
            return built
    if shutil.which("catkin_find"):
        try:
            out = subprocess.run(["catkin_find", "minor", name],
                                 stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                 universal_newlines=True, timeout=30).stdout
        except (OSError, subprocess.SubprocessError):
            out = ""
        for line in out.splitlines():
            if _executable(line.strip()):
                return line.strip()
    return shutil.which(name)


def find_slam_offline():
    """Path of the slam_offline binary ($MINOR_SLAM_OFFLINE first), or None."""
    return find_executable("slam_offline", ENV_SLAM_OFFLINE)


def find_slam_node():
    """Path of the slam_node binary ($MINOR_SLAM_NODE first), or None."""
    return find_executable("slam_node", ENV_SLAM_NODE)
