"""Simulations in threads: the wall time of SIMS runs of a scene (each Simulation stepped to its
end in one step() call) on 1 and on 2 threads, the median of REPEATS, and the speed-up. Run from
the checkout's root with the built module:

    PYTHONPATH=build/release/python python3 python/bench/threads_bench.py [SIMS] [REPEATS] [--controller]

--controller steps each Simulation with a Python controller that returns the scene's law
(view.nominal), so that f takes the GIL at every step. --processes runs the share of each "thread"
in a process of its own instead (no GIL shared): the control that says what the cores give when
other jobs load them."""

import multiprocessing
import os
import statistics
import sys
import threading
import time

import ptnsb


def run_all(scene, sims, threads, controller, processes=False):
    def work(count):
        for _ in range(count):
            sim = ptnsb.Simulation(scene, controller=controller)
            sim.step(scene.step_count)

    shares = [sims // threads + (1 if k < sims % threads else 0) for k in range(threads)]
    kind = multiprocessing.get_context("fork").Process if processes else threading.Thread
    workers = [kind(target=work, args=(n,)) for n in shares]
    start = time.perf_counter()
    for w in workers:
        w.start()
    for w in workers:
        w.join()
    return time.perf_counter() - start


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    sims = int(args[0]) if args else 50
    repeats = int(args[1]) if len(args) > 1 else 5
    controller = (lambda view: view.nominal) if "--controller" in sys.argv else None
    processes = "--processes" in sys.argv
    scene = ptnsb.load_scene("paper-corrected")
    # 1 and 2 threads alternate, so that a change in the machine's load meets both alike.
    times = {1: [], 2: []}
    for _ in range(repeats):
        for threads in (1, 2):
            times[threads].append(run_all(scene, sims, threads, controller, processes))
    medians = {threads: statistics.median(values) for threads, values in times.items()}
    for threads, values in times.items():
        print(f"{threads} {'process(es)' if processes else 'thread(s)'}: {sims} simulations of {scene.step_count} steps, median of "
              f"{repeats}: {medians[threads]:.3f} s ({', '.join(f'{t:.3f}' for t in values)})")
    print(f"speed-up 2 / 1: {medians[1] / medians[2]:.2f}x "
          f"(load average after: {os.getloadavg()[0]:.2f}, {os.cpu_count()} cores)")


if __name__ == "__main__":
    main()
