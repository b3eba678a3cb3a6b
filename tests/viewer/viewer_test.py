#!/usr/bin/python3
"""viewer.html in a real browser (Debian's chromium, chromium-driver and python3-selenium).

  viewer_test.py correctness PTNSB WORK [SCREENSHOTS]   the default ctest `viewer.browser`
  viewer_test.py frame-rate PTNSB WORK [SCREENSHOTS]    the ctest `viewer.frame_rate` (label long)

correctness: a run of the paper's scene (scenes/paper.yaml, built in as `paper`); the page loads
with no console error; scrubbed to t = 3 s, every follower's disc is found in the canvas's pixels
and its centre is within 2 pixels of its trajectory.csv position at t = 3, first in the fitted
view and then zoomed in on each follower until one recorded step moves it by 6 pixels or more (so
that a page drawing the next or the previous step fails); then each toggle changes pixels, and
only where its layer is (trails, R zones, targets, safety activity in this run; obstacles,
deadlocks and contacts in a copy of it whose files list one of each, redrawn with `ptnsb render
DIR --viewer`); on paper-lossy, the links toggle draws each link between its two ends and a
follower's description lists received.csv's ages of what it holds, old ones marked stale.

pictures (part of correctness): the doorway without avoidance and safety (`--set avoidance=false --set safety=false`:
contacts between followers and with the walls) shows summary.json's two contact counts in its info
box and draws as many marks of each kind; on it (also in a window 480 px wide) and on the paper's
and the arena's runs no curve of the plot reaches its caption and no two prescribed-time labels overlap; on robotarium-arena (20 followers)
every follower's colour (the hook, its disc's pixels, its legend swatch) is the frames' palette,
read from include/ptnsb/render/palette.hpp, and the legend lists every follower and every mark.

frame-rate: scenes/swarm-10k.yaml for 0.5 s; the page plays and the intervals between
requestAnimationFrame callbacks are measured: the median must be at most 1000/30 ms.

Waits only on events: WebDriverWait on a flag the page sets (ptnsbViewer.drawn(), the count of
measured frames). Fails loudly when chromium, chromedriver or selenium is missing.
"""
import json
import math
import re

import numpy
import os
import shutil
import subprocess
import sys

HELP = ("install Debian's chromium, chromium-driver and python3-selenium (bash .ci/setup tests does), "
        "and run this with /usr/bin/python3")
try:
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.actions.wheel_input import ScrollOrigin
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import WebDriverWait
except ImportError as error:
    sys.exit(f"FAIL: cannot import selenium ({error}): {HELP}")
for program in ("chromium", "chromedriver"):
    if shutil.which(program) is None:
        sys.exit(f"FAIL: '{program}' is not on PATH: {HELP}")

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL:", message, file=sys.stderr)
    return condition


def run(*args):
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL)


def read_trajectory(path):
    """{time text: [(x, y) of agent 0..N]} and the ordered time texts."""
    rows, order = {}, []
    with open(path) as f:
        next(f)
        for line in f:
            t, agent, x, y = line.split(",")[:4]
            if t not in rows:
                rows[t] = []
                order.append(t)
            rows[t].append((float(x), float(y)))
    return rows, order


def conflicts_at(path, t_text):
    out = []
    with open(path) as f:
        next(f)
        for line in f:
            fields = line.rstrip("\n").split(",")
            if fields[0] == t_text and fields[1] != "0" and fields[10] == "1":
                out.append(int(fields[1]) - 1)
    return out


def browser(work, size="1280,1500"):
    options = Options()
    options.binary_location = shutil.which("chromium")
    for argument in ("--headless=new", "--no-sandbox", f"--window-size={size}",
                     "--disable-dev-shm-usage", f"--user-data-dir={work}/chromium-profile"):
        options.add_argument(argument)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service(shutil.which("chromedriver")), options=options)


