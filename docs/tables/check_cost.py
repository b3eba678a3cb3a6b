#!/usr/bin/env python3
"""docs/obstacles.md, "What the check costs": the processor time of `ptnsb check SCENE --json`
(`/usr/bin/time -f %U`, the median of 3 runs) on pillars-1k, swarm-100k with 5000 pillars and
the pillar fields of `ptnsb_check_bench --print-scene N`, and the obstacle count its output
reports. The "old" column is a label: the program of the commit before the check used its index
for targets and doorways, measured once and not re-run. The times are the machine's (written, not
compared); the rows are the `long` test's, as every timing."""
import json
import os
import statistics
import subprocess
import sys

from doctable import Cell, Program, Row, executable, main, output

HEADER = ["scene", "obstacles", "old", "new", "command"]
PILLARS_5000 = ("generate.obstacles={shape: pillars, count: 5000, radius: 0.05, box: [40, 40], "
                "center: [0, 0], min_gap: 0.3, clearance: 0.05}")


def timed_check(argv, scene_of=None):
    """A Program: `ptnsb check ... --json` three times under /usr/bin/time; `scene_of(out)`
    writes the scene file first and gives its path (it replaces "{scene}" in argv)."""
    def measure(out):
        scene = scene_of(out) if scene_of else None
        words = [executable(w) for w in argv]
        words = [scene if w == "{scene}" else w for w in words]
        seconds, report = [], None
        for _ in range(3):
            done = subprocess.run(["/usr/bin/time", "-f", "%U", "-o", out + "/time"] + words,
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            if done.returncode not in (0, 1):  # 1: the check has warnings
                raise RuntimeError("%s exited %d: %s" % (" ".join(words), done.returncode,
                                                         done.stderr[-2000:]))
            report = json.loads(done.stdout)
            seconds.append(float(open(out + "/time").read().split()[-1]))
        return {"seconds": statistics.median(seconds), "obstacles": report["obstacles"]["count"]}
    return Program(argv, measure=measure)


def bench_scene(n):
    def write(out):
        path = os.path.join(out, "bench-%d.yaml" % n)
        with open(path, "w") as f:
            f.write(output(["bench/ptnsb_check_bench", "--print-scene", str(n)]))
        return path
    return write


def row(label, old, command, program):
    return Row([label], cells=[Cell(lambda s: str(s["obstacles"])), Cell(lambda s: old),
                               Cell(lambda s: "%.2f s" % s["seconds"], timing=True),
                               Cell(lambda s: command)], program=program, cheap=False)


ROWS = [
    row("`pillars-1k`", "9.92 s", "`ptnsb check pillars-1k --json`",
        timed_check(["ptnsb", "check", "pillars-1k", "--json"])),
    row("`swarm-100k` + 5000 pillars", "> 1222 s (stopped, 1 run)",
        "`ptnsb check swarm-100k --set '%s' --json`" % PILLARS_5000,
        timed_check(["ptnsb", "check", "swarm-100k", "--set", PILLARS_5000, "--json"])),
] + [row("pillar field, 1e%d" % e, old, "`ptnsb check bench-%d.yaml --json` (a)" % 10 ** e,
         timed_check(["ptnsb", "check", "{scene}", "--json"], bench_scene(10 ** e)))
     for e, old in ((3, "> 215 s (stopped at 400 s of wall time, 1 run)"),
                    (4, "> 197 s (stopped at 240 s of wall time, 1 run)"), (5, "not run"))]

if __name__ == "__main__":
    sys.exit(main("check_cost", "docs/obstacles.md", HEADER, ROWS))
