#!/usr/bin/python3
"""rviz with the package's config under Xvfb: it must stay up, create every display (each topic of
the config is subscribed by rviz), print no error, and draw the layers (screenshot)."""
import os
import shutil
import subprocess
import time
import unittest

import rosgraph.masterapi
import rospy
import rostest
import yaml

RVIZ_NODE = "/rviz_config_check"
# Harmless lines: Debian's rviz asks rospack for the media_export package at start-up; Mesa's
# software GL under Xvfb reports a sampler warning when it links the shaders of the Map display
# (indexed_8bit_image), which draws the map all the same.
KNOWN_NOISE = ("media_export", "indexed_8bit_image")


def config_topics(config_path):
    with open(config_path) as f:
        config = yaml.safe_load(f)
    topics = []
    for display in config["Visualization Manager"]["Displays"]:
        if not display.get("Enabled", True):
            continue
        for key in ("Topic", "Marker Topic"):
            if key in display:
                topics.append(display[key])
    # The package's Surfaces panel listens to the post-filter's surfaces.
    for panel in config.get("Panels", []):
        if panel.get("Class") == "reflection_classifier/Surfaces":
            topics.append("/" + panel.get("Namespace", "postfilter") + "/surfaces")
    return topics


def free_display():
    for number in range(91, 120):
        if not os.path.exists("/tmp/.X%d-lock" % number):
            return ":%d" % number
    raise RuntimeError("no free X display number")


class RvizConfigTest(unittest.TestCase):
    def test_config_loads_and_draws(self):
        if shutil.which("rviz") is None or shutil.which("Xvfb") is None:
            self.skipTest("rviz or Xvfb is not installed")
        config = rospy.get_param("~config")
        screenshot = rospy.get_param("~screenshot")
        display = free_display()
        xvfb = subprocess.Popen(["Xvfb", display, "-screen", "0", "1400x900x24", "-nolisten", "tcp"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        log = open(os.path.splitext(screenshot)[0] + ".log", "w+")
        rviz = None
        try:
            time.sleep(1.0)
            env = dict(os.environ, DISPLAY=display)
            rviz = subprocess.Popen(["rviz", "-d", config, "__name:=" + RVIZ_NODE[1:]], env=env,
                                    stdout=log, stderr=subprocess.STDOUT)
            wanted = set(config_topics(config))
            self.assertGreaterEqual(len(wanted), 10)
            master = rosgraph.masterapi.Master("/test_rviz_config")
            subscribed = set()
            deadline = time.time() + 60.0
            while time.time() < deadline and not wanted <= subscribed:
                time.sleep(1.0)
                self.assertIsNone(rviz.poll(), "rviz exited")
                _, subscribers, _ = master.getSystemState()
                subscribed = {topic for topic, nodes in subscribers if RVIZ_NODE in nodes}
            self.assertEqual(wanted - subscribed, set(), "displays that did not subscribe")
            time.sleep(15.0)  # the demo's map, layers and surfaces arrive
            self.assertIsNone(rviz.poll(), "rviz exited")
            from PIL import ImageGrab
            image = ImageGrab.grab(xdisplay=display)
            image.save(screenshot)
            # The map's free cells and the layers: a drawn view is far from one flat colour.
            colours = image.convert("RGB").getcolors(maxcolors=1 << 20) or []
            print("rviz: %d displays subscribed, screenshot %s (%dx%d, %d colours)" %
                  (len(wanted), screenshot, image.width, image.height, len(colours)))
            self.assertGreater(len(colours), 50)
        finally:
            if rviz is not None:
                rviz.terminate()
                try:
                    rviz.wait(10)
                except subprocess.TimeoutExpired:
                    rviz.kill()
            xvfb.terminate()
            xvfb.wait(10)
        log.seek(0)
        errors = [line.strip() for line in log
                  if ("ERROR" in line or "failed to load" in line)
                  and not any(noise in line for noise in KNOWN_NOISE)]
        self.assertEqual(errors, [], "rviz printed errors")


if __name__ == "__main__":
    rospy.init_node("test_rviz_config")
    rostest.rosrun("reflection_classifier", "rviz_config", RvizConfigTest)
