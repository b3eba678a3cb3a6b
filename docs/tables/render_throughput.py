#!/usr/bin/env python3
"""docs/benchmarks.md, "Rendering throughput": `ptnsb_render_bench --runs 5` (a synthetic
paper-sized scene, 1280x720, 181 frames; tests/bench/render_bench.cpp), the median frames per
second of drawing and reading back alone, of writing PNG frames and of encoding MP4, against the
aims. Every cell is the machine's (written, not compared): long rows."""
import re
import sys

from doctable import Cell, Program, Row, main

HEADER = ["what", "median", "aim"]


def rates(stdout, out):
    """Frames per second by case: "render  1280x720: median   341.0 frames/s over 5 runs ..."."""
    found = dict(re.findall(r"^(\w+)\s+1280x720: median\s+([\d.]+) frames/s", stdout, re.M))
    if set(found) != {"render", "png", "mp4"}:
        raise RuntimeError("ptnsb_render_bench printed no rate for %s:\n%s" % (
            {"render", "png", "mp4"} - set(found), stdout))
    return {case: float(rate) for case, rate in found.items()}


BENCH = Program(["bench/ptnsb_render_bench", "--runs", "5", "--out", "{out}/render"],
                parse=rates)


def row(label, case, aim):
    def judged(r):
        if aim is None:
            return ""
        return ">= %d: %s" % (aim, "met" if r[case] >= aim else "**not met**")
    return Row([label], cells=[Cell(lambda r: "%.0f frames/s" % r[case], timing=True),
                               Cell(judged, timing=True)], program=BENCH, cheap=False)


ROWS = [
    row("render only (draw + read back)", "render", None),
    row("PNG frames written", "png", 50),
    row("MP4 frames encoded", "mp4", 150),
]

if __name__ == "__main__":
    sys.exit(main("render_throughput", "docs/benchmarks.md", HEADER, ROWS))
