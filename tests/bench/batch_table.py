#!/usr/bin/env python3
"""Many worlds, every way, in one run: environment steps per second of the paper scene (4
followers) and a crowd (crowd-permutation, 100 followers) as a Batch at W = 1, 64, 1024 and 16384
worlds on 1 and 2 threads and both plants (ptnsb_batch_bench), beside a process per run (`ptnsb
run` one after another, as the serial sweep engine starts them) and a Python loop over
ptnsb.Simulation (one after another), every way stepping each world through the same first
steps of the scene (1000 of the paper's, 100 of the crowd's). Prints one Markdown table
(docs/benchmarks.md, "Many worlds in one process", "Every way in one run").

    PYTHONPATH=build/release/python python3 tests/bench/batch_table.py [--build build/release]

A Batch's cells time its step() only (making the worlds is not timed); a process per run and a
Python Simulation are timed whole (start, check, stepping, and for the process its folder), as a
user's loop over them runs. env steps/s is by the wall clock; per CPU-s by the CPU time of the
process (and, for `ptnsb run`, of its children).
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time

# scene, steps per world (every way steps the same first steps of the scene), runs of each loop
SCENES = [("paper", 1000, 20), ("crowd-permutation", 100, 10)]
SIZES = "1,64,1024,16384"


def batch_rows(bench, scene, steps):
    out = subprocess.run([bench, "--scene", scene, "--steps", str(steps), "--sizes", SIZES],
                         check=True, capture_output=True, text=True).stdout
    rows = []
    for line in out.splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if len(cells) == 6 and cells[0] in ("box2d", "integrator"):
            plant, worlds, threads, rate, _, per_cpu = cells
            rows.append(("Batch", plant, worlds, threads, float(rate), float(per_cpu)))
    return rows


def process_per_run(program, scene, steps, runs):
    """`ptnsb run SCENE` for its first `steps` steps, `runs` times, one after another: env steps per
    wall and CPU second."""
    import ptnsb

    duration = "%.17g" % (steps * ptnsb.load_scene(scene).dt)
    with tempfile.TemporaryDirectory() as tmp:
        before = os.times()
        start = time.perf_counter()
        for r in range(runs):
            subprocess.run([program, "run", scene, "--duration", duration,
                            "--out", os.path.join(tmp, str(r)),
                            "--no-trajectory", "--no-video", "--no-figures", "--no-viewer", "-q"],
                           check=True, stderr=subprocess.DEVNULL)
        wall = time.perf_counter() - start
        after = os.times()
    cpu = (after.children_user + after.children_system) - (before.children_user
                                                           + before.children_system)
    return ("process per run (`ptnsb run`)", "box2d", "1", "1", runs * steps / wall,
            runs * steps / cpu)


def simulation_loop(scene, steps, runs):
    """ptnsb.Simulation of SCENE made and stepped its first `steps` steps, `runs` times, one after
    another."""
    import ptnsb

    loaded = ptnsb.load_scene(scene)
    cpu_start = time.process_time()
    start = time.perf_counter()
    for _ in range(runs):
        ptnsb.Simulation(loaded).step(steps)
    wall = time.perf_counter() - start
    cpu = time.process_time() - cpu_start
    return ("Python loop over `Simulation`", "box2d", "1", "1", runs * steps / wall,
            runs * steps / cpu)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default="build/release", help="the build tree")
    args = parser.parse_args()
    bench = os.path.join(args.build, "tests/bench/ptnsb_batch_bench")
    program = os.path.join(args.build, "ptnsb")
    print("| scene | way | plant | worlds | threads | env steps/s | env steps per CPU-s |")
    print("|---|---|---|---|---|---|---|")
    for scene, steps, runs in SCENES:
        rows = batch_rows(bench, scene, steps)
        rows.append(process_per_run(program, scene, steps, runs))
        rows.append(simulation_loop(scene, steps, runs))
        for way, plant, worlds, threads, rate, per_cpu in rows:
            print("| %s | %s | %s | %s | %s | %.3g | %.3g |" % (scene, way, plant, worlds, threads,
                                                               rate, per_cpu))
        sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
