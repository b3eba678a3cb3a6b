#!/usr/bin/env python3
"""docs/baselines.md, "Results": the small scenes, pillars-1k and swarm-10k as shipped under the
paper's law (with the safety layer, the deadlock and liveness rules), ORCA and the CBF-QP, one
run each with `--threads 1`; the closest approach is min_distance over r_i + r_j = 0.2 m (every
radius is 0.1 m in these scenes). doorway and corridor take seconds (the ctest docs.tables
re-runs them); the crowds, pillars-1k and swarm-10k are long rows (up to two minutes each). The
CBF-QP on pillars-1k takes longer than ten minutes and is not a row: it is the table by hand
below this one."""
import sys

from doctable import Cell, Row, cost_per_follower_step, formation_time, main

HEADER = ["scene", "N", "controller", "contacts (followers / obstacles)",
          "closest approach / (r_i + r_j)", "time to formation (s)", "deadlock events",
          "formation error at the end (m)", "cost per follower-step (us)"]
CONTROLLERS = [("paper + safety layer", "paper"), ("ORCA", "orca"), ("CBF-QP", "cbf")]
SCENES = [("crowd-antipodal", 16), ("crowd-crossing", 32), ("crowd-permutation", 100),
          ("doorway", 4), ("corridor", 4), ("pillars-1k", 1000), ("swarm-10k", 10000)]


# The rows the ctest docs.tables re-runs (a few seconds); the others are the `long` label's.
CHEAP = ("doorway", "corridor")
# The one run too long to repeat (docs/tables/README.md, the tables by hand).
NOT_RUN = [("pillars-1k", "cbf")]


def formed(s):
    return formation_time(s)


ROWS = [Row([scene, str(n), label], scene, ["controller=" + controller], [
    Cell(lambda s: "%d / %d" % (s["contacts"], s["obstacle_contacts"])),
    Cell(lambda s: "%.3f" % (s["min_distance"] / 0.2)), Cell(formed),
    Cell(lambda s: str(s["deadlock_events"])),
    Cell(lambda s: "%.3g" % s["formation_error_final"]),
    Cell(cost_per_follower_step, timing=True)], ["--threads", "1"],
    cheap=scene in CHEAP) for scene, n in SCENES for label, controller in CONTROLLERS
    if (scene, controller) not in NOT_RUN]

if __name__ == "__main__":
    sys.exit(main("baseline_results", "docs/baselines.md", HEADER, ROWS))
