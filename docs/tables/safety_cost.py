#!/usr/bin/env python3
"""docs/benchmarks.md, "The liveness rule's cost": `ptnsb_safety_bench --steps 100 --repeats 3`
(tests/bench/safety_bench.cpp: swarm-1k, 10k and 100k, 1 thread, medians of 3, ns per
follower-step), the loop with the layer off, with the speed limit alone, with the layer without
the liveness rule and with it, in one run, interleaved. The times and their ratios are the
machine's (written, not compared); the contacts are compared. A benchmark's rows are the `long`
test's."""
import sys

from doctable import Row, bench, main, table_cell

HEADER = ["N", "layer off", "max_speed 2 only", "safety + max_speed 2", "+ liveness",
          "safety / limit only", "safety / off", "liveness / safety", "contacts off",
          "contacts limit only", "contacts safety", "contacts liveness"]
BENCH = bench(["bench/ptnsb_safety_bench", "--steps", "100", "--repeats", "3"])
ROWS = [Row([str(n)], cells=[table_cell("N", str(n), column,
                                        timing=not column.startswith("contacts"))
                             for column in HEADER[1:]], program=BENCH, cheap=False)
        for n in (1000, 10000, 100000)]

if __name__ == "__main__":
    sys.exit(main("safety_cost", "docs/benchmarks.md", HEADER, ROWS))
