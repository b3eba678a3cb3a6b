#!/usr/bin/env python3
"""docs/imperfect-information.md, "The network, measured": the shipped network scenes and their
variants, one `ptnsb run` each, read from summary.json."""
import sys

from doctable import Cell, Row, field, formation_time, main, sig

HEADER = ["scene", "network", "formation error at t0 + 3T (m)", "max after (m)",
          "max observer error after T (m)", "contacts", "messages delivered / sent",
          "dropped", "max age (s)", "leader unreachable (s)", "time to formation (s)"]


def delivered(s):
    return "%d / %d" % (s["messages_delivered"], s["messages_sent"])


def cells():
    return [field("formation_error_at_prescribed_time", sig(3)),
            field("max_formation_error_after_prescribed_time", sig(3)),
            field("max_observer_error_after_prescribed_time", sig(3)),
            field("contacts", str), Cell(delivered), field("messages_dropped", str),
            field("max_message_age", sig(3)), field("leader_unreachable_time", sig(3)),
            Cell(lambda s: formation_time(s, away="count"))]


ROWS = [
    Row(["paper-corrected", "ideal (`--set 'network={delay: 0}'`)"], "paper-corrected",
        ["network={delay: 0}"], cells()),
    Row(["paper-delay", "50 ms on every message"], "paper-delay", [], cells()),
    Row(["paper-delay", "20 ms (`--set network.delay=0.02`)"], "paper-delay",
        ["network.delay=0.02"], cells()),
    Row(["paper-delay", "uniform 0-50 ms (`--set 'network.delay={uniform: [0, 0.05]}'`)"],
        "paper-delay", ["network.delay={uniform: [0, 0.05]}"], cells()),
    Row(["paper-corrected", "broadcast at 100 Hz (`--set 'network={rate: 100}'`)"],
        "paper-corrected", ["network={rate: 100}"], cells()),
    Row(["paper-lossy", "Gilbert-Elliott, bursts of 5, 1 in 11 lost"], "paper-lossy", [],
        cells()),
    Row(["paper-lossy", "another seed (`--set network.seed=2`)"], "paper-lossy",
        ["network.seed=2"], cells()),
    Row(["paper-corrected", "30 % lost (`--set 'network={loss: 0.3}'`)"], "paper-corrected",
        ["network={loss: 0.3}"], cells()),
    Row(["swarm-1k-range", "range 1.3 m"], "swarm-1k-range", [], cells()),
    Row(["swarm-1k-range", "range 1.28 m (`--set network.range=1.28`)"], "swarm-1k-range",
        ["network.range=1.28"], cells()),
]

if __name__ == "__main__":
    sys.exit(main("network_results", "docs/imperfect-information.md", HEADER, ROWS))
