#!/usr/bin/env python3
"""docs/liveness.md, "Measured" (README.md's "Liveness" has the same rows, liveness_summary.py):
the liveness benchmarks at R = 0.5 (the permutation also at 0.4), `neighbours: all`, the layer on
and `max_speed: 1`, but pillars-1k (as shipped with `--set R=0.5`: `max_speed: 3`, nearest) and
swarm-100k (as shipped); one run each with `--threads 1`. Every flag a row's run adds to the
shipped scene is in its label.

The swaps are swap-128 (as shipped for N = 128: a circle of 12.2 m, 60 s), for other N with
that count and the circle's radius max(2, 0.3 / sin(pi / N)) (neighbours 0.6 m apart; written as
Python's repr of that double: the swap is chaotic enough that 6.114 and 6.114004874128834 give
different times), and for the chain rows with a chain graph and mixed radii. "Without the rule" is the row's run with `--set liveness=false`;
ORCA and CBF-QP with `--set controller=orca|cbf` (the swaps for 60 s), "-" where not run.

The RVO2 column is not measured here: it is the reference measured outside this project with
RVO2 v2.0.3 (r = 0.1, neighborDist 1, 10 neighbours, time horizon 2, dt 0.01, max speed 1, no
physics) on the same kind of scene, kept as a literal label of its row. The cost is the loop's
wall time per follower-step (a timing: written, not compared)."""
import math
import sys

from doctable import Cell, Row, formation_time, main

HEADER = ["scene", "N", "RVO2 v2.0.3 (reference)", "time to formation", "lower bound",
          "efficiency", "deadlock events", "cost per follower-step", "without the rule", "ORCA",
          "CBF-QP"]


def formed(s):
    touches = s["contacts"] + s["obstacle_contacts"]
    return formation_time(s, "s", "count") + (", %d contacts" % touches if touches else "")


def efficiency(note):
    def cell(s):
        e = s.get("efficiency")
        text = "-" if e is None else "%.2f" % e
        return text + (" (%s)" % note if note else "")
    return Cell(cell)


def not_run():
    return Cell(lambda s: "-")


def row(label, n, rvo2, scene, overrides, baselines=(), note="", baseline_overrides=(),
        without=True, cheap=False):
    """`baselines`: run ORCA and the CBF-QP too (with `baseline_overrides` added)."""
    flags = " ".join("--set " + (o if "[" not in o else "'%s'" % o) for o in overrides)
    shown = "%s (`%s%s`)" % (label, scene, " " + flags if flags else "") if label else \
        "`%s%s`" % (scene, " " + flags if flags else "")

    def baseline(controller):
        if not baselines:
            return not_run()
        return Cell(formed, overrides=["controller=" + controller] + list(baseline_overrides))

    return Row([shown, str(n), rvo2], scene, overrides, [
        Cell(formed),
        Cell(lambda s: "-" if s.get("formation_lower_bound") is None else
             "%.3g s" % s["formation_lower_bound"]),
        efficiency(note), Cell(lambda s: str(s["deadlock_events"])),
        Cell(lambda s: "%.2f us" % (1e6 * s["wall_seconds"] / (s["followers"] * s["steps"])),
             timing=True),
        Cell(formed, overrides=["liveness=false"]) if without else not_run(),
        baseline("orca"), baseline("cbf")], ["--threads", "1"], cheap)


def swap(n, chain, duration=None, rvo2="-", baselines=False, cheap=False):
    """swap-128 with N followers for `duration` s; N = 128 keeps the shipped circle (12.2 m) and
    its 60 s."""
    overrides = [] if n == 128 else [
        "generate.followers.count=%d" % n,
        "generate.followers.starts.radius=%r" % max(2, 0.3 / math.sin(math.pi / n))]
    if chain:
        overrides += ["generate.graph.type=chain", "generate.followers.radius=[0.05, 0.15]"]
    if duration is not None:
        overrides.append("duration=%d" % duration)
    label = "antipodal swap, " + ("chain, radii 0.05-0.15" if chain else "star")
    return row(label, n, rvo2, "swap-128", overrides, baselines,
               baseline_overrides=["duration=60"] if baselines else (), cheap=cheap)


CROWD = ["max_speed=1", "neighbours=all"]
LEADER_MOVES = "leader moves"
NEAR = "leader moves; starts near targets"

ROWS = [
    swap(8, False, 30, "deadlocks", cheap=True),
    swap(16, True, 30, "deadlocks", cheap=True),
    swap(64, False, 60, baselines=True),
    swap(64, True, 60, "deadlocks (no agent arrives)"),
    row("antipodal swap, star", 128, "36.2 s, overlaps (closest 0.971 (r_i + r_j))", "swap-128",
        [], True),
    swap(128, True),
    swap(256, False, 200),
    row("two squads crossing", 32, "15.8 s", "crowd-crossing", CROWD + ["duration=60"], True),
    row("four squads crossing", 36, "-", "crossing-4", ["duration=60"], True),
    row("permutation, R = 0.4", 100, "13.7 s", "crowd-permutation",
        CROWD + ["R=0.4", "duration=60"]),
    row("permutation", 100, "-", "crowd-permutation", CROWD + ["duration=60"], True),
    row("permutation, R = 0.4", 400, "-", "crowd-permutation",
        CROWD + ["R=0.4", "generate.followers.count=400", "duration=90"]),
    row("permutation", 400, "-", "crowd-permutation",
        CROWD + ["generate.followers.count=400", "duration=90"]),
    row("0.6 m doorway", 4, "-", "doorway-narrow", ["duration=60"], True, LEADER_MOVES,
        cheap=True),
    row("0.3 m corridor, single file", 4, "-", "corridor-single-file", ["duration=60"], True,
        LEADER_MOVES),
    row("U trap", 1, "-", "u-trap", ["duration=60"], True, cheap=True),
    row("pillars-1k, R = 0.5", 1000, "-", "pillars-1k", ["R=0.5"], note=NEAR),
    row("swarm-100k as shipped (R = 0.5, max_speed 4)", 100000, "-", "swarm-100k", [], note=NEAR,
        without=False),
]

if __name__ == "__main__":
    sys.exit(main("liveness_results", "docs/liveness.md", HEADER, ROWS))
