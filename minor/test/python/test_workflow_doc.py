"""The "Record -> replay -> save -> evaluate" walk-through of
docs/record_replay_evaluate.md, run as it is written there: the commands are
read from the page's marked block, only /tmp is moved into this test's own
folder, and every roslaunch gets a master on a free port of its own. The scores
the two evaluate lines print must be good ones (ATE <= 0.05 m, F1 >= 0.90 for
the live replay and for slam_offline), and the logs of the simulated run, of
its replay and of slam_offline must hold no warning or error: a healthy run is
quiet.

It drives a whole lap of the simulated world in real time and replays it, so it
takes some minutes.
"""

import os
import re
import shutil
import signal
import socket
import subprocess
import tempfile
import time

import pytest

from minor.binaries import find_slam_node
from offline_tool import SLAM_OFFLINE

REPO = os.path.abspath(os.path.join(os.path.dirname(os.path.realpath(__file__)),
                                    "..", "..", ".."))
DOC = os.path.join(REPO, "docs", "record_replay_evaluate.md")
BEGIN, END = "<!-- workflow-commands:begin -->", "<!-- workflow-commands:end -->"
# What the page tells the user to wait for before the next step, per launch file.
WAIT_FOR = {"slam.launch": "autodrive: route finished",
            "bag.launch": "Done."}
LAUNCH_TIMEOUT_S = 600.0
MAX_ATE_M, MIN_F1 = 0.05, 0.90
SCORES = re.compile(r"^scores: ATE ([0-9.]+) m, precision ([0-9.]+), recall ([0-9.]+), "
                    r"F1 ([0-9.]+)", re.M)
# A warning or error line of roscpp/rospy (console), of roslaunch, or of tf2.
ALARM = re.compile(r"^\s*\[\s*(WARN|ERROR|FATAL)\s*\]|\bWarning:|TF_REPEATED_DATA|"
                   r"does not exist|^\s*Error", re.M)


def doc_commands(text):
    """The shell commands of the page's marked block, continuation lines joined,
    comments and blank lines left out."""
    assert BEGIN in text and END in text, "%s lacks its command markers" % DOC
    block = text.split(BEGIN, 1)[1].split(END, 1)[0]
    body = block.split("```bash", 1)[1].rsplit("```", 1)[0]
    commands, current = [], ""
    for line in body.splitlines():
        stripped = line.strip()
        if not current and (not stripped or stripped.startswith("#")):
            continue
        current += stripped[:-1] + " " if stripped.endswith("\\") else stripped
        if not stripped.endswith("\\"):
            commands.append(current.strip())
            current = ""
    return commands


def test_doc_commands_are_parsed():
    with open(DOC) as f:
        text = f.read()
    cmds = doc_commands(text)
    assert [c.split()[0] for c in cmds] == ["roslaunch", "roslaunch", "rosservice",
                                            "rosrun", "rosrun", "rosrun"], cmds
    for launch, line in WAIT_FOR.items():
        assert any(launch in c for c in cmds)
        assert line in text, "the page no longer says to wait for %r" % line
    assert all("rate:=" in c for c in cmds if "bag.launch" in c)
    assert not any("--map-to-world" in c for c in cmds), "no one should type a transform"


def _free_port():
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


def _wait_for(path, needle, proc, timeout):
    deadline = time.time() + timeout
    while time.time() < deadline:
        with open(path, errors="replace") as f:
            if any(line.strip().endswith(needle) for line in f.read().splitlines()):
                return True
        if proc.poll() is not None:
            return False
        time.sleep(1.0)
    return False


def _stop(proc, timeout=90.0):
    """Ctrl-C as a terminal sends it (to the launch's process group), then waits."""
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGINT)
        try:
            proc.wait(timeout)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


