#!/usr/bin/env python3
"""docs/sweeps.md, "`sweeps/crowd-n.yaml`": the shipped sweep of crowd-permutation over N (16 to
144 followers, generate.seed = 1, 2, 3; 15 s at dt = 0.01, the scene as shipped: the layer, the
deadlock and liveness rules, `sign_mode: implicit`), run with `ptnsb sweep sweeps/crowd-n.yaml
--engine serial` and read from `ptnsb collect`'s results.csv; and the same sweep with `set:
{liveness: false, sign_mode: sign}`, the layer and the scene before the liveness rule."""
import sys

from doctable import Cell, Row, main, sweep

HEADER = ["layer", "N", "seed", "contacts", "min clearance (m)", "converged at 3T",
          "time to formation (s)", "deadlock events", "formation error at 15 s (m)"]
BEFORE = {"liveness": False, "sign_mode": "sign"}
SWEEPS = {"as shipped": sweep("sweeps/crowd-n.yaml"),
          "`set: {liveness: false, sign_mode: sign}`": sweep("sweeps/crowd-n.yaml", BEFORE)}


def column(n, seed, value):
    def cell(runs):
        match = [r for r in runs if int(r["generate.followers.count"]) == n and
                 int(r["generate.seed"]) == seed]
        if len(match) != 1:
            raise RuntimeError("N = %d, seed %d: %d runs in the sweep" % (n, seed, len(match)))
        return value(match[0])
    return Cell(cell)


def row(layer, n, seed):
    return Row([layer, str(n), str(seed)], cells=[column(n, seed, value) for value in (
        lambda r: r["contacts"],
        lambda r: "%.2g" % float(r["min_clearance"]),
        lambda r: "%.0f %%" % (100 * float(r["converged_fraction_at_prescribed_time"])),
        lambda r: "not reached" if r["time_to_formation"] == "" else
        repr(round(float(r["time_to_formation"]), 2)),
        lambda r: r["deadlock_events"],
        lambda r: "%.3g" % float(r["formation_error_final"]))], program=SWEEPS[layer])


ROWS = [row(layer, n, seed) for layer in SWEEPS for n in (16, 36, 64, 100, 144)
        for seed in (1, 2, 3)]

if __name__ == "__main__":
    sys.exit(main("crowd_n", "docs/sweeps.md", HEADER, ROWS))
