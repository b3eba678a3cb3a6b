#!/usr/bin/env python3
"""docs/sweeps.md, "`sweeps/gamma-dt.yaml`": the shipped sweep of gamma against dt on
paper-corrected (18 runs of 6 s), run with `ptnsb sweep sweeps/gamma-dt.yaml --engine serial` and
read from `ptnsb collect`'s results.csv, as shipped (`sign_mode: implicit`) and with the explicit
sign() (a copy of the file with `set: {sign_mode: sign}`): the observer error at T, the formation
error at 3T and after it (m), `time_to_formation` (s; "-" never within tolerance), max |u| and
the smallest clearance."""
import sys

from doctable import Cell, Row, main, sweep

HEADER = ["sign_mode", "gamma", "dt", "observer error at T", "formation error at 3T",
          "max formation error after 3T", "time to formation", "max |u|", "contacts",
          "min clearance (m)"]
SWEEPS = {"implicit (as shipped)": sweep("sweeps/gamma-dt.yaml"),
          "sign (`set: {sign_mode: sign}`)": sweep("sweeps/gamma-dt.yaml", {"sign_mode": "sign"})}


def short(x):
    """1e-3, 5e-4, 2.5e-4."""
    mantissa, exponent = ("%e" % x).split("e")
    return "%ge%d" % (float(mantissa), int(exponent))


def column(name, fmt, gamma, dt):
    def value(runs):
        match = [r for r in runs if float(r["gamma"]) == gamma and
                 abs(float(r["time.dt"]) / dt - 1) < 1e-9]
        if len(match) != 1:
            raise RuntimeError("gamma %g, dt %g: %d runs in the sweep" % (gamma, dt, len(match)))
        text = match[0][name]
        return "-" if text == "" else fmt(float(text))
    return Cell(value)


def row(mode, gamma, dt):
    g3 = lambda x: "%.3g" % x
    return Row([mode, "%g" % gamma, short(dt)], cells=[
        column("observer_error_at_prescribed_time", g3, gamma, dt),
        column("formation_error_at_prescribed_time", g3, gamma, dt),
        column("max_formation_error_after_prescribed_time", g3, gamma, dt),
        column("time_to_formation", lambda x: repr(round(x, 3)), gamma, dt),
        column("max_input_norm", lambda x: "%.1f" % x, gamma, dt),
        column("contacts", lambda x: "%d" % x, gamma, dt),
        column("min_clearance", g3, gamma, dt)], program=SWEEPS[mode])


ROWS = [row(mode, gamma, dt) for mode in SWEEPS for gamma in (3, 4, 5, 6, 8, 12)
        for dt in (1e-3, 5e-4, 2.5e-4)]

if __name__ == "__main__":
    sys.exit(main("gamma_dt", "docs/sweeps.md", HEADER, ROWS))
