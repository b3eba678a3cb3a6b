#!/usr/bin/env python3
"""README.md, "Imperfect information": the shipped network scenes as shipped, one `ptnsb run`
each, read from summary.json (docs/imperfect-information.md has the variants)."""
import sys

from doctable import Cell, Row, field, formation_time, main, sig

HEADER = ["scene", "network", "max formation error after t0 + 3T (m)", "contacts",
          "messages delivered / sent", "leader unreachable (s)", "time to formation (s)"]

CELLS = [field("max_formation_error_after_prescribed_time", sig(3)), field("contacts", str),
         Cell(lambda s: "%d / %d" % (s["messages_delivered"], s["messages_sent"])),
         field("leader_unreachable_time", sig(3)),
         Cell(lambda s: formation_time(s, away="count"))]

ROWS = [
    Row(["paper-corrected", "ideal (`--set 'network={delay: 0}'`)"], "paper-corrected",
        ["network={delay: 0}"], CELLS),
    Row(["paper-delay", "50 ms on every message"], "paper-delay", [], CELLS),
    Row(["paper-lossy", "Gilbert-Elliott bursts, 1 in 11 lost"], "paper-lossy", [], CELLS),
    Row(["swarm-1k-range", "1000 followers, links cut beyond 1.3 m"], "swarm-1k-range", [], CELLS),
]

if __name__ == "__main__":
    sys.exit(main("network_summary", "README.md", HEADER, ROWS))
