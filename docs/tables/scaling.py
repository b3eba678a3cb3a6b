#!/usr/bin/env python3
"""docs/benchmarks.md, "Scaling", the swarms as shipped: `ptnsb_scale_bench --steps 200 --repeats
3` (tests/bench/scale_bench.cpp: swarm-1k, 10k and 100k as shipped, the safety layer on with
`max_speed: 4`; 200 steps from t0, medians of 3, ns per follower-step). The times, their ratios and
the memory per follower are the machine's (written, not compared); the contacts are compared. A
benchmark's rows are the `long` test's."""
import sys

from doctable import Row, bench, main, table_cell

HEADER = ["N", "bare, rigid", "bare, replayed", "full, 1 thread", "full, 2 threads",
          "full/replayed 1T", "full/replayed 2T", "full/rigid 1T", "full/rigid 2T",
          "controller 1T", "controller 2T", "bytes/follower", "contacts"]
BENCH = bench(["bench/ptnsb_scale_bench", "--steps", "200", "--repeats", "3"])
ROWS = [Row([str(n)], cells=[table_cell("N", str(n), column, timing=column != "contacts")
                             for column in HEADER[1:]], program=BENCH, cheap=False)
        for n in (1000, 10000, 100000)]

if __name__ == "__main__":
    sys.exit(main("scaling", "docs/benchmarks.md", HEADER, ROWS))
