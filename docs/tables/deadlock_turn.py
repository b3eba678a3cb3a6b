#!/usr/bin/env python3
"""docs/safety.md, "The deadlock rule", the turn's angle: `--set parameters.deadlock_turn=` pi / 2
(90 degrees) against the default 2 rad (115 degrees), on the layer without the liveness rule
(`--set liveness=false`, as the rest of that page): the antipodal swaps of the crowd tests at
dt = 1e-2 (antipodal_swaps.py's runs: radii in [0.05, 0.15], neighbours 0.6 m apart), the shipped
crossing and permutation (15 s), and swarm-1k (4 s; its share of followers within tolerance at
t0 + 3T). A cell is the time to formation, or the followers still away at the end."""
import math
import sys

from antipodal_swaps import duration, overrides
from doctable import Cell, Row, main

NINETY = ["parameters.deadlock_turn=%r" % (math.pi / 2)]
HEADER = ["scene (`--set liveness=false --set sign_mode=sign`)", "duration (s)",
          "90 degrees (`--set %s`)" % NINETY[0], "115 degrees (default: 2 rad)"]


def formed(s):
    if s["time_to_formation"] is not None:
        return "%.3g s" % s["time_to_formation"]
    return "%d of %d still away" % (s["followers_away_final"], s["followers"])


def at_prescribed_time(s):
    return "%.1f %% formed" % (100 * s["converged_fraction_at_prescribed_time"])


def row(label, seconds, scene, flags, value=formed):
    return Row([label, seconds], scene, flags + ["liveness=false", "sign_mode=sign"],
               [Cell(value, overrides=NINETY), Cell(value)])


def swap(n):
    return row("antipodal N = %d (`crowd-antipodal`, as antipodal_swaps.py's row N = %d, "
               "dt = 0.01)" % (n, n), "%.1f" % duration(n), "crowd-antipodal",
               overrides(n, 1e-2))


ROWS = [
    swap(64),
    swap(256),
    row("crowd-crossing (32)", "15", "crowd-crossing", []),
    row("crowd-permutation (100)", "15", "crowd-permutation", []),
    row("swarm-1k, at t0 + 3T", "4", "swarm-1k", [], at_prescribed_time),
]

if __name__ == "__main__":
    sys.exit(main("deadlock_turn", "docs/safety.md", HEADER, ROWS))
