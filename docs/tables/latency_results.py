#!/usr/bin/env python3
"""docs/imperfect-information.md, "Measured": the paper-corrected scene with each follower's own
position d steps late (`--set sensing.localisation_delay=D`), with and without
`sensing.gain_cap=auto`, at dt = 1e-3 and 5e-4. The window and its growth factor are the check's
(summary.json's `check.sensing.windows`, the one before t0 + 3T); the errors are the largest
formation error |p_i - p_L - delta_i| over the followers, from trajectory.csv recorded at every
step: "level" on [1 s, the first window's start) (the whole of [1 s, 6 s] without a window),
"peak" on [the t0 + 3T window's start, t0 + 3T + 2 d dt), the steps that read the window's
samples."""
import csv
import sys

from doctable import Cell, Row, main

HEADER = ["dt (s)", "delay (steps)", "noise (m)", "gain_cap", "kappa bound", "window before t0 + 3T (s)",
          "growth (check)", "level (m)", "peak (m)", "error at t0 + 3T (m)", "final error (m)",
          "clipped steps"]


def sensing(s):
    return s["check"].get("sensing")


def window(s, l):
    for w in (sensing(s) or {}).get("windows", []):
        if w["l"] == l:
            return w
    return None


def bound(s):
    return "-" if sensing(s) is None else "%.4g" % sensing(s)["levin_may_bound"]


def window_cell(s):
    w = window(s, 3)
    return "none" if w is None else "[%.4g, %.4g), %d steps" % (w["start"], w["prescribed_time"],
                                                                 w["steps"])


def growth(s):
    w = window(s, 3)
    if w is None:
        return "-"
    capped = sensing(s)["kappa_cap"] is not None
    return "%.3g" % w["growth"] + (" (%.3g capped)" % w["growth_with_cap"] if capped else "")


def largest_errors(path):
    """{t: max_i formation_error} of trajectory.csv."""
    out = {}
    with open(path) as f:
        rows = csv.reader(f)
        names = next(rows)
        t, agent, error = (names.index(n) for n in ("t", "agent", "formation_error"))
        for r in rows:
            if r[agent] != "0":
                time = float(r[t])
                out[time] = max(out.get(time, 0.0), float(r[error]))
    return out


def largest(errors, start, stop):
    values = [e for t, e in errors.items() if start <= t < stop]
    return "%.3g" % max(values) if values else "-"


def level(s, path):
    starts = [w["start"] for w in (sensing(s) or {}).get("windows", [])]
    return largest(largest_errors(path), 1.0, min(starts) if starts else 7.0)


def peak(s, path):
    w = window(s, 3)
    if w is None:
        return "-"
    tail = 2 * sensing(s)["delay_steps"] * s["dt"]
    return largest(largest_errors(path), w["start"], w["prescribed_time"] + tail)


def row(dt, steps, cap="none", noise=None, cheap=True):
    overrides = ["time.dt=%g" % dt]
    if steps:
        overrides.append("sensing.localisation_delay=%r" % (steps * dt))
    if noise:
        overrides.append("sensing.localisation_noise=%g" % noise)
    if cap != "none":
        overrides.append("sensing.gain_cap=" + cap)
    return Row(["%g" % dt, str(steps), "%g" % noise if noise else "-", cap], "paper-corrected",
               overrides, [
                   Cell(bound), Cell(window_cell), Cell(growth),
                   Cell(level, trajectory=True), Cell(peak, trajectory=True),
                   Cell(lambda s: "%.3g" % s["formation_error_at_prescribed_time"]),
                   Cell(lambda s: "%.3g" % s["formation_error_final"]),
                   Cell(lambda s: str(s["clipped_steps"]))], cheap=cheap)


ROWS = [row(1e-3, 0), row(1e-3, 0, cap="0.5"), row(1e-3, 0, noise=0.01)]
ROWS += [row(1e-3, d, cap) for d in (1, 2, 10, 100, 200) for cap in ("none", "auto")]
ROWS += [row(1e-3, 100, "auto", noise=0.01)]
ROWS += [row(5e-4, d, cap) for d in (1, 2, 10, 100) for cap in ("none", "auto")]

if __name__ == "__main__":
    sys.exit(main("latency_results", "docs/imperfect-information.md", HEADER, ROWS))