class Page:
    """The viewer in the browser, driven through its controls; read through the hook and pixels."""

    def __init__(self, driver, path):
        self.d = driver
        driver.get("file://" + os.path.abspath(path))
        self.wait(lambda d: d.execute_script(
            "return !!window.ptnsbViewer && window.ptnsbViewer.drawn()"))
        self.canvas = driver.find_element(By.ID, "view")

    def wait(self, condition, timeout=60):
        WebDriverWait(self.d, timeout, poll_frequency=0.02).until(condition)

    def js(self, script, *args):
        return self.d.execute_script(script, *args)

    def drawn(self):
        self.wait(lambda d: d.execute_script("return window.ptnsbViewer.drawn()"))

    def scrub(self, t):
        self.js("const s = document.getElementById('scrub'); s.value = arguments[0];"
                "s.dispatchEvent(new Event('input'));", t)
        self.drawn()

    def click(self, element_id):
        self.d.find_element(By.ID, element_id).click()
        self.drawn()

    def set_toggle(self, name, on):
        box = self.d.find_element(By.ID, "show-" + name)
        if box.is_selected() != on:
            self.click("show-" + name)

    def fit(self):
        self.click("fit")

    def project(self, x, y):
        return self.js("return window.ptnsbViewer.project(arguments[0], arguments[1]);", x, y)

    def size(self):
        return self.js("const c = document.getElementById('view'); return [c.width, c.height];")

    def pan_to_centre(self, px, py):
        """Drags canvas pixel (px, py) to the canvas's centre with the mouse."""
        w, h = self.size()
        # ActionChains' offsets are from the element's centre
        ActionChains(self.d).move_to_element_with_offset(self.canvas, int(px - w / 2), int(py - h / 2)) \
            .click_and_hold().move_by_offset(5, 5) \
            .move_to_element_with_offset(self.canvas, 0, 0).release().perform()
        self.drawn()

    def zoom_at_centre(self, scale):
        """Mouse-wheel at the canvas's centre until the view has `scale` pixels per metre: one
        turn of the size the page's zoom (a factor exp(-0.002 deltaY)) needs, then small ones."""
        for _ in range(50):
            now = self.js("return window.ptnsbViewer.scale();")
            if now >= scale:
                break
            delta = max(120, math.log(scale / now) / 0.002 + 1)
            ActionChains(self.d).scroll_from_origin(ScrollOrigin.from_element(self.canvas, 0, 0),
                                                    0, -int(delta)).perform()
            self.drawn()

    def line(self, x, y, w, h):
        """RGB of the canvas's pixels in the w x h rectangle at (x, y), row by row."""
        data = self.js("const c = document.getElementById('view').getContext('2d');"
                       "return Array.from(c.getImageData(arguments[0], arguments[1], arguments[2],"
                       "arguments[3]).data);", x, y, w, h)
        return [tuple(data[k:k + 3]) for k in range(0, len(data), 4)]

    def remember(self):
        self.js("const c = document.getElementById('view');"
                "window.__before = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;")

    def changed_pixels(self, limit=4000):
        """Pixels that differ from remember()'s, as (x, y), at most `limit` evenly chosen."""
        return self.js(
            "const c = document.getElementById('view'), w = c.width;"
            "const now = c.getContext('2d').getImageData(0, 0, w, c.height).data, was = window.__before;"
            "const all = [];"
            "for (let k = 0; k < now.length; k += 4) {"
            "  if (Math.abs(now[k] - was[k]) + Math.abs(now[k + 1] - was[k + 1]) +"
            "      Math.abs(now[k + 2] - was[k + 2]) > 24) all.push(k / 4);"
            "}"
            "const step = Math.max(1, Math.ceil(all.length / arguments[0])), out = [];"
            "for (let j = 0; j < all.length; j += step) out.push([all[j] % w, Math.floor(all[j] / w)]);"
            "return [all.length, out];", limit)

    def console_errors(self):
        return [e for e in self.d.get_log("browser") if e["level"] == "SEVERE"]


def distance(p, q):
    return math.hypot(p[0] - q[0], p[1] - q[1])


def colour_distance(a, b):
    return sum(abs(u - v) for u, v in zip(a, b))


def disc_centre(page, expected, radius_px):
    """The centre of the disc drawn around pixel `expected`, from its edges along the row and the
    column through it; None when no disc is drawn there."""
    ex, ey = round(expected[0]), round(expected[1])
    reach = int(radius_px) + 12
    row = page.line(ex - reach, ey, 2 * reach + 1, 1)
    column = page.line(ex, ey - reach, 1, 2 * reach + 1)
    inside = row[reach]
    background = (250, 250, 247)
    if colour_distance(inside, background) < 40:
        return None, inside

    def edges(pixels):
        lo = reach
        while lo > 0 and colour_distance(pixels[lo - 1], inside) < 60:
            lo -= 1
        hi = reach
        while hi < len(pixels) - 1 and colour_distance(pixels[hi + 1], inside) < 60:
            hi += 1
        return lo, hi

    left, right = edges(row)
    top, bottom = edges(column)
    centre = (ex - reach + (left + right + 1) / 2, ey - reach + (top + bottom + 1) / 2)
    return (centre, (right - left + 1, bottom - top + 1)), inside


