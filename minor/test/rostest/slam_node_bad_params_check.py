#!/usr/bin/env python3
"""rostest (see slam_node_bad_params.test): bad parameters.

Before the hardening, a parameter of the wrong type was ignored (the default
used) and most ranges were not checked: the node started with `particles: ten`,
`resolution: 0.0001`, `sigma_xy: -1` or `use_odom: maybe`. Now it logs
"minor: bad parameter <name>: ..." (ROS_FATAL) and exits with status 1.

Each case runs `rosrun minor slam_node __name:=bad_params_N _<name>:=<value>`
(a private parameter, as roscpp reads `_name:=value`) with a time limit; a node
that starts is killed when it runs out, and fails the case.
"""

import os
import signal
import subprocess
import sys
import unittest

import rostest

RUN_LIMIT = 20.0  # s: a refused start takes about one

# (parameter, value as given on the command line, texts the output must hold)
CASES = [
    ("particles", "ten", ["bad parameter", "particles", "must be an integer", "'ten'"]),
    ("resolution", "0.0001", ["bad parameter", "resolution", "0.0001", "[0.005, 1]"]),
    ("sigma_xy", "-1", ["bad parameter", "sigma_xy", "-1", "(0, 1]"]),
    ("use_odom", "maybe", ["bad parameter", "use_odom", "true or false", "'maybe'"]),
]


def run_node(name, param, value):
    """(exit status or None when it had to be killed, output)"""
    proc = subprocess.Popen(
        ["rosrun", "minor", "slam_node", "__name:=%s" % name, "_%s:=%s" % (param, value)],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
    try:
        out, _ = proc.communicate(timeout=RUN_LIMIT)
        return proc.returncode, out
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGINT)
        try:
            out, _ = proc.communicate(timeout=10.0)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            out, _ = proc.communicate()
        return None, out


class BadParamsCheck(unittest.TestCase):
    def check(self, k):
        param, value, texts = CASES[k]
        status, out = run_node("bad_params_%d" % k, param, value)
        print("%s:=%s -> exit %s\n%s" % (param, value, status, out))
        self.assertIsNotNone(status, "slam_node started with %s:=%s (killed after %.0f s)"
                             % (param, value, RUN_LIMIT))
        self.assertEqual(status, 1, "slam_node exited %s with %s:=%s" % (status, param, value))
        for text in texts:
            self.assertIn(text, out, "the output for %s:=%s does not say '%s'"
                          % (param, value, text))
        self.assertIn("not starting", out)

    def test_particles_not_an_integer(self):
        self.check(0)

    def test_resolution_out_of_range(self):
        self.check(1)

    def test_sigma_xy_negative(self):
        self.check(2)

    def test_use_odom_not_a_bool(self):
        self.check(3)


if __name__ == "__main__":
    rostest.rosrun("minor", "slam_node_bad_params_check", BadParamsCheck, sys.argv)
