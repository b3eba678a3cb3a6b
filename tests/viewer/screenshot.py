#!/usr/bin/python3
"""A screenshot of a run folder's viewer.html at time T, for the docs (docs/images/viewer*.png):

  tests/viewer/screenshot.py RUN_DIR OUT.png T [FOLLOWER] [--zones] [--width W --height H]

FOLLOWER (1-based) is clicked, so that its details, neighbour links and error curve show."""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(__file__))
import viewer_test  # noqa: E402
from selenium.webdriver.common.action_chains import ActionChains  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("run_dir")
parser.add_argument("out")
parser.add_argument("t", type=float)
parser.add_argument("follower", type=int, nargs="?", default=0)
parser.add_argument("--zones", action="store_true")
parser.add_argument("--width", type=int, default=1280)
parser.add_argument("--height", type=int, default=800)
a = parser.parse_args()
work = os.path.join(a.run_dir, ".screenshot")
driver = viewer_test.browser(work, f"{a.width},{a.height}")
try:
    page = viewer_test.Page(driver, os.path.join(a.run_dir, "viewer.html"))
    page.scrub(a.t)
    if a.zones:
        page.set_toggle("zones", True)
    if a.follower:
        frame = page.js("return window.ptnsbViewer.frame();")
        x, y = page.js("return window.ptnsbViewer.position(arguments[0]);", a.follower - 1)
        px, py = page.project(x, y)
        w, h = page.size()
        ActionChains(driver).move_to_element_with_offset(page.canvas, int(px - w / 2), int(py - h / 2)) \
            .click().perform()
        page.drawn()
    driver.save_screenshot(a.out)
finally:
    driver.quit()