def check_positions(page, rows, order, radii, t_text, screenshots):
    t_index = order.index(t_text)
    here = rows[t_text]
    before, after = rows[order[t_index - 1]], rows[order[t_index + 1]]
    page.scrub(float(t_text))
    check(abs(page.js("return window.ptnsbViewer.frameTime();") - float(t_text)) < 1e-9,
          f"scrubbed to t = {t_text}, the page shows t = "
          f"{page.js('return window.ptnsbViewer.frameTime();')}")
    for name in ("trails", "zones", "targets", "safety", "contacts", "deadlocks"):
        page.set_toggle(name, False)
    n = len(radii)
    for zoomed in (False, True):
        for i in range(n):
            x, y = here[i + 1]
            if zoomed or i == 0:
                page.fit()
            if zoomed:
                # one recorded step must move the disc by 5 pixels: 2.5 times the tolerance
                step = min(distance(here[i + 1], before[i + 1]), distance(here[i + 1], after[i + 1]))
                page.pan_to_centre(*page.project(x, y))
                page.zoom_at_centre(5.0 / step)
            scale = page.js("return window.ptnsbViewer.scale();")
            expected = page.project(x, y)
            radius_px = radii[i] * scale
            found, colour = disc_centre(page, expected, radius_px)
            view = "zoomed" if zoomed else "fitted"
            where = f"follower {i + 1} at t = {t_text} ({view} view, {scale:.0f} px/m)"
            if not check(found is not None,
                         f"{where}: no disc at pixel {expected[0]:.1f}, {expected[1]:.1f} "
                         f"(colour {colour})"):
                continue
            centre, size = found
            off = distance(centre, expected)
            check(off <= 2, f"{where}: drawn at {centre[0]:.1f}, {centre[1]:.1f}, trajectory.csv "
                            f"says {expected[0]:.1f}, {expected[1]:.1f}: {off:.1f} px off (> 2)")
            if radius_px >= 4:  # the projection's scale, measured in pixels, not taken from the hook
                check(abs(size[0] - 2 * radius_px) <= 3 and abs(size[1] - 2 * radius_px) <= 3,
                      f"{where}: disc {size} px across, expected {2 * radius_px:.1f}")
            if zoomed:
                moved = distance(page.project(*before[i + 1]), expected)
                check(moved > 4, f"{where}: one step moves it {moved:.1f} px only")
            if zoomed and i == 0 and screenshots:
                page.d.save_screenshot(os.path.join(screenshots, "viewer-zoomed.png"))
    page.fit()


def check_toggle(page, name, inside, expect_near, what):
    """Turning `name` on changes pixels, all of them where inside(x, y) says its layer is, and
    near each point of expect_near."""
    page.set_toggle(name, False)
    page.remember()
    page.set_toggle(name, True)
    count, pixels = page.changed_pixels()
    if not check(count > 0, f"toggle {name}: turning it on changed no pixel ({what})"):
        return
    stray = [p for p in pixels if not inside(*p)]
    check(not stray, f"toggle {name}: {len(stray)} of {len(pixels)} sampled changed pixels lie "
                     f"outside {what}, e.g. {stray[:3]}")
    for q in expect_near:
        near = any(distance(p, q) <= 12 for p in pixels)
        check(near, f"toggle {name}: nothing changed near {q[0]:.0f}, {q[1]:.0f} ({what})")
    page.remember()
    page.set_toggle(name, False)
    count_off, _ = page.changed_pixels()
    check(count_off > 0, f"toggle {name}: turning it off changed no pixel")
    print(f"toggle {name}: {count} pixels changed, all within {what}")


