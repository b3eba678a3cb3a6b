#!/usr/bin/env python3
"""docs/obstacles.md, "Scenes and measurements": the doorway and the corridor as shipped (and with
the flags in the first column), one run each with `--threads 1`: Box2D's contacts, the time to
re-form, the deadlock rule's events and what it left unresolved, the controller's closest approach
to an obstacle and the safety layer's infeasible follower-samples."""
import sys

from doctable import Row, field, main
from obstacle_results import DOORWAY_AND_CORRIDOR, obstacle_cells

HEADER = ["scene", "followers", "obstacles", "contacts", "obstacle contacts",
          "time to re-form (s)", "deadlock events", "unresolved", "min obstacle clearance (m)",
          "infeasible steps"]


def row(label, scene, overrides=(), options=(), cheap=True):
    return Row([label], scene, overrides, obstacle_cells() + [
        field("unresolved_deadlock_followers", str),
        field("min_obstacle_clearance", lambda x: "%.3g" % x),
        field("safety_infeasible_samples", str)], list(options) + ["--threads", "1"], cheap)

ROWS = [row(*r) for r in DOORWAY_AND_CORRIDOR]

if __name__ == "__main__":
    sys.exit(main("obstacle_scenes", "docs/obstacles.md", HEADER, ROWS))
