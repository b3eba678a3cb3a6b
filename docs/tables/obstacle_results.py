#!/usr/bin/env python3
"""README.md, "Obstacles": the obstacle scenes as shipped (and with the flags in the first
column), Box2D's contacts of followers with each other and with obstacles, the time to re-form
after the obstacles and the deadlock rule's events."""
import sys

from doctable import Cell, Row, field, formation_time, main, sig

HEADER = ["scene (`scenes/*.yaml`)", "followers", "obstacles", "contacts", "obstacle contacts",
          "time to re-form (s)", "deadlock events"]


def formed(s):
    return formation_time(s, away="followers")


def obstacle_cells():
    """The columns this table shares with docs/obstacles.md's (obstacle_scenes.py)."""
    return [field("followers", str), field("obstacle_count", str), field("contacts", str),
            field("obstacle_contacts", str), Cell(formed), field("deadlock_events", str)]


def row(label, scene, overrides=(), options=(), cheap=True):
    return Row([label], scene, overrides, obstacle_cells(), options, cheap)


# The doorway and corridor runs, which docs/obstacles.md's table (obstacle_scenes.py) shows too:
# (label, scene, overrides, options, cheap).
DOORWAY_AND_CORRIDOR = [
    ("doorway", "doorway", [], [], True),
    ("doorway, `--dt 1e-2`", "doorway", [], ["--dt", "1e-2"], True),
    ("doorway, `--dt 1e-4`", "doorway", [], ["--dt", "1e-4"], False),
    ("doorway, `--set avoidance=false --set safety=false`", "doorway",
     ["avoidance=false", "safety=false"], [], True),
    ("corridor", "corridor", [], [], True),
]

ROWS = [row(*r) for r in DOORWAY_AND_CORRIDOR] + [
    row("pillars-1k (R = 0.25, 90 s)", "pillars-1k", cheap=False),
    row("pillars-1k, `--set R=0.5 --set duration=30`", "pillars-1k", ["R=0.5", "duration=30"],
        cheap=False),
]

if __name__ == "__main__":
    sys.exit(main("obstacle_results", "README.md", HEADER, ROWS))