def correctness(ptnsb, work, screenshots):
    paper = os.path.join(work, "paper")
    run(ptnsb, "run", "paper", "--out", paper, "--force", "--no-video", "--no-figures", "-q")
    rows, order = read_trajectory(os.path.join(paper, "trajectory.csv"))
    with open(os.path.join(paper, "summary.json")) as f:
        summary = json.load(f)
    radii = summary["radii"]
    R = summary["parameters"]["R"]
    offsets = [(1, 0), (-1, 0), (0, -1), (0, 1)]  # scenes/paper.yaml

    # A copy whose files list an obstacle, a deadlock and a contact (the paper's run has none),
    # redrawn from its files by `ptnsb render --viewer`.
    events = os.path.join(work, "events")
    shutil.rmtree(events, ignore_errors=True)
    shutil.copytree(paper, events)
    os.remove(os.path.join(events, "viewer.html"))
    obstacle = ((4.0, 2.0), 0.6)
    # and whose follower 4 has a name that would close the page's <script> if it were not escaped
    hostile = "</script><script>window.ptnsbPwned = 1</script><!--"
    with open(os.path.join(events, "scene.yaml")) as f:
        scene = f.read()
    check("- {name: 4," in scene and "[3, 4]]" in scene, "scene.yaml does not name follower 4 "
          "as expected")
    scene = scene.replace("- {name: 4,", '- {name: "' + hostile + '",', 1)
    scene = scene.replace("[3, 4]]", '[3, "' + hostile + '"]]', 1)
    with open(os.path.join(events, "scene.yaml"), "w") as f:
        f.write(scene)
    with open(os.path.join(events, "scene.yaml"), "a") as f:
        f.write(f"obstacles:\n  - {{type: circle, center: [{obstacle[0][0]}, {obstacle[0][1]}], "
                f"radius: {obstacle[1]}}}\n")
    contact = (2.0, rows["2"][1], rows["2"][2])  # t = 2, between followers 1 and 2
    contact_point = ((contact[1][0] + contact[2][0]) / 2, (contact[1][1] + contact[2][1]) / 2)
    with open(os.path.join(events, "contacts.csv"), "a") as f:
        f.write(f"2000,2,1,2,1,2,{contact_point[0]},{contact_point[1]}\n")
    summary["deadlocks"] = [{"follower": "3", "t": 1.5}]
    summary["deadlock_events"] = 1
    with open(os.path.join(events, "summary.json"), "w") as f:
        json.dump(summary, f)
    run(ptnsb, "render", events, "--viewer", "-q")

    driver = browser(work)
    try:
        page = Page(driver, os.path.join(paper, "viewer.html"))
        n = page.js("return window.ptnsbViewer.followerCount;")
        check(n == 4, f"the page has {n} followers, expected 4")
        check(page.js("return window.ptnsbViewer.frameCount;") == len(order),
              "the page keeps fewer frames than trajectory.csv's samples")
        page.scrub(3)
        if screenshots:
            page.d.save_screenshot(os.path.join(screenshots, "viewer.png"))
        check_positions(page, rows, order, radii, "3", screenshots)

        check(page.js("return window.ptnsbViewer.selected();") == -1,
              "a drag selected a follower (only a click should)")
        # Toggles, in the fitted view at t = 3 (safety activity at t0, where followers 1 and 2
        # start within R of each other).
        page.scrub(3)
        scale = page.js("return window.ptnsbViewer.scale();")
        here = rows["3"]
        centres = [page.project(*here[i + 1]) for i in range(n)]
        leader = here[0]
        targets = [page.project(leader[0] + dx, leader[1] + dy) for dx, dy in offsets]
        trail = page.js("return arguments[0].map(p => window.ptnsbViewer.project(p[0], p[1]));",
                        [rows[t][i + 1] for t in order[:order.index("3") + 1] for i in range(n)])
        check_toggle(page, "targets",
                     lambda x, y: any(distance((x, y), q) <= 11 for q in targets), targets,
                     "a cross at p_L + delta_i")
        check_toggle(page, "zones",
                     lambda x, y: any(abs(distance((x, y), c) - R * scale) <= 3 for c in centres),
                     [(c[0] + R * scale, c[1]) for c in centres], "the circle of radius R")
        trail = numpy.array(trail)
        check_toggle(page, "trails",
                     lambda x, y: numpy.min(numpy.hypot(trail[:, 0] - x, trail[:, 1] - y)) <= 3,
                     [page.project(*rows["1.5"][i + 1]) for i in range(n)],
                     "the followers' paths from t0 to t")
        page.scrub(0)
        conflicted = conflicts_at(os.path.join(paper, "trajectory.csv"), "0")
        check(len(conflicted) >= 2, f"followers in conflict at t0: {conflicted}, expected 2 or more")
        zero = [page.project(*rows["0"][i + 1]) for i in conflicted]
        check_toggle(page, "safety",
                     lambda x, y: any(distance((x, y), c) <= R * scale + 3 for c in zero), zero,
                     "the R zones of followers whose avoidance is active")
        errors = page.console_errors()
        check(not errors, f"console errors: {errors}")

        page = Page(driver, os.path.join(events, "viewer.html"))
        check(page.js("return window.ptnsbPwned === undefined;"), "a follower's name ran code")
        check(hostile in page.js("return window.ptnsbViewer.describe(3);"),
              "follower 4's name is not shown as it is")
        page.scrub(6)
        obstacle_px = page.project(*obstacle[0])
        obstacle_r = obstacle[1] * page.js("return window.ptnsbViewer.scale();")
        check_toggle(page, "obstacles",
                     lambda x, y: distance((x, y), obstacle_px) <= obstacle_r + 2, [obstacle_px],
                     "the obstacle's disc")
        deadlock = page.project(*rows["1.5"][3])
        check_toggle(page, "deadlocks", lambda x, y: distance((x, y), deadlock) <= 12, [deadlock],
                     "a marker at follower 3's position at t = 1.5")
        contact_px = page.project(*contact_point)
        check_toggle(page, "contacts", lambda x, y: distance((x, y), contact_px) <= 11,
                     [contact_px], "a cross at the contact point")
        # a contact at t = 2 is not drawn before it happened
        page.scrub(1)
        page.remember()
        page.set_toggle("contacts", True)
        count, _ = page.changed_pixels()
        check(count == 0, f"a contact at t = 2 is drawn at t = 1 ({count} pixels)")
        if screenshots:
            page.scrub(6)
            for name in ("zones", "safety", "deadlocks", "contacts", "obstacles", "trails"):
                page.set_toggle(name, True)
            page.d.save_screenshot(os.path.join(screenshots, "viewer-events.png"))
        errors = page.console_errors()
        check(not errors, f"console errors: {errors}")
        page = Page(driver, os.path.join(paper, "viewer.html"))
        check_plot_text(page, "paper")
        pictures(ptnsb, work, driver)
        network_links(ptnsb, work, driver)
        planned_way(ptnsb, work, driver)
    finally:
        driver.quit()


