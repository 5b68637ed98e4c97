#!/usr/bin/env python3
"""rviz with slam.rviz under Xvfb: starts without errors and shows the map.

Runs while the simulator, autodrive and the slam node map a world; starts its own
Xvfb and rviz, takes a screenshot with ImageMagick's `import`, and checks that
the map is drawn (free-space pixels of rviz's map colour scheme). Skips with a
message where Xvfb or import is missing.
"""
import os
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

import rospy
import rostest

HERE = os.path.dirname(os.path.abspath(__file__))
CONFIG = os.path.join(HERE, "..", "rviz", "slam.rviz")


def read_ppm(path):
    import numpy as np
    with open(path, "rb") as f:
        data = f.read()
    parts = data.split(maxsplit=4)
    assert parts[0] == b"P6", "not a binary PPM"
    w, h = int(parts[1]), int(parts[2])
    pixels = np.frombuffer(parts[4][: w * h * 3], dtype=np.uint8)
    return pixels.reshape(h, w, 3)


class RvizScreenshot(unittest.TestCase):
    def test_rviz_shows_the_map(self):
        xvfb, grab = shutil.which("Xvfb"), shutil.which("import")
        if not xvfb or not grab or not shutil.which("rviz"):
            self.skipTest("Xvfb, ImageMagick's import or rviz is missing: rviz not checked")
        display = ":%d" % (90 + os.getpid() % 9)
        out_dir = rospy.get_param("~out_dir", tempfile.mkdtemp(prefix="minor_rviz_"))
        os.makedirs(out_dir, exist_ok=True)
        server = subprocess.Popen([xvfb, display, "-screen", "0", "1280x800x24", "-nolisten",
                                   "tcp"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        env = dict(os.environ, DISPLAY=display, LIBGL_ALWAYS_SOFTWARE="1")
        log_path = os.path.join(out_dir, "rviz.log")
        log = open(log_path, "w")
        rviz = None
        try:
            time.sleep(2.0)
            rviz = subprocess.Popen(["rviz", "-d", CONFIG], env=env, stdout=log,
                                    stderr=subprocess.STDOUT)
            # Let the map arrive (published every 2 s) and rviz draw it.
            deadline = time.time() + float(rospy.get_param("~wait", 40.0))
            while time.time() < deadline and rviz.poll() is None:
                time.sleep(1.0)
            self.assertIsNone(rviz.poll(), "rviz exited early; see %s" % log_path)
            shot = os.path.join(out_dir, "rviz.ppm")
            subprocess.run([grab, "-display", display, "-window", "root", shot], check=True,
                           timeout=60)
            subprocess.run(["convert", shot, os.path.join(out_dir, "rviz.png")], check=False)
            img = read_ppm(shot).astype(int)
            # rviz's "map" scheme draws free cells light grey (about 254 * alpha over the
            # dark background) and occupied cells black; count map-like light pixels.
            light = ((img[:, :, 0] > 150) & (abs(img[:, :, 0] - img[:, :, 1]) < 12) &
                     (abs(img[:, :, 1] - img[:, :, 2]) < 12)).sum()
            rospy.loginfo("rviz screenshot %s: %d light pixels", shot, light)
            self.assertGreater(light, 20000, "no map visible in the screenshot %s" % shot)
        finally:
            if rviz is not None and rviz.poll() is None:
                rviz.terminate()
                try:
                    rviz.wait(10)
                except subprocess.TimeoutExpired:
                    rviz.kill()
            server.terminate()
            log.close()
        with open(log_path) as f:
            text = f.read()
        # Mesa's software GL rejects one of rviz's optional shaders (indexed 8-bit
        # images) at link time; rviz falls back and draws the map regardless.
        text = text.replace("rviz/glsl120/indexed_8bit_image.vert", "")
        errors = [line for line in text.splitlines()
                  if "[ERROR]" in line and line.split("]:", 1)[-1].strip()]
        self.assertEqual(errors, [], "rviz logged errors: %s" % "".join(errors[:5]))


if __name__ == "__main__":
    rospy.init_node("rviz_check")
    rostest.rosrun("minor", "rviz_check", RvizScreenshot, sys.argv)
