"""Keyboard teleoperation logic, as turtlebot3_teleop_key does it (no ROS here).

Keys: w/x raise/lower the linear speed by 0.01 m/s, a/d raise/lower the
angular speed by 0.1 rad/s, s or space stop; both stay within the burger's
limits (0.22 m/s, 2.84 rad/s). Ctrl-C quits. The command is held and
re-published by the node at a fixed rate, so the simulator's cmd_vel
watchdog never trips while a key command is active.

The terminal helpers put stdin in cbreak mode without echo (keys arrive one
by one, Ctrl-C still raises SIGINT, output is unchanged) and always restore
the saved settings.
"""

import contextlib
import os
import select
import termios
import tty

BURGER_MAX_LINEAR = 0.22    # m/s
BURGER_MAX_ANGULAR = 2.84   # rad/s
LINEAR_STEP = 0.01          # m/s per key press
ANGULAR_STEP = 0.1          # rad/s per key press
QUIT_KEYS = ("\x03", "\x04")   # Ctrl-C (if it arrives as a byte), Ctrl-D

BANNER = """\
Control Your TurtleBot3 (burger)!
---------------------------
Moving around:
        w
   a    s    d
        x

w/x : increase/decrease linear velocity (Burger : ~ %.2f)
a/d : increase/decrease angular velocity (Burger : ~ %.2f)

space key, s : force stop

CTRL-C to quit
"""


def _clamp(value, limit):
    return max(-limit, min(limit, value))


class TeleopState:
    """The commanded (linear, angular) speeds and how keys change them."""

    def __init__(self, max_linear=BURGER_MAX_LINEAR, max_angular=BURGER_MAX_ANGULAR,
                 linear_step=LINEAR_STEP, angular_step=ANGULAR_STEP):
        self.max_linear = float(max_linear)
        self.max_angular = float(max_angular)
        self.linear_step = float(linear_step)
        self.angular_step = float(angular_step)
        self.linear = 0.0
        self.angular = 0.0

    def banner(self):
        return BANNER % (self.max_linear, self.max_angular)

    def handle_key(self, key):
        """Apply one key; returns True if it is a command key (state may be unchanged)."""
        key = key.lower() if len(key) == 1 else key
        if key == "w":
            self.linear = _clamp(round(self.linear + self.linear_step, 6), self.max_linear)
        elif key == "x":
            self.linear = _clamp(round(self.linear - self.linear_step, 6), self.max_linear)
        elif key == "a":
            self.angular = _clamp(round(self.angular + self.angular_step, 6), self.max_angular)
        elif key == "d":
            self.angular = _clamp(round(self.angular - self.angular_step, 6), self.max_angular)
        elif key in ("s", " "):
            self.linear = 0.0
            self.angular = 0.0
        else:
            return False
        return True

    @property
    def command(self):
        """(linear m/s, angular rad/s) to publish."""
        return self.linear, self.angular

    def status(self):
        return "currently:\tlinear velocity %.2f\t angular velocity %.2f" % self.command


def is_quit(key):
    return key in QUIT_KEYS


@contextlib.contextmanager
def cbreak_terminal(fd):
    """Keys without Enter and without echo for the block; restored on any exit."""
    saved = termios.tcgetattr(fd)
    try:
        tty.setcbreak(fd, termios.TCSANOW)
        mode = termios.tcgetattr(fd)
        mode[3] &= ~termios.ECHO
        termios.tcsetattr(fd, termios.TCSANOW, mode)
        yield
    finally:
        termios.tcsetattr(fd, termios.TCSADRAIN, saved)


def read_key(fd, timeout):
    """One key from fd within timeout seconds, '' if none; Ctrl-D at EOF."""
    ready, _, _ = select.select([fd], [], [], timeout)
    if not ready:
        return ""
    data = os.read(fd, 1)
    if not data:
        return "\x04"
    return data.decode("latin-1")