def segment_distance(p, a, b):
    """Distance from p to the segment a-b, in pixels."""
    ax, ay = b[0] - a[0], b[1] - a[1]
    length2 = ax * ax + ay * ay
    u = 0 if length2 == 0 else max(0, min(1, ((p[0] - a[0]) * ax + (p[1] - a[1]) * ay) / length2))
    return distance(p, (a[0] + u * ax, a[1] + u * ay))


def network_links(ptnsb, work, driver):
    """paper-lossy's links at a time when bursts have left some value old: the links toggle
    draws every link, sender to receiver, and nothing else; hovering a follower lists what it
    holds of each sender with received.csv's age, old ones marked stale."""
    lossy = os.path.join(work, "lossy")
    run(ptnsb, "run", "paper-lossy", "--out", lossy, "--force", "--every", "1", "--no-video",
        "--no-figures", "-q")
    rows, order = read_trajectory(os.path.join(lossy, "trajectory.csv"))
    names = {"L": 0, "1": 1, "2": 2, "3": 3, "4": 4}  # agent numbers of trajectory.csv
    received = {}
    with open(os.path.join(lossy, "received.csv")) as f:
        check(next(f).strip() == "t,sender,receiver,age", "received.csv's header")
        for line in f:
            t, sender, receiver, age = line.strip().split(",")
            received.setdefault(t, []).append((sender, receiver, float(age)))
    # A fixed delay of 0 (fresh: age 0): a time with a stale link and a fresh one, after t = 1.
    when = next((t for t in order if float(t) > 1 and any(a > 0 for *_, a in received[t]) and
                 any(a == 0 for *_, a in received[t])), None)
    if not check(when is not None, "paper-lossy never holds an old value beside a fresh one"):
        return
    page = Page(driver, os.path.join(lossy, "viewer.html"))
    check(page.js("return window.ptnsbViewer.linkCount;") == 4, "the page has not 4 links")
    page.scrub(float(when))
    check(page.js("return window.ptnsbViewer.frameTime();") == float(when),
          f"the page shows t = {page.js('return window.ptnsbViewer.frameTime();')}, not {when}")
    ends = [(page.project(*rows[when][names[s]]), page.project(*rows[when][names[r]]))
            for s, r, _ in received[when]]
    middles = [((a[0] + b[0]) / 2, (a[1] + b[1]) / 2) for a, b in ends]
    check_toggle(page, "links",
                 lambda x, y: any(segment_distance((x, y), a, b) <= 3 for a, b in ends), middles,
                 "the segments from each link's sender to its receiver")
    for sender, receiver, age in received[when]:
        text = page.js("return window.ptnsbViewer.describe(arguments[0]);", names[receiver] - 1)
        line = ("leader" if sender == "L" else sender) + f" {age:.3f} s" + (" (stale)" if age > 0 else "")
        check(re.search("^  " + re.escape(line) + "$", text, re.M) is not None,
              f"follower {receiver}'s description lacks '{line}' at t = {when}: {text!r}")
    print(f"links: 4 links drawn at t = {when}, ages {[a for *_, a in received[when]]} listed")
    errors = page.console_errors()
    check(not errors, f"console errors: {errors}")


