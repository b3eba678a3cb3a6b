#!/usr/bin/env python3
"""README.md, "Crowds", swarm-100k: `scenes/swarm-100k.yaml` run in full on one thread
(`--threads 1`), as shipped (the layer with the deadlock and liveness rules, `max_speed: 4`),
without the liveness rule (`--set liveness=false`: the layer as it was before it) and with the
paper's law alone (`--set safety=false --set max_speed=1e300`); the last two rows again with the
explicit sign() the scene had before it shipped `sign_mode: implicit`. Each run takes a minute or
more: every row is long. The peak memory (summary.json's `peak_rss_bytes`) and the wall time are the
machine's: written, not compared."""
import sys

from doctable import Cell, Row, field, main, sig

HEADER = ["swarm-100k", "contacts", "min clearance (m)", "within tolerance at t0 + 3T",
          "time to formation (s)", "deadlock events", "infeasible steps", "peak memory (MB)",
          "wall time, 1 thread (s)"]


def within(s):
    return "%.1f %%" % (100 * s["converged_fraction_at_prescribed_time"])


def row(label, overrides):
    return Row([label], "swarm-100k", overrides, [
        field("contacts", str), field("min_clearance", sig(3)), Cell(within),
        field("time_to_formation", sig(4)), field("deadlock_events", str),
        field("safety_infeasible_samples", str),
        Cell(lambda s: "%.0f" % (s["peak_rss_bytes"] / 1e6), timing=True),
        Cell(lambda s: "%.0f" % s["wall_seconds"], timing=True)], ["--threads", "1"], cheap=False)


ROWS = [
    row("as shipped", []),
    row("`--set liveness=false`", ["liveness=false"]),
    row("the paper's law alone: `--set safety=false --set max_speed=1e300`",
        ["safety=false", "max_speed=1e300"]),
    # The scene before it shipped `sign_mode: implicit` (and before the liveness rule).
    row("`--set sign_mode=sign --set liveness=false`", ["sign_mode=sign", "liveness=false"]),
    row("the paper's law alone, `--set sign_mode=sign --set safety=false --set max_speed=1e300`",
        ["sign_mode=sign", "safety=false", "max_speed=1e300"]),
]

if __name__ == "__main__":
    sys.exit(main("swarm_100k", "README.md", HEADER, ROWS))
