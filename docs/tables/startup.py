#!/usr/bin/env python3
"""docs/benchmarks.md, "Start-up", the program as it is: `tests/bench/startup_bench.sh PTNSB 15`,
the medians of 15 runs of `ptnsb --version`, `ptnsb check paper-corrected` and the headless paper
run (wall and CPU time, and the peak memory of one run), and of `/bin/true` for the machine's
floor. Every measured cell is the machine's (written, not compared): long rows."""
import re
import sys

from doctable import Cell, Program, Row, main, markdown_table

HEADER = ["command", "wall ms", "aim (ms)", "CPU ms", "peak MB"]
FLOOR = "`/bin/true` (a process doing nothing)"


def parse(stdout, out):
    rows = {r["command"]: r for r in markdown_table(stdout)}
    floor = re.search(r"/bin/true\): wall ([\d.]+) ms, CPU ([\d.]+) ms", stdout)
    if not floor:
        raise RuntimeError("startup_bench.sh printed no floor:\n" + stdout)
    rows[FLOOR] = {"wall ms": floor.group(1), "aim (ms)": "-", "CPU ms": floor.group(2),
                   "peak MB": "-"}
    return rows


BENCH = Program(["bash", "tests/bench/startup_bench.sh", "{program}", "", "15"], parse=parse)


def row(command):
    return Row([command], cells=[
        Cell(lambda r, c=column: r[command][c], timing=column != "aim (ms)")
        for column in HEADER[1:]], program=BENCH, cheap=False)


ROWS = [row(c) for c in ("--version", "check paper-corrected", "headless paper run", FLOOR)]

if __name__ == "__main__":
    sys.exit(main("startup", "docs/benchmarks.md", HEADER, ROWS))
