# Shared helpers for the project's scripts: sourced, never run.
# Puts the system interpreter first so that catkin, rospy and roslaunch never
# pick up a pyenv/virtualenv python3 that cannot import the ROS modules.

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WS="${MINOR_WS:-$ROOT/build/ws}"

export PATH="/usr/local/sbin:/usr/sbin:/usr/bin:/sbin:/bin:$PATH"
unset PYENV_VERSION PYTHONHOME PYTHONPATH VIRTUAL_ENV
# pyenv shims consult these; make "python3" mean /usr/bin/python3 everywhere.
export PYENV_VERSION=system

if [ -f /opt/ros/noetic/setup.bash ]; then
  ROS_FLAVOUR=noetic
else
  ROS_FLAVOUR=debian
  # Debian's ROS calls itself "Debian"; a stale value from another ROS confuses catkin.
  [ "${ROS_DISTRO:-Debian}" = Debian ] || unset ROS_DISTRO
fi

msg() { printf '\033[1m[minor]\033[0m %s\n' "$*" >&2; }
die() { printf '\033[1;31m[minor] error:\033[0m %s\n' "$*" >&2; exit 1; }

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi
}

source_ros() {
  # setup.bash scripts read unset variables; relax nounset while sourcing.
  local had_u=0
  case $- in *u*) had_u=1; set +u ;; esac
  if [ "$ROS_FLAVOUR" = noetic ]; then
    # shellcheck disable=SC1091
    . /opt/ros/noetic/setup.bash
  fi
  if [ -f "$WS/devel/setup.bash" ]; then
    # shellcheck disable=SC1091
    . "$WS/devel/setup.bash"
  fi
  [ "$had_u" = 1 ] && set -u
  export ROS_PYTHON_VERSION=3
  return 0
}
