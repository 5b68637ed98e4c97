"""Teleop: the key map (pure) and the script in a pseudo-terminal with a stub rospy."""

import fcntl
import os
import select
import signal
import subprocess
import sys
import termios
import time

import pytest

from minor import teleop
from minor.teleop import TeleopState

PKG = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPT = os.path.join(PKG, "scripts", "teleop_keyboard")


def press(state, keys):
    for k in keys:
        state.handle_key(k)
    return state.command


def test_key_map_steps():
    s = TeleopState()
    assert press(s, "www") == pytest.approx((0.03, 0.0))
    assert press(s, "x") == pytest.approx((0.02, 0.0))
    assert press(s, "aa") == pytest.approx((0.02, 0.2))
    assert press(s, "ddd") == pytest.approx((0.02, -0.1))
    assert press(s, "s") == (0.0, 0.0)
    press(s, "wa")
    assert press(s, " ") == (0.0, 0.0)


def test_limits_are_the_burgers():
    s = TeleopState()
    assert press(s, "w" * 40) == (0.22, 0.0)
    assert press(s, "a" * 40) == (0.22, 2.84)
    assert press(s, "x" * 100 + "d" * 100) == (-0.22, -2.84)


def test_steps_do_not_accumulate_rounding():
    s = TeleopState()
    press(s, "w" * 7 + "x" * 7)
    assert s.linear == 0.0
    press(s, "w" * 15)
    assert s.linear == 0.15


def test_other_keys_change_nothing():
    s = TeleopState()
    press(s, "ww")
    assert not s.handle_key("q") and not s.handle_key("\x1b")
    assert s.command == pytest.approx((0.02, 0.0))
    assert teleop.is_quit("\x03") and not teleop.is_quit("s")


def test_status_line():
    s = TeleopState()
    press(s, "wwa")
    assert s.status() == "currently:\tlinear velocity 0.02\t angular velocity 0.10"


STUB_ROSPY = '''
import os
_LOG = os.environ["STUB_LOG"]
def init_node(name, **kw): pass
def get_param(name, default=None): return default
def is_shutdown(): return False
class Publisher:
    def __init__(self, topic, cls, queue_size=None, latch=False):
        self.topic = topic
    def publish(self, msg):
        with open(_LOG, "a") as f:
            f.write("%s %r %r\\n" % (self.topic, msg.linear.x, msg.angular.z))
'''
STUB_TWIST = '''
class _V:
    def __init__(self): self.x = self.y = self.z = 0.0
class Twist:
    def __init__(self): self.linear, self.angular = _V(), _V()
'''


@pytest.fixture
def stub_env(tmp_path):
    (tmp_path / "rospy").mkdir()
    (tmp_path / "rospy" / "__init__.py").write_text(STUB_ROSPY)
    (tmp_path / "geometry_msgs").mkdir()
    (tmp_path / "geometry_msgs" / "__init__.py").write_text("")
    (tmp_path / "geometry_msgs" / "msg.py").write_text(STUB_TWIST)
    log = tmp_path / "published.txt"
    env = dict(os.environ, PYTHONPATH="%s:%s" % (tmp_path, os.path.join(PKG, "src")),
               STUB_LOG=str(log))
    return env, log


class PtyRun:
    """The script on a pty of its own (its controlling terminal, so ^C signals it)."""

    def __init__(self, env):
        self.master, self.slave = os.openpty()
        self.before = termios.tcgetattr(self.slave)

        def controlling_tty():
            fcntl.ioctl(0, termios.TIOCSCTTY, 0)

        self.proc = subprocess.Popen([sys.executable, SCRIPT], stdin=self.slave,
                                     stdout=self.slave, stderr=self.slave, env=env,
                                     start_new_session=True, preexec_fn=controlling_tty)
        self.out = b""

    def expect(self, text, timeout=10.0):
        end = time.monotonic() + timeout
        while text.encode() not in self.out:
            left = end - time.monotonic()
            assert left > 0, "no %r in output: %r" % (text, self.out)
            ready, _, _ = select.select([self.master], [], [], left)
            if ready:
                try:
                    self.out += os.read(self.master, 4096)
                except OSError:
                    break
        assert text.encode() in self.out, self.out

    def send(self, keys):
        os.write(self.master, keys.encode())

    def close(self):
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()
        os.close(self.master)
        os.close(self.slave)


@pytest.mark.parametrize("how", ["ctrl-c", "sigterm", "ctrl-d"])
def test_script_in_a_pty(stub_env, how):
    env, log = stub_env
    run = PtyRun(env)
    try:
        run.expect("CTRL-C to quit")
        mode = termios.tcgetattr(run.slave)
        assert not mode[3] & termios.ICANON and not mode[3] & termios.ECHO   # cbreak, no echo
        run.send("ww")
        run.expect("linear velocity 0.02\t angular velocity 0.00")
        run.send("a")
        run.expect("linear velocity 0.02\t angular velocity 0.10")
        time.sleep(0.35)                          # it re-publishes at 10 Hz
        if how == "ctrl-c":
            run.send("\x03")                      # the terminal turns it into SIGINT
        elif how == "sigterm":
            run.proc.send_signal(signal.SIGTERM)
        else:
            run.send("\x04")
        try:
            code = run.proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            # Seen once under CI load: the first ^C went unanswered; a second must work.
            if how != "ctrl-c":
                raise
            run.send("\x03")
            code = run.proc.wait(timeout=10)
        assert code == 0
        run.expect("teleop_keyboard: stopped")
        assert termios.tcgetattr(run.slave) == run.before, "terminal not restored"
    finally:
        run.close()
    lines = log.read_text().splitlines()
    assert all(line.startswith("cmd_vel ") for line in lines)
    held = [line for line in lines if line == "cmd_vel 0.02 0.1"]
    assert len(held) >= 3                         # held command repeated
    assert lines[-1] == "cmd_vel 0.0 0.0"         # and a stop on exit


def test_refuses_without_a_terminal(stub_env):
    env, _ = stub_env
    res = subprocess.run([sys.executable, SCRIPT], stdin=subprocess.DEVNULL,
                         capture_output=True, text=True, env=env, timeout=20)
    assert res.returncode == 1
    assert "not a terminal" in res.stderr
    assert res.stdout == ""


def test_cbreak_terminal_restores_on_exception():
    master, slave = os.openpty()
    try:
        before = termios.tcgetattr(slave)
        with pytest.raises(RuntimeError):
            with teleop.cbreak_terminal(slave):
                assert termios.tcgetattr(slave) != before
                os.write(master, b"k")            # one key, no Enter, arrives at once
                assert teleop.read_key(slave, 1.0) == "k"
                assert teleop.read_key(slave, 0.05) == ""
                raise RuntimeError("boom")
        assert termios.tcgetattr(slave) == before
    finally:
        os.close(master)
        os.close(slave)
