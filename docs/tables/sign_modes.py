#!/usr/bin/env python3
"""docs/implementation.md, "sign() modes": every shipped scene with the paper's `sign()` and with
the implicit sign (`--set sign_mode=MODE`), one run each. "mean |du|" is read from trajectory.csv
recorded at every step: the mean over followers and steps from `time_to_formation` on (from
t0 + 3T when not formed) of |u_i(k+1) - u_i(k)|; "-" where the trajectory is not recorded (the
10k and 100k swarms)."""
import csv
import math
import sys

from doctable import Cell, Row, formation_time, main

HEADER = ["scene", "sign_mode", "contacts", "time to formation (s)", "final error (m)",
          "max |u| (m/s)", "mean |du| (m/s)"]


def mean_input_change(s, trajectory):
    start = s["time_to_formation"]
    if start is None:
        start = s["prescribed_times"]["formation"]
    previous, total, count = {}, 0.0, 0
    with open(trajectory) as f:
        rows = csv.reader(f)
        names = next(rows)
        t, agent, ux, uy = (names.index(n) for n in ("t", "agent", "u_x", "u_y"))
        for r in rows:
            if r[agent] == "0" or float(r[t]) < start:
                continue
            u = (float(r[ux]), float(r[uy]))
            if r[agent] in previous:
                p = previous[r[agent]]
                total += math.hypot(u[0] - p[0], u[1] - p[1])
                count += 1
            previous[r[agent]] = u
    return "%.3g" % (total / count)


def formed(s):
    return formation_time(s, away="count")


def formed_at_3t(s):
    """For the swarms: also the share in formation at t0 + 3T and the deadlock events."""
    return "%s (%.3g %% at t0 + 3T, %d deadlock events)" % (
        formed(s), 100 * s["converged_fraction_at_prescribed_time"], s["deadlock_events"])


def row(scene, mode, cheap=True, trajectory=True, time_cell=formed):
    du = Cell(mean_input_change, trajectory=True) if trajectory else Cell(lambda s: "-")
    return Row([scene, mode], scene, ["sign_mode=" + mode], [
        Cell(lambda s: str(s["contacts"])), Cell(time_cell),
        Cell(lambda s: "%.3g" % s["formation_error_final"]),
        Cell(lambda s: "%.3g" % s["max_input_norm"]), du], cheap=cheap)


MODES = ("sign", "implicit")
ROWS = [row(scene, mode) for scene in (
    "doorway", "corridor", "paper-corrected", "paper-random-starts", "crowd-antipodal",
    "crowd-crossing", "crowd-permutation") for mode in MODES] + [
    row("swarm-1k", mode, cheap=False, time_cell=formed_at_3t) for mode in MODES] + [
    row("swarm-10k", mode, cheap=False, trajectory=False, time_cell=formed_at_3t)
    for mode in MODES] + [
    row("swarm-100k", "implicit", cheap=False, trajectory=False, time_cell=formed_at_3t)] + [
    row("pillars-1k", mode, cheap=False, trajectory=False) for mode in MODES]

if __name__ == "__main__":
    sys.exit(main("sign_modes", "docs/implementation.md", HEADER, ROWS))
