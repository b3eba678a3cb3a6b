#!/usr/bin/env python3
"""docs/liveness.md, "Over a network": the liveness rule's crowds with the broadcasts delayed,
lost and cut by range (the leases keep the shares safe), one `ptnsb run` each, from summary.json."""
import sys

from doctable import Cell, Row, field, formation_time, main, sig

HEADER = ["scene", "network", "time to formation (s)", "contacts", "with obstacles",
          "min distance (m)", "deadlock events"]


def cells():
    return [Cell(lambda s: formation_time(s, away="count")), field("contacts", str),
            field("obstacle_contacts", str), field("min_distance", sig(3)),
            field("deadlock_events", str)]


NETWORKS = [
    ("none (the direct rule)", []),
    ("random delays 0-50 ms, 30 % lost (`--set 'network={delay: {uniform: [0, 0.05]}, loss: 0.3, "
     "seed: 4}'`)", ["network={delay: {uniform: [0, 0.05]}, loss: 0.3, seed: 4}"]),
    ("range 1.5 m, 20 ms (`--set 'network={range: 1.5, delay: 0.02}'`)",
     ["network={range: 1.5, delay: 0.02}"]),
    ("every message lost (`--set 'network={loss: 1}'`)", ["network={loss: 1}"]),
]

ROWS = [Row([scene, label], scene, overrides, cells())
        for scene in ("crowd-antipodal", "crowd-permutation") for label, overrides in NETWORKS]

if __name__ == "__main__":
    sys.exit(main("liveness_network", "docs/liveness.md", HEADER, ROWS))
