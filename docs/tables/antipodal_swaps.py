#!/usr/bin/env python3
"""README.md, "Crowds", the antipodal swaps with mixed radii: the swaps of the crowd tests
(`Crowds/AntipodalSwap`, `Crowds/AntipodalSwapLong`; tests/crowd_support.hpp's `antipodal()`),
run as `ptnsb run crowd-antipodal` with the same --set values, written as the tests write them
(C++'s std::to_string, six decimals: the swap is chaotic enough that the sixth decimal of the
circle's radius changes its time): N followers of radii in [0.05, 0.15] on a circle with
neighbours 0.6 m apart (at least the shipped 2 m), for 3 times the time to cross its diameter at
2 m/s plus 5 s (at least 10 s), the layer on, `max_speed: 2`; N = 2 face to face without a
disturbance bound (`k_w: 0`, `gamma: 1`), where nothing but the deadlock rule breaks the
symmetry. dt = 1e-4 at N = 64 and 256 takes minutes: long rows, as their tests are."""
import math
import sys

from doctable import Row, field, main, sig

HEADER = ["N", "dt (s)", "circle radius (m)", "duration (s)", "contacts", "min clearance (m)",
          "time to formation (s)", "deadlock events"]


def to_string(x):
    """std::to_string of a double."""
    return "%f" % x


def radius(n):
    return max(2.0, 0.6 / (2 * math.sin(math.pi / n)))


def duration(n):
    return max(10.0, 3 * 2 * radius(n) / 2.0 + 5)


def overrides(n, dt):
    """The --set values of the tests' antipodal(n, dt)."""
    o = ["generate.followers.count=%d" % n, "generate.followers.radius=[0.05, 0.15]",
         "generate.followers.starts.radius=" + to_string(radius(n)),
         "time.dt=" + to_string(dt), "time.duration=" + to_string(duration(n)),
         "parameters.safety=true", "parameters.max_speed=2"]
    if n == 2:
        o += ["parameters.k_w=0", "parameters.gamma=1"]
    return o


def swap(n, dt, cheap=True):
    label = str(n)
    if n == 2:
        label = "2 (face to face, `--set parameters.k_w=0 --set parameters.gamma=1`)"
    return Row([label, "%g" % dt, to_string(radius(n)), to_string(duration(n))],
               "crowd-antipodal", overrides(n, dt),
               [field("contacts", str), field("min_clearance", sig(3)),
                field("time_to_formation", sig(4)), field("deadlock_events", str)], cheap=cheap)


SIZES = [2, 3, 4, 8, 16, 32, 64, 256]
ROWS = [swap(n, 1e-2) for n in SIZES] + [swap(n, 1e-4, cheap=n < 64) for n in SIZES]

if __name__ == "__main__":
    sys.exit(main("antipodal_swaps", "README.md", HEADER, ROWS))
