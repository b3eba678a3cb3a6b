#!/usr/bin/env python3
"""docs/safety.md, "The solver", "Cost": `ptnsb_solver_bench --repeats 31 --solves 100000`
(tests/bench/solver_bench.cpp: programs of 8 shares of random neighbours at centre distances in
[D, D + 0.3], dt = 1e-3, w_max = 2, max_speed = 4, a nominal drawn in the speed disk, sorted by
what the solver did with it), the median over 31 repetitions of 100,000 solves per case, and the
share of the drawn programs each case is. The times are the machine's (written, not compared);
the shares are compared. A benchmark's rows are the `long` test's."""
import sys

from doctable import Cell, Row, bench, main, table_cell

HEADER = ["case", "per solve", "share of the programs drawn"]
BENCH = bench(["bench/ptnsb_solver_bench", "--repeats", "31", "--solves", "100000"])


def row(case):
    per_solve = table_cell("case", case, "per solve (ns)", timing=True)
    return Row([case], cells=[Cell(lambda rows: per_solve.value(rows) + " ns", timing=True),
                              table_cell("case", case, "share of the programs drawn")],
               program=BENCH, cheap=False)


ROWS = [row(c) for c in ("nominal admissible", "nominal moved (feasible)",
                         "infeasible (least violation)")]

if __name__ == "__main__":
    sys.exit(main("solver_cost", "docs/safety.md", HEADER, ROWS))