def planned_way(ptnsb, work, driver):
    """room-door, where the way-finding layer steers the followers round the room's wall to its
    door: a follower selected with a click has its way of ways.csv in the hook and drawn, dashed
    from it through each corner ahead; one that (7) steers straight has none."""
    room = os.path.join(work, "room")
    run(ptnsb, "run", "room-door", "--out", room, "--force", "--duration", "4", "--no-video",
        "--no-figures", "-q")
    rows, order = read_trajectory(os.path.join(room, "trajectory.csv"))
    ways = {}
    with open(os.path.join(room, "ways.csv")) as f:
        check(next(f).strip() == "t,agent,corner,x,y", "ways.csv's header")
        for line in f:
            t, agent, corner, x, y = line.strip().split(",")
            ways.setdefault(t, {}).setdefault(int(agent), []).append((float(x), float(y)))
    when = next((t for t in order if float(t) >= 1 and t in ways and
                 any(len(w) >= 2 for w in ways[t].values())), None)
    if not check(when is not None, "room-door steers no follower along a way of 2 corners"):
        return
    agent = next(a for a, w in ways[when].items() if len(w) >= 2)
    page = Page(driver, os.path.join(room, "viewer.html"))
    page.scrub(float(when))
    n = page.js("return window.ptnsbViewer.followerCount;")
    for i in range(n):
        got = [tuple(p) for p in page.js("return window.ptnsbViewer.way(arguments[0]);", i)]
        want = [(float(numpy.float32(x)), float(numpy.float32(y)))  # the page's float32
                for x, y in ways[when].get(i + 1, [])]
        check(got == want, f"follower {i + 1}'s way at t = {when} is {got}, ways.csv has {want}")
    page.remember()
    x, y = page.project(*rows[when][agent])
    w, h = page.size()
    ActionChains(page.d).move_to_element_with_offset(page.canvas, int(x - w / 2), int(y - h / 2)) \
        .click().perform()
    page.drawn()
    check(page.js("return window.ptnsbViewer.selected();") == agent - 1,
          f"a click on follower {agent} did not select it")
    count, pixels = page.changed_pixels(20000)
    corners = [page.project(*c) for c in ways[when][agent]]
    legs = list(zip([(x, y)] + corners[:-1], corners))
    for a, b in legs:
        middle = ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)
        check(any(distance(p, middle) <= 4 for p in pixels),
              f"nothing drawn near the middle {middle} of the way's leg {a} -> {b}")
    text = page.js("return window.ptnsbViewer.info();")
    check(f"way: {len(corners)} corner" in text, f"the info box does not give the way: {text!r}")
    print(f"way: follower {agent} at t = {when}, {len(corners)} corners drawn and listed")
    errors = page.console_errors()
    check(not errors, f"console errors: {errors}")


def frames_palette():
    """kFollowerPalette of include/ptnsb/render/palette.hpp, as (r, g, b) tuples."""
    header = os.path.join(os.path.dirname(__file__), "..", "..", "include", "ptnsb", "render",
                          "palette.hpp")
    with open(header) as f:
        text = f.read()
    block = text[text.index("kFollowerPalette{{"):]
    block = block[:block.index("}};")]
    return [tuple(int(v) for v in m) for m in
            re.findall(r"\{(\d+), (\d+), (\d+), 255\}", block)]


