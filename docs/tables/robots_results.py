#!/usr/bin/env python3
"""docs/robots.md, "Measured" (README.md's "Robots that turn" has the same rows,
robots_summary.py): each robot scene as shipped and with `--set robot=point` (the same speed
limit), and swarm-10k for 2 s as point, unicycle and diff_drive robots, with `--threads 1`. The
model column is a label (what the scene or the flags make the followers). The cost is the loop's
wall time per follower-step, the median of 5 runs (3 for swarm-10k), beside the point row's of
the same scene (a timing: written, not compared). Each row's run must also have Box2D clip no
move and no turn and the wheel limit hold at every step (the runs are deterministic): the script
fails loudly otherwise, as the prose beside the tables says they did."""
import json
import os
import statistics
import subprocess
import sys
import tempfile

from doctable import Cell, PROGRAM, Row, formation_time, main, run

HEADER = ["scene", "model", "contacts (followers / obstacles)", "time to formation",
          "max wheel speed used (limit)", "max turn rate", "infeasible samples",
          "cost per follower-step (vs point)"]


def contacts(s):
    for key in ("clipped_steps", "clipped_turn_steps", "wheel_limit_exceeded_samples"):
        if s[key] != 0:
            raise RuntimeError("%s: %s is %d, the prose beside the table says 0" % (
                s["command_line"], key, s[key]))
    return "%d / %d" % (s["contacts"], s["obstacle_contacts"])


def formed(s):
    return formation_time(s, "s")


def wheels(s):
    if s["parameters"]["robot"] != "diff_drive":
        return "-"
    return "%.3f m/s (%g m/s)" % (s["max_wheel_speed_used"], s["parameters"]["max_wheel_speed"])


def turn_rate(s):
    return "-" if s["parameters"]["robot"] == "point" else "%#.3g rad/s" % s["max_angular_speed"]


def ns_per_follower_step(s):
    return 1e9 * s["wall_seconds"] / (s["followers"] * s["steps"])


_medians = {}


def median_cost(row):
    """The median over `row.repeats` runs of the row (the first is doctable's, whose summary gave
    the other cells) of the loop's wall time per follower-step, in ns: one run of a few
    milliseconds says little about the cost on a shared machine."""
    key = tuple(row.command())
    if key not in _medians:
        costs = [ns_per_follower_step(run(row))]
        for _ in range(row.repeats - 1):
            with tempfile.TemporaryDirectory(prefix="ptnsb-table-") as out:
                subprocess.run([PROGRAM] + row.command()[1:] + [
                    "--out", out, "--force", "--no-video", "--no-figures", "--no-viewer",
                    "--no-trajectory", "--quiet"], stdout=subprocess.DEVNULL,
                    stderr=subprocess.DEVNULL, check=True)
                with open(os.path.join(out, "summary.json")) as f:
                    costs.append(ns_per_follower_step(json.load(f)))
        _medians[key] = statistics.median(costs)
    return _medians[key]


def cost(row, point_row):
    if point_row is None:
        return lambda s: "%.0f ns" % median_cost(row)
    return lambda s: "%.0f ns (%.2fx)" % (median_cost(row),
                                          median_cost(row) / median_cost(point_row))


def row(label, scene, model, overrides, point_row=None, cheap=True):
    """`point_row`: the same scene's point robots, whose cost this row's is compared with."""
    r = Row([label, model], scene, overrides, [
        Cell(contacts), Cell(formed), Cell(wheels), Cell(turn_rate),
        Cell(lambda s: str(s["safety_infeasible_samples"]))], ["--threads", "1"], cheap)
    r.repeats = 5 if cheap else 3
    r.cells.append(Cell(cost(r, point_row), timing=True))
    return r


def pair(scene, n, model, point_label):
    label = "%s (%d)" % (scene, n)
    point = row(label, scene, point_label, ["robot=point"])
    return [row(label, scene, model, [], point), point]


# swarm-10k runs 2 s of its 10000 followers (seconds each: the `long` label's).
SWARM = ["duration=2", "wheel_base=0.1", "max_wheel_speed=4"]
SWARM_LABEL = ("swarm-10k (10000), 2 s (`--set duration=2 --set wheel_base=0.1 "
               "--set max_wheel_speed=4`)")
swarm_point = row(SWARM_LABEL, "swarm-10k", "point (`--set robot=point`)",
                  ["robot=point"] + SWARM, cheap=False)

ROWS = pair("paper-unicycle", 4, "unicycle, l = 0.1 m", "point (`--set robot=point`)") + pair(
    "crowd-antipodal-diff-drive", 16, "diff_drive, l = 0.05 m, b = 0.1 m",
    "point (`--set robot=point`), max_speed 1 m/s") + pair(
    "robotarium-arena", 20, "diff_drive, l = 0.05 m, b = 0.105 m",
    "point (`--set robot=point`), max_speed 0.2 m/s") + [
    row(SWARM_LABEL, "swarm-10k", "unicycle, l = 0.05 m (`--set robot=unicycle`)",
        ["robot=unicycle"] + SWARM, swarm_point, cheap=False),
    row(SWARM_LABEL, "swarm-10k", "diff_drive, b = 0.1 m, 4 m/s wheels (`--set robot=diff_drive`)",
        ["robot=diff_drive"] + SWARM, swarm_point, cheap=False),
    swarm_point]

if __name__ == "__main__":
    sys.exit(main("robots_results", "docs/robots.md", HEADER, ROWS))
