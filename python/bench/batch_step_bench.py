"""A Batch's step(1) from Python: K calls of ptnsb.Batch.step(1) on a new batch of W worlds of the
paper scene (4 followers), each plant and thread count, the median of REPEATS; the same table as
`ptnsb_batch_bench --one-step-calls` prints for C++'s Batch::step(1), so that the two can be
compared cell by cell (docs/benchmarks.md, "Many worlds in one process"). Run from the
checkout's root with the built module:

    PYTHONPATH=build/release/python python3 python/bench/batch_step_bench.py \\
        [--steps K] [--repeats R] [--sizes 1024] [--plants box2d,integrator] [--threads 1,2]

env steps/s is by the wall clock, env steps per CPU-s by the process's CPU time (every thread's),
as in the C++ bench. Making the batch is not timed."""

import argparse
import statistics
import time

import ptnsb


def timed_calls(worlds, threads, plant, steps):
    batch = ptnsb.Batch("paper", worlds=worlds, threads=threads, plant=plant)
    step = batch.step
    cpu_start = time.process_time()
    start = time.perf_counter()
    taken = 0
    for _ in range(steps):
        taken += step(1)
    wall = time.perf_counter() - start
    cpu = time.process_time() - cpu_start
    if taken != steps * worlds:
        raise SystemExit(f"a world ended early: {taken} steps")
    return wall, cpu


def fixed_cost(worlds, calls):
    """Seconds of one step(1) call on a batch whose every world is done: what Python adds to the
    call (the binding, the GIL let go and taken back) with no world to step."""
    scene = ptnsb.load_scene("paper", overrides={"time.duration": 0.002})
    batch = ptnsb.Batch(scene, worlds=worlds)
    batch.step(10)
    if not batch.done.all():
        raise SystemExit("expected every world done")
    step = batch.step
    start = time.perf_counter()
    for _ in range(calls):
        step(1)
    return (time.perf_counter() - start) / calls


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=1000, help="calls of step(1) per cell")
    parser.add_argument("--repeats", type=int, default=1)
    parser.add_argument("--sizes", default="1024", help="world counts, comma-separated")
    parser.add_argument("--plants", default="box2d,integrator")
    parser.add_argument("--threads", default="1,2")
    args = parser.parse_args()
    print(f"paper scene (4 followers), {args.steps} steps per world as that many calls of "
          f"ptnsb.Batch.step(1), repeats: {args.repeats}, medians; env steps/s = world-steps "
          "per second of Batch.step\n")
    print("| plant | worlds | threads | env steps/s | ns per env step | env steps per CPU-s |")
    print("|---|---|---|---|---|---|")
    for plant in args.plants.split(","):
        for worlds in (int(w) for w in args.sizes.split(",")):
            for threads in (int(t) for t in args.threads.split(",")):
                runs = [timed_calls(worlds, threads, plant, args.steps) for _ in range(args.repeats)]
                env_steps = worlds * args.steps
                rate = env_steps / statistics.median(w for w, _ in runs)
                per_cpu = env_steps / statistics.median(c for _, c in runs)
                print(f"| {plant} | {worlds} | {threads} | {rate:.3g} | {1e9 / rate:.0f} | "
                      f"{per_cpu:.3g} |", flush=True)
    for worlds in (int(w) for w in args.sizes.split(",")):
        cost = statistics.median(fixed_cost(worlds, 20000) for _ in range(max(args.repeats, 3)))
        print(f"\nstep(1) of {worlds} worlds that are all done: {cost * 1e6:.2f} us per call")


if __name__ == "__main__":
    main()