def hex_rgb(text):
    return tuple(int(text[k:k + 2], 16) for k in (1, 3, 5))


def boxes_overlap(a, b):
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def check_plot_text(page, what):
    """No curve of the plot reaches its caption; no two prescribed-time labels overlap, and each
    stays inside the canvas."""
    layout = page.js("return window.ptnsbViewer.plotLayout();")
    caption = layout["caption"]
    check(caption[3] < layout["curveTop"], f"{what}: the plot's curves reach y = "
          f"{layout['curveTop']:.1f} px, over the caption (down to {caption[3]:.1f} px)")
    labels = layout["labels"]
    width = page.js("return document.getElementById('plot').width;")
    height = page.js("return document.getElementById('plot').height;")
    for k, a in enumerate(labels):
        box = a["box"]
        check(0 <= box[0] and box[2] <= width and 0 <= box[1] and box[3] <= height,
              f"{what}: label {a['text']} at {box} leaves the plot's {width} x {height} canvas")
        check(not boxes_overlap(box, caption), f"{what}: label {a['text']} overlaps the caption")
        for b in labels[k + 1:]:
            check(not boxes_overlap(box, b["box"]),
                  f"{what}: labels {a['text']} {box} and {b['text']} {b['box']} overlap")
    print(f"{what}: caption clear of the curves, labels {[a['text'] for a in labels]} apart")


def pictures(ptnsb, work, driver):
    doorway = os.path.join(work, "doorway-touching")
    run(ptnsb, "run", "doorway", "--out", doorway, "--force", "--no-video", "--no-figures", "-q",
        "--set", "avoidance=false", "--set", "safety=false")
    with open(os.path.join(doorway, "summary.json")) as f:
        summary = json.load(f)
    pairs, walls = summary["contacts"], summary["obstacle_contacts"]
    check(pairs > 0 and walls > 0, f"the doorway without avoidance: {pairs} contacts between "
          f"followers and {walls} with obstacles, expected some of each")
    page = Page(driver, os.path.join(doorway, "viewer.html"))
    page.scrub(summary["final_time"])
    info = page.js("return window.ptnsbViewer.info();")
    for line in (f"contacts between followers {pairs}", f"contacts with obstacles {walls}"):
        check(line in info.split("\n"), f"doorway: the info box does not say '{line}':\n{info}")
    marks = page.js("return window.ptnsbViewer.contactMarks();")
    check(marks == {"followers": pairs, "obstacles": walls},
          f"doorway: {marks} contact marks drawn, summary.json has {pairs} between followers and "
          f"{walls} with obstacles")
    check_plot_text(page, "doorway")
    # in a narrow window the prescribed times' lines stand about 25 px apart (T = 1 s of 16 s)
    size = driver.get_window_size()
    driver.set_window_size(480, size["height"])
    page.wait(lambda d: d.execute_script("return document.getElementById('plot').width <= 480 && "
                                         "window.ptnsbViewer.drawn()"))
    check_plot_text(page, "doorway, 480 px wide")
    driver.set_window_size(size["width"], size["height"])
    page.wait(lambda d: d.execute_script("return document.getElementById('plot').width > 480 && "
                                         "window.ptnsbViewer.drawn()"))
    check(not page.console_errors(), f"console errors: {page.console_errors()}")

    arena = os.path.join(work, "robotarium-arena")
    run(ptnsb, "run", "robotarium-arena", "--out", arena, "--force", "--no-video", "--no-figures",
        "-q")
    palette = frames_palette()
    check(len(palette) == 20, f"palette.hpp: {len(palette)} colours read, expected 20")
    page = Page(driver, os.path.join(arena, "viewer.html"))
    n = page.js("return window.ptnsbViewer.followerCount;")
    page.scrub(page.js("return window.ptnsbViewer.frameTime();") + 1e6)  # the last frame
    for name in ("trails", "zones", "targets", "safety", "contacts", "deadlocks"):
        page.set_toggle(name, False)
    scale = page.js("return window.ptnsbViewer.scale();")
    swatches = page.js(
        "return Array.from(document.querySelectorAll('#legend-followers [data-follower]')).map(e => {"
        "  const c = e.querySelector('canvas'), d = c.getContext('2d').getImageData(c.width / 2,"
        "    c.height / 2, 1, 1).data;"
        "  return [+e.dataset.follower, e.dataset.colour, [d[0], d[1], d[2]], e.textContent]; });")
    check(sorted(s[0] for s in swatches) == list(range(n)),
          f"the legend lists followers {[s[0] for s in swatches]}, expected 0..{n - 1}")
    radius = 0.055
    for i in range(n):
        want = palette[i]
        hook = hex_rgb(page.js("return window.ptnsbViewer.colour(arguments[0]);", i))
        check(hook == want, f"follower {i + 1}: the viewer's colour {hook}, the frames' {want}")
        # the disc's pixel half-way to its rim, across the heading (clear of the nose and dot)
        bx, by = page.js("return window.ptnsbViewer.body(arguments[0]);", i)
        h = page.js("return window.ptnsbViewer.heading(arguments[0]);", i)
        x, y = page.project(bx - 0.5 * radius * math.sin(h), by + 0.5 * radius * math.cos(h))
        pixel = page.line(round(x), round(y), 1, 1)[0]
        check(colour_distance(pixel, want) <= 6,
              f"follower {i + 1}: its disc is drawn in {pixel}, the frames' colour is {want} "
              f"({scale:.0f} px/m)")
    for follower, colour, pixel, label in swatches:
        check(hex_rgb(colour) == palette[follower] and colour_distance(pixel, palette[follower]) <= 6,
              f"legend '{label}': swatch {colour}, pixel {pixel}, the frames' colour is "
              f"{palette[follower]}")
    legend = page.js("return document.getElementById('legend').innerText;")
    for mark in ("leader", "target", "R zone", "avoidance active", "obstacle", "deadlock",
                 "contact of two followers", "contact with an obstacle"):
        check(mark in legend, f"robotarium-arena: the legend has no '{mark}':\n{legend}")
    check(page.js("return document.getElementById('legend').offsetWidth > 0;"),
          "the legend is not shown")
    check_plot_text(page, "robotarium-arena")
    check(not page.console_errors(), f"console errors: {page.console_errors()}")
    print(f"pictures: {pairs} + {walls} contacts said apart; {n} follower colours as the frames'")


