#!/usr/bin/env python3
"""README.md, "Formations that change shape": the doorway with a fixed diamond against the
doorway-squeeze, whose diamond becomes a column for the wall and a diamond again, as shipped."""
import sys

from doctable import Cell, Row, field, formation_time, main

HEADER = ["scene", "time to formation (s)", "deadlock events", "contacts", "obstacle contacts"]


def formed(s):
    return formation_time(s)


ROWS = [Row([scene], scene, [], [Cell(formed), field("deadlock_events", str),
                                 field("contacts", str), field("obstacle_contacts", str)])
        for scene in ("doorway", "doorway-squeeze")]

if __name__ == "__main__":
    sys.exit(main("squeeze_results", "README.md", HEADER, ROWS))
