#!/usr/bin/env python3
"""The memory a world of a ptnsb.Batch takes, against the estimate a batch is refused by.

Each case in a fresh interpreter: the resident memory (VmRSS) after a batch of one world ran to its
end, then after a batch of W more worlds ran to their end; the difference over W is a world's
memory, beside Batch.memory_estimate / W. Prints a Markdown table (docs/benchmarks.md, "Many
worlds in one process", "Memory").

    PYTHONPATH=build/release/python python3 tests/bench/batch_memory.py [--worlds W]
"""
import argparse
import json
import subprocess
import sys

CASES = [("paper", "box2d"), ("paper", "integrator"),
         ("crowd-permutation", "box2d"), ("crowd-permutation", "integrator")]

CHILD = r"""
import json, sys
import ptnsb

def resident():
    with open("/proc/self/status") as status:
        for line in status:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) * 1024
    raise RuntimeError("no VmRSS in /proc/self/status")

scene, plant, worlds = sys.argv[1], sys.argv[2], int(sys.argv[3])
one = ptnsb.Batch(scene, worlds=1, plant=plant)
while not one.done.all():
    one.step(1000)
before = resident()
batch = ptnsb.Batch(scene, worlds=worlds, plant=plant, threads=0)
while not batch.done.all():
    batch.step(1000)
after = resident()
print(json.dumps({"followers": batch.followers, "measured": (after - before) / worlds,
                  "estimate": batch.memory_estimate / worlds}))
"""


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--worlds", type=int, default=256, help="worlds per batch (default 256)")
    args = parser.parse_args()
    print("| scene | followers | plant | worlds | measured per world (kB) | estimated per world "
          "(kB) | measured / estimated |")
    print("|---|---|---|---|---|---|---|")
    for scene, plant in CASES:
        out = subprocess.run([sys.executable, "-c", CHILD, scene, plant, str(args.worlds)],
                             check=True, capture_output=True, text=True).stdout
        r = json.loads(out)
        print("| %s | %d | %s | %d | %.1f | %.1f | %.2f |" % (
            scene, r["followers"], plant, args.worlds, r["measured"] / 1e3, r["estimate"] / 1e3,
            r["measured"] / r["estimate"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
