#!/usr/bin/env python3
"""docs/obstacles.md, "What the check costs", the library's side:
`ptnsb_check_bench --repeats 1 --counts 1000,10000,100000,1000000` (tests/bench/check_bench.cpp:
pillars-1k's swarm with N of its pillars, the compile apart from `check_scene()`, processor time,
one run each). The times are the machine's (written, not compared); the blocked targets and
narrow doorways are compared. A benchmark's rows are the `long` test's."""
import sys

from doctable import Row, bench, main, table_cell

HEADER = ["pillars", "compile (s)", "check (s)", "total (s)", "blocked targets",
          "narrow doorways"]
BENCH = bench(["bench/ptnsb_check_bench", "--repeats", "1", "--counts",
               "1000,10000,100000,1000000"])
ROWS = [Row([str(n)], cells=[table_cell("pillars", str(n), column, timing="(s)" in column)
                             for column in HEADER[1:]], program=BENCH, cheap=False)
        for n in (1000, 10000, 100000, 1000000)]

if __name__ == "__main__":
    sys.exit(main("check_bench", "docs/obstacles.md", HEADER, ROWS))
