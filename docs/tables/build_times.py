#!/usr/bin/env python3
"""docs/benchmarks.md, "Build and test times": `tests/bench/build_bench.sh`, each step of a new
user's build from a fresh clone of HEAD with an empty ccache, its wall and CPU seconds. The
"before" column is a label: the build of the commit before the work that changed it, measured
once. The steps run `.ci/setup`, three builds (two without ccache) and the test suite: the whole
is the `long` test's, every measured cell a timing (written, not compared)."""
import re
import sys

from doctable import Cell, Program, Row, main

HEADER = ["step", "command", "wall", "CPU", "before"]


def steps(stdout, out):
    """Wall and CPU seconds by step: "app    wall    55.9 s   cpu    89.1 s"."""
    return {name: (float(wall), float(cpu)) for name, wall, cpu in re.findall(
        r"^(\w+)\s+wall\s+([\d.]+) s\s+cpu\s+([\d.]+) s", stdout, re.M)}


BENCH = Program(["bash", "tests/bench/build_bench.sh"], parse=steps)


def row(step, command, before):
    return Row(["`%s`" % step, command], cells=[
        Cell(lambda s: "%.1f s" % s[step][0], timing=True),
        Cell(lambda s: "%.1f s" % s[step][1], timing=True),
        Cell(lambda s: before)], program=BENCH, cheap=False)


ROWS = [
    row("app", "`cmake --preset release && cmake --build --preset app` (the first command's "
        "build)", "the whole build: 162.5 s"),
    row("run", "`./build/release/ptnsb run --out runs/paper-corrected --force` (video, figures, "
        "viewer)", "1.56 s (a)"),
    row("tests", "`cmake --build --preset release` (what the test command builds on top)",
        "0 (built by the first)"),
    row("ctest", "`ctest --preset release` (342 tests)", "507 s (b)"),
    row("pip", "`python3 -m venv --system-site-packages V && V/bin/pip install --no-index "
        "CLONE`, no ccache", "(c)"),
    row("full", "a full release build from nothing, no ccache", "162.5 s, 313.4 s of CPU"),
]

if __name__ == "__main__":
    sys.exit(main("build_times", "docs/benchmarks.md", HEADER, ROWS))
