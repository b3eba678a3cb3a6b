#!/usr/bin/env python3
"""README.md, "Baselines": each cell is one run of the scene as shipped under one controller
(`--set controller=...`, `--threads 1`): Box2D contacts (followers / obstacles), the closest
approach over r_i + r_j, the time to formation, deadlock events, and the cost per follower-step
(a wall time under load, not compared by the test). doorway and corridor take seconds (the
ctest docs.tables re-runs them); the crowds, pillars-1k and swarm-10k are long rows (up to two
minutes a cell). The CBF-QP among the pillars of pillars-1k takes longer than ten minutes: its
cell is not run but points to the table by hand below this one."""
import sys

from doctable import Cell, NotRun, Row, cost_per_follower_step, main

HEADER = ["scene", "paper + safety layer", "ORCA", "CBF-QP"]
SCENES = [("crowd-antipodal", 16), ("crowd-crossing", 32), ("crowd-permutation", 100),
          ("doorway", 4), ("corridor", 4), ("pillars-1k", 1000), ("swarm-10k", 10000)]
# The one run too long to repeat (docs/tables/README.md, the tables by hand).
NOT_RUN = {("pillars-1k", "cbf"): "not re-run: below"}


def summary_cell(s):
    t = s.get("time_to_formation")
    return "%d / %d, %.2f, %s, %d, %s us" % (
        s["contacts"], s["obstacle_contacts"], s["min_distance"] / 0.2,
        "not formed" if t is None else "%.4g s" % t, s["deadlock_events"],
        cost_per_follower_step(s))


def cell(scene, controller):
    if (scene, controller) in NOT_RUN:
        return NotRun(NOT_RUN[(scene, controller)])
    return Cell(summary_cell, mask=r", [0-9.e+-]+ us$", overrides=["controller=" + controller])


ROWS = [Row(["%s (%d)" % (scene, n)], scene, [],
            [cell(scene, c) for c in ("paper", "orca", "cbf")], ["--threads", "1"],
            cheap=scene in ("doorway", "corridor"))
        for scene, n in SCENES]

if __name__ == "__main__":
    sys.exit(main("baseline_summary", "README.md", HEADER, ROWS))
