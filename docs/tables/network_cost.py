#!/usr/bin/env python3
"""README.md, "Imperfect information", the imperfections' cost: `ptnsb_network_bench --steps 100
--repeats 5 --sizes 1k,100k` (tests/bench/network_bench.cpp: swarm-1k and swarm-100k as shipped,
and with every imperfection on: a lossy, late, range-limited network with the liveness rule's
leases, late and noisy sensing, a lagging and noisy actuation; 1 thread, medians of 5, ns per
follower-step, Box2D included). The times and their ratio are the machine's (written, not
compared); the messages per step and the buffers per follower are the program's and are
compared. A benchmark's rows are the `long` test's."""
import sys

from doctable import Row, bench, main, table_cell

HEADER = ["N", "every imperfection off", "every imperfection on", "on / off", "messages per step",
          "network and liveness buffers per follower", "estimate's addition per follower"]
TIMINGS = ("every imperfection off", "every imperfection on", "on / off")
BENCH = bench(["bench/ptnsb_network_bench", "--steps", "100", "--repeats", "5", "--sizes",
               "1k,100k"])
ROWS = [Row([str(n)], cells=[table_cell("N", str(n), column, timing=column in TIMINGS)
                             for column in HEADER[1:]], program=BENCH, cheap=False)
        for n in (1000, 100000)]

if __name__ == "__main__":
    sys.exit(main("network_cost", "README.md", HEADER, ROWS))
