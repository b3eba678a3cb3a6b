#!/usr/bin/env python3
"""docs/liveness.md, "Every obstacle scene": every shipped scene with obstacles, as shipped and,
where it is shipped with another R or speed limit, with `--set R=0.5 --set max_speed=1` too (the
paper's R and the liveness benchmarks' limit), one run each with `--threads 1`: the time to
formation, its bound among the obstacles (`formation_lower_bound`: the geodesic from each start,
and no earlier than the last sample at which a target lies where no body can be within the
tolerance of it), the efficiency (the one over the other), the deadlock rule's events, Box2D's
contacts (followers / obstacles) and the loop's wall time per follower-step (a timing: written, not
compared). aisle-grid also with `--set wayfinding=false`, the layer off. pillars-1k's leader
moves at 1.5 m/s, so it is run at R = 0.5 with its own limit of 3 m/s, as in the table "Measured";
its rows (1000 followers, 90 s) are `long`."""
import sys

from doctable import Cell, Row, cost_per_follower_step, field, formation_time, main

HEADER = ["scene", "followers", "obstacles", "time to formation (s)", "geodesic bound (s)",
          "efficiency", "deadlock events", "contacts (followers / obstacles)",
          "cost per follower-step (us)"]

AIM = ["R=0.5", "max_speed=1"]


def row(scene, overrides=(), cheap=True):
    flags = " ".join("--set " + o for o in overrides)
    return Row(["`%s%s`" % (scene, " " + flags if flags else "")], scene, overrides, [
        field("followers", str), field("obstacle_count", str),
        Cell(lambda s: formation_time(s, away="count")),
        Cell(lambda s: "-" if s.get("formation_lower_bound") is None else
             "%.4g" % s["formation_lower_bound"]),
        Cell(lambda s: "-" if s.get("efficiency") is None else "%.2f" % s["efficiency"]),
        field("deadlock_events", str),
        Cell(lambda s: "%d / %d" % (s["contacts"], s["obstacle_contacts"])),
        Cell(cost_per_follower_step, timing=True)], ["--threads", "1"], cheap)


ROWS = [
    row("aisle-grid"),
    row("aisle-grid", ["wayfinding=false"]),
    row("corridor"),
    row("corridor", AIM),
    row("corridor-single-file"),
    row("doorway"),
    row("doorway", AIM),
    row("doorway-narrow"),
    row("doorway-squeeze"),
    row("doorway-squeeze", AIM),
    row("pillars-gaps"),
    row("robotarium-arena"),
    row("robotarium-arena", AIM),
    row("room-door"),
    row("serpentine"),
    row("u-trap"),
    row("pillars-1k", cheap=False),
    row("pillars-1k", ["R=0.5"], cheap=False),  # its leader is faster than 1 m/s
]

if __name__ == "__main__":
    sys.exit(main("obstacle_efficiency", "docs/liveness.md", HEADER, ROWS))