@pytest.fixture(scope="module")
def workflow():
    if not find_slam_node() or not SLAM_OFFLINE or not shutil.which("roslaunch"):
        pytest.skip("slam_node / slam_offline not built, or ROS not sourced")
    with open(DOC) as f:
        commands = doc_commands(f.read())
    tmp = tempfile.mkdtemp(prefix="minor_workflow_")
    env = dict(os.environ, HOME=os.path.join(tmp, "home"), ROS_HOME=os.path.join(tmp, "ros"),
               PYTHONUNBUFFERED="1")
    os.makedirs(env["HOME"])
    results = {"dir": tmp, "logs": {}, "outputs": {}}
    launch, step = None, 0
    try:
        for cmd in commands:
            cmd = cmd.replace("/tmp/", tmp + "/")
            step += 1
            log = os.path.join(tmp, "step%d.log" % step)
            if cmd.startswith("roslaunch"):
                if launch is not None:
                    _stop(launch)
                env["ROS_MASTER_URI"] = "http://localhost:%d" % _free_port()
                with open(log, "w") as out:
                    launch = subprocess.Popen(["bash", "-c", cmd], stdout=out,
                                              stderr=subprocess.STDOUT, env=env,
                                              start_new_session=True)
                name = next(k for k in WAIT_FOR if k in cmd)
                assert _wait_for(log, WAIT_FOR[name], launch, LAUNCH_TIMEOUT_S), \
                    "%s: no %r in %s" % (cmd, WAIT_FOR[name], log)
                results["logs"][name] = log
                if name == "slam.launch":  # nothing to do in it: Ctrl-C at once
                    _stop(launch)
                    launch = None
                continue
            if cmd.startswith("rosrun") and launch is not None:
                _stop(launch)  # the offline steps need no master
                launch = None
            res = subprocess.run(["bash", "-c", cmd], stdout=subprocess.PIPE,
                                 stderr=subprocess.PIPE, universal_newlines=True, env=env,
                                 timeout=LAUNCH_TIMEOUT_S)
            with open(log, "w") as out:
                out.write(res.stdout + res.stderr)
            assert res.returncode == 0, "%s failed:\n%s%s" % (cmd, res.stdout, res.stderr)
            results["outputs"][cmd] = (res.stdout, res.stderr)
    finally:
        if launch is not None:
            _stop(launch)
    yield results
    shutil.rmtree(tmp, ignore_errors=True)


def _scores(workflow, which):
    for cmd, (out, _) in workflow["outputs"].items():
        if "evaluate" in cmd and which in cmd:
            m = SCORES.search(out)
            assert m, "no scores line in:\n%s" % out
            ate, precision, recall, f1 = (float(v) for v in m.groups())
            print("%s: ATE %.4f m, precision %.3f, recall %.3f, F1 %.3f"
                  % (which, ate, precision, recall, f1))
            return ate, f1, out
    raise AssertionError("no evaluate line for %s" % which)


def test_offline_map_scores(workflow):
    ate, f1, out = _scores(workflow, "/off/map.yaml")
    assert ate <= MAX_ATE_M and f1 >= MIN_F1, out


def test_live_replay_scores(workflow):
    ate, f1, out = _scores(workflow, "/replay.yaml")
    assert ate <= MAX_ATE_M and f1 >= MIN_F1, out


def _alarms(text):
    plain = re.sub(r"\x1b\[[0-9;]*m", "", text)  # roscpp colours its WARN and ERROR lines
    return [line for line in plain.splitlines() if ALARM.search(line)]


def test_slam_offline_is_quiet_on_a_healthy_run(workflow):
    stderr = next(err for cmd, (_, err) in workflow["outputs"].items() if "slam_offline" in cmd)
    assert not _alarms(stderr), stderr


@pytest.mark.parametrize("launch", ["slam.launch", "bag.launch"])
def test_the_launches_are_quiet_on_a_healthy_run(workflow, launch):
    """The simulated run (step 1) and its live replay (step 2), shutdown included."""
    with open(workflow["logs"][launch], errors="replace") as f:
        alarms = _alarms(f.read())
    assert not alarms, "\n".join(alarms)

