#!/usr/bin/env python3
"""README.md, "Crowds": the three crowd scenes with the paper's law alone ("off": `--set
safety=false --set max_speed=1e300`, so neither the layer nor the speed limit acts; the deadlock
and liveness rules are the layer's and go with it) and as shipped ("on": the safety layer,
`max_speed: 2`, the deadlock and liveness rules, `sign_mode: implicit`). The layer's share is
summary.json's `safety_active_fraction`, in whole per cent."""
import sys

from doctable import Cell, Row, field, main, sig

HEADER = ["scene", "N", "layer", "contacts", "min clearance (m)", "time to formation (s)",
          "deadlock events", "formation error at the end (m)", "layer active"]
SCENES = [("crowd-antipodal", 16), ("crowd-crossing", 32), ("crowd-permutation", 100)]
OFF = ["safety=false", "max_speed=1e300"]


def active(s):
    share = s["safety_active_fraction"]
    return "0" if share == 0 else "%.0f %%" % (100 * share)


def row(scene, n, layer, overrides):
    return Row([scene, str(n), layer], scene, overrides, [
        field("contacts", str), field("min_clearance", sig(3)),
        field("time_to_formation", sig(4)), field("deadlock_events", str),
        field("formation_error_final", sig(3)), Cell(active)])


ROWS = [r for scene, n in SCENES for r in (
    row(scene, n, "off (`--set safety=false --set max_speed=1e300`)", OFF),
    row(scene, n, "on (as shipped)", []))]

if __name__ == "__main__":
    sys.exit(main("crowd_results", "README.md", HEADER, ROWS))
