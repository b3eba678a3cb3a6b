#!/usr/bin/env python3
"""docs/sweeps.md, "Overhead": `tests/bench/sweep_overhead.sh PTNSB OUT 10000 10`, 10^4 paper
runs per mode in 10 alternating rounds of 1000, read from the per-round times it leaves in OUT
(`MODE.times`: wall, user and system seconds of each round): each mode's wall and CPU time per
run, its totals against the bare loop's, and the median over the rounds of its time over the bare
loop's in the same round. Every cell is a timing (written, not compared), and the measurement
takes about 40 minutes of a quiet machine: a long row of the `long` test."""
import os
import statistics
import sys

from doctable import Cell, Program, Row, main

HEADER = ["mode", "wall per run (ms)", "CPU per run (ms)", "total wall / CPU vs the bare loop",
          "median ratio, wall / CPU"]
RUNS, ROUNDS = 10000, 10


def rounds(out):
    """Per mode, a list of (wall, CPU) seconds, one a round."""
    times = {}
    for mode in ("bare", "serial", "parallel", "exec"):
        with open(os.path.join(out, "overhead", mode + ".times")) as f:
            times[mode] = [(float(w), float(u) + float(s))
                           for w, u, s in (line.split() for line in f if line.strip())]
    return times


BENCH = Program(["bash", "tests/bench/sweep_overhead.sh", "{program}", "{out}/overhead", str(RUNS),
                 str(ROUNDS)], parse=lambda stdout, out: rounds(out))


def per_run(mode, k):
    return Cell(lambda t: "%.1f" % (1000 * sum(r[k] for r in t[mode]) / RUNS), timing=True)


def against_bare(mode):
    def cell(t):
        if mode == "bare":
            return "-"
        total = [sum(r[k] for r in t[mode]) / sum(r[k] for r in t["bare"]) for k in (0, 1)]
        return "%+.1f %% / %+.1f %%" % tuple(100 * (x - 1) for x in total)
    return Cell(cell, timing=True)


def median_ratio(mode):
    def cell(t):
        if mode == "bare":
            return "-"
        return "%.2f / %.2f" % tuple(statistics.median(
            m[k] / b[k] for m, b in zip(t[mode], t["bare"])) for k in (0, 1))
    return Cell(cell, timing=True)


def row(label, mode):
    return Row([label], cells=[per_run(mode, 0), per_run(mode, 1), against_bare(mode),
                               median_ratio(mode)], program=BENCH, cheap=False)


ROWS = [
    row("bare loop of `ptnsb run`", "bare"),
    row("`--engine serial`", "serial"),
    row("`--engine parallel --jobs 1` (20 runs a job)", "parallel"),
    row("the same, `PTNSB_SWEEP_EXEC=1`", "exec"),
]

if __name__ == "__main__":
    sys.exit(main("sweep_overhead", "docs/sweeps.md", HEADER, ROWS))
