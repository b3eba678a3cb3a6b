#!/usr/bin/env python3
"""docs/obstacles.md, "Benchmark": `ptnsb_obstacle_bench --steps 200 --repeats 3 --sizes 1k,10k`
(tests/bench/obstacle_bench.cpp: swarm-1k and swarm-10k with the layer and a 2 m/s limit, one
thread, medians of 3, ns per follower-step) run eight times; each time cell is the median of the
eight runs' medians and each ratio that of the medians shown. The times and ratios are the
machine's (written, not compared); the contacts are compared (every run must give the same). A
benchmark's rows are the `long` test's."""
import statistics
import sys

from doctable import Cell, Program, Row, main, markdown_table, output

HEADER = ["N", "0 obstacles", "100", "10k", "10k far", "100 / 0", "10k / 0", "10k far / 0",
          "contacts (0 / 100 / 10k)", "obstacle contacts (100 / 10k)"]
ARGV = ["bench/ptnsb_obstacle_bench", "--steps", "200", "--repeats", "3", "--sizes", "1k,10k"]
RUNS = 8
TIMES = ["0 obstacles", "100", "10k", "10k far"]
COUNTS = ["contacts (0 / 100 / 10k)", "obstacle contacts (100 / 10k)"]


def measure(out):
    """By N, the medians of the eight runs' times and the contacts every run gave."""
    runs = [markdown_table(output(ARGV)) for _ in range(RUNS)]
    result = {}
    for rows in zip(*runs):
        n = rows[0]["N"]
        result[n] = {c: statistics.median(float(r[c]) for r in rows) for c in TIMES}
        for c in COUNTS:
            seen = {r[c] for r in rows}
            result[n][c] = seen.pop() if len(seen) == 1 else "differs: " + ", ".join(sorted(seen))
    return result


BENCH = Program(ARGV + ["(eight times)"], measure=measure)


def row(n):
    def time(c):
        return Cell(lambda r: "%.0f" % r[str(n)][c], timing=True)

    def ratio(c):
        return Cell(lambda r: "%.2f" % (round(r[str(n)][c]) / round(r[str(n)]["0 obstacles"])),
                    timing=True)

    return Row([str(n)], cells=[time(c) for c in TIMES] + [ratio(c) for c in TIMES[1:]] +
               [Cell(lambda r, c=c: r[str(n)][c]) for c in COUNTS], program=BENCH, cheap=False)


ROWS = [row(1000), row(10000)]

if __name__ == "__main__":
    sys.exit(main("obstacle_bench", "docs/obstacles.md", HEADER, ROWS))
