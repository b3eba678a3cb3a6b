#!/usr/bin/env python3
"""docs/sweeps.md, "`sweeps/paper-random-starts.yaml`": the shipped sweep of 1000 random starts
of paper-corrected (generate.seed = 1 .. 1000, 6 s at dt = 1e-3), run with `ptnsb sweep
sweeps/paper-random-starts.yaml --engine serial` and read from `ptnsb collect`'s results.csv, as
shipped (`sign_mode: implicit`) and with the explicit sign() (the same sweep with `set:
{sign_mode: sign}`): each metric's minimum, median, 95th percentile (linear between the two
nearest ranks, as numpy's default) and maximum over the 1000 runs. The two sweeps take minutes:
long rows."""
import sys

from doctable import Cell, Row, main, sweep

HEADER = ["sign_mode", "metric", "min", "median", "95th percentile", "max"]
SWEEPS = {"implicit (as shipped)": sweep("sweeps/paper-random-starts.yaml"),
          "sign (`set: {sign_mode: sign}`)":
          sweep("sweeps/paper-random-starts.yaml", {"sign_mode": "sign"})}


def quantile(values, q):
    """numpy.percentile's default (linear) of a sorted list."""
    position = q * (len(values) - 1)
    low = int(position)
    high = min(low + 1, len(values) - 1)
    return values[low] + (values[high] - values[low]) * (position - low)


def statistic(column, q, fmt):
    def cell(runs):
        values = sorted(float(r[column]) for r in runs if r[column] != "")
        if len(values) != len(runs):
            return "%d of %d runs have none" % (len(runs) - len(values), len(runs))
        return fmt(quantile(values, q))
    return Cell(cell)


def row(mode, label, column, fmt):
    return Row([mode, label], cells=[statistic(column, q, fmt) for q in (0, 0.5, 0.95, 1)],
               program=SWEEPS[mode], cheap=False)


METRICS = [
    ("Box2D contacts", "contacts", lambda x: "%d" % x),
    ("min clearance (m)", "min_clearance", lambda x: "%.3f" % x),
    ("observer error at T (m)", "observer_error_at_prescribed_time", lambda x: "%.3g" % x),
    ("formation error at 3T (m)", "formation_error_at_prescribed_time", lambda x: "%.3g" % x),
    ("max formation error after 3T (m)", "max_formation_error_after_prescribed_time",
     lambda x: "%.3g" % x),
    ("followers in formation at 3T", "converged_fraction_at_prescribed_time",
     lambda x: "%.0f %%" % (100 * x)),
    ("time to formation (s)", "time_to_formation", lambda x: "%.3g" % x),
    ("max |u|", "max_input_norm", lambda x: "%.3g" % x),
]

ROWS = [row(mode, *metric) for mode in SWEEPS for metric in METRICS]

if __name__ == "__main__":
    sys.exit(main("random_starts", "docs/sweeps.md", HEADER, ROWS))
