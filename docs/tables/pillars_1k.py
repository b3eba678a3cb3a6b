#!/usr/bin/env python3
"""docs/obstacles.md, "pillars-1k": `scenes/pillars-1k.yaml` (1000 followers, 200 pillars) as
shipped (R = 0.25, 90 s) and with R = 0.5 over 30 s (as it shipped before), each with the program
as it is (the deadlock rule's motion test, the liveness rule, `sign_mode: implicit`) and without
the liveness rule and the implicit sign() (`--set liveness=false --set sign_mode=sign`); one run
each with `--threads 1`, read from summary.json. A run takes 20 s to a minute: long rows."""
import sys

from doctable import Row, field, main
from obstacle_results import obstacle_cells

HEADER = ["pillars-1k", "contacts", "obstacle contacts", "time to re-form (s)", "deadlock events",
          "unresolved", "min obstacle clearance (m)", "infeasible steps"]
BEFORE = ["liveness=false", "sign_mode=sign"]


def row(label, overrides):
    # obstacle_cells() without its followers and obstacle count, which the label gives.
    return Row([label], "pillars-1k", overrides, obstacle_cells()[2:] + [
        field("unresolved_deadlock_followers", str),
        field("min_obstacle_clearance", lambda x: "%.3g" % x),
        field("safety_infeasible_samples", str)], ["--threads", "1"], cheap=False)


ROWS = [
    row("as shipped (R = 0.25, 90 s)", []),
    row("`--set liveness=false --set sign_mode=sign`", BEFORE),
    row("`--set R=0.5 --set duration=30`", ["R=0.5", "duration=30"]),
    row("`--set R=0.5 --set duration=30 --set liveness=false --set sign_mode=sign`",
        ["R=0.5", "duration=30"] + BEFORE),
]

if __name__ == "__main__":
    sys.exit(main("pillars_1k", "docs/obstacles.md", HEADER, ROWS))