def frame_rate(ptnsb, work, screenshots, scene):
    swarm = os.path.join(work, "swarm-10k")
    run(ptnsb, "run", scene, "--out", swarm, "--force", "--duration", "0.5", "--no-video",
        "--no-figures", "-q")
    driver = browser(work)
    try:
        page = Page(driver, os.path.join(swarm, "viewer.html"))
        n = page.js("return window.ptnsbViewer.followerCount;")
        check(n == 10000, f"the page has {n} followers, expected 10000")
        page.click("loop")
        page.click("play")
        frames = 150
        page.wait(lambda d: len(d.execute_script(
            "return window.ptnsbViewer.frameStats().intervals;")) >= frames)
        stats = page.js("return window.ptnsbViewer.frameStats();")
        intervals = sorted(stats["intervals"][:frames])
        draws = sorted(stats["drawMs"])
        median = intervals[len(intervals) // 2]
        mean = sum(intervals) / len(intervals)
        print(f"10000 followers: {1000 / median:.1f} fps (median of {len(intervals)} "
              f"requestAnimationFrame intervals, {median:.1f} ms; mean {mean:.1f} ms); draw() "
              f"median {draws[len(draws) // 2]:.1f} ms, max {draws[-1]:.1f} ms")
        check(median <= 1000 / 30, f"10000 followers drawn at {1000 / median:.1f} fps, below 30")
        if screenshots:
            page.d.save_screenshot(os.path.join(screenshots, "viewer-10k.png"))
        errors = page.console_errors()
        check(not errors, f"console errors: {errors}")
    finally:
        driver.quit()


def main():
    if len(sys.argv) < 4 or sys.argv[1] not in ("correctness", "frame-rate"):
        sys.exit(__doc__)
    mode, ptnsb, work = sys.argv[1:4]
    screenshots = sys.argv[4] if len(sys.argv) > 4 else ""
    os.makedirs(work, exist_ok=True)
    if mode == "correctness":
        correctness(ptnsb, work, screenshots)
    else:
        scene = os.path.join(os.path.dirname(__file__), "..", "..", "scenes", "swarm-10k.yaml")
        frame_rate(ptnsb, work, screenshots, scene)
    if failures:
        sys.exit(f"FAIL: {len(failures)} check(s) failed")
    print("viewer: all checks passed")


if __name__ == "__main__":
    main()
