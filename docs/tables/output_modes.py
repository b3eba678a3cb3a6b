#!/usr/bin/env python3
"""docs/benchmarks.md, "Rendering throughput", whole runs: `tests/bench/output_modes.sh PTNSB 3`,
the median wall time of `ptnsb run` of the default scene (181 frames) in each output mode, and
its ratio to the headless run's. Every measured cell is the machine's (written, not compared):
long rows."""
import sys

from doctable import Row, bench, main, table_cell

HEADER = ["output mode (default scene, 181 frames)", "options", "median wall time (s)",
          "vs headless"]
BENCH = bench(["bash", "tests/bench/output_modes.sh", "{program}", "3"])
MODES = [("headless", "`--no-video --no-figures`"),
         ("png", "`--frames --no-video --no-figures`"),
         ("mp4", "`--video --no-figures`"), ("figures", "`--no-video --figures`"),
         ("default", "`(none)`")]
ROWS = [Row([mode, options], cells=[
    table_cell("output mode", mode, "median wall time (s)", timing=True),
    table_cell("output mode", mode, "vs headless", timing=True)], program=BENCH, cheap=False)
    for mode, options in MODES]

if __name__ == "__main__":
    sys.exit(main("output_modes", "docs/benchmarks.md", HEADER, ROWS))
