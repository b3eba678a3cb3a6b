#!/usr/bin/env python3
"""docs/imperfect-information.md, "Sensing and actuation, measured": late and noisy neighbours and
an imperfect actuation with the safety layer's inflation on (as shipped) and off
(`--set sensing.inflate=false`), one `ptnsb run` each, read from summary.json. "strong" is
`--set 'sensing={delay: 0.01, position_noise: {worst_case: 0.05}}' --set 'actuation={lag: 0.03,
noise: 0.2}'`, the imperfections of tests/imperfect_safety_test.cpp; the pillar field's are
smaller (`{delay: 0.01, position_noise: {worst_case: 0.01}}`, `{lag: 0.02, noise: 0.1}`, 5 s)."""
import sys

from doctable import Row, field, formation_time, main, sig, Cell

HEADER = ["scene", "imperfections", "inflation", "contacts", "obstacle contacts",
          "min clearance (m)", "infeasible follower-steps", "time to formation (s)"]

STRONG = ["sensing={delay: 0.01, position_noise: {worst_case: 0.05}}",
          "actuation={lag: 0.03, noise: 0.2}"]
PILLARS = ["time.duration=5", "sensing={delay: 0.01, position_noise: {worst_case: 0.01}}",
           "actuation={lag: 0.02, noise: 0.1}"]
OFF = ["sensing.inflate=false"]


def cells():
    return [field("contacts", str), field("obstacle_contacts", str),
            field("min_clearance", sig(3)), field("safety_infeasible_samples", str),
            Cell(lambda s: formation_time(s, away="count"))]


def pair(scene, what, sets, cheap=True):
    return [Row([scene, what, "on"], scene, sets, cells(), cheap=cheap),
            Row([scene, what, "off"], scene, sets + OFF, cells(), cheap=cheap)]


ROWS = (pair("crowd-noisy", "as shipped: 20 ms, 1 cm uniform; lag 30 ms", []) +
        pair("crowd-antipodal", "strong", STRONG) +
        pair("crowd-permutation", "strong", STRONG) +
        pair("doorway", "strong", STRONG) +
        pair("pillars-1k", "smaller, 5 s", PILLARS) +
        [Row(["crowd-permutation", "lag 50 ms alone (`--set actuation.lag=0.05`)", "-"],
             "crowd-permutation", ["actuation.lag=0.05"], cells()),
         Row(["crowd-antipodal", "lag 200 ms alone (`--set actuation.lag=0.2`)", "-"],
             "crowd-antipodal", ["actuation.lag=0.2"], cells())])

if __name__ == "__main__":
    sys.exit(main("imperfect_safety", "docs/imperfect-information.md", HEADER, ROWS))
