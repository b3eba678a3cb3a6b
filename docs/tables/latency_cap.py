#!/usr/bin/env python3
"""docs/imperfect-information.md, "The gain cap": the frozen-gain bound of the capped loop against
the run. With kappa frozen at the cap kappa_c, the error of (7)'s loop obeys
e_{k+1} = e_k - kappa_c e_{k-d} + r_k and stays within G sup |r|, G = `check.sensing.cap_l1_gain`;
r_k = -kappa_c (phat_i(t_k) - phat_i(t_{k-d}) - n_k) - dt (w_i + k_w s_i), so
sup |r| <= kappa_c (d dt sup |phat_i'| + b) + dt (sup |w_i| + sqrt(2) k_w), with sup |phat_i'| the
largest estimate speed from t0 + T on (trajectory.csv, every step) and b the noise bound. The
formation error adds the observer's error, `max_observer_error_after_prescribed_time`. "peak" is
the largest formation error on [the t0 + 3T window's start (of the uncapped gain), t0 + 3T + 2 d dt)
([2.4 s, 3.2 s) without delay), where kappa sits at the cap."""
import csv
import math
import sys

from doctable import Cell, Row, main

HEADER = ["delay (steps)", "noise (m)", "gain_cap", "kappa cap", "G", "G kappa cap",
          "sup |phat'| (m/s)", "sup |r| (m)", "G sup |r| + observer error (m)", "peak (m)"]


def sensing(s):
    return s["check"]["sensing"]


def estimate_speed(s, path):
    """max over followers and steps from t0 + T of |phat(k + 1) - phat(k)| / dt."""
    start = s["prescribed_times"]["observer"]
    previous, fastest = {}, 0.0
    with open(path) as f:
        rows = csv.reader(f)
        names = next(rows)
        t, agent, px, py = (names.index(n) for n in ("t", "agent", "phat_x", "phat_y"))
        for r in rows:
            if r[agent] == "0":
                continue
            p = (float(r[px]), float(r[py]))
            if float(r[t]) > start and r[agent] in previous:
                q = previous[r[agent]]
                fastest = max(fastest, math.hypot(p[0] - q[0], p[1] - q[1]) / s["dt"])
            previous[r[agent]] = p
    return fastest


def sup_r(s, path):
    c = sensing(s)
    noise = c["localisation_noise"]["bound"] or 0.0
    lag = c["delay_steps"] * s["dt"] * estimate_speed(s, path)
    return c["kappa_cap"] * (lag + noise) + s["dt"] * (
        s["check"]["disturbance"]["sup_norm"] + math.sqrt(2) * s["check"]["disturbance"]["k_w"])


def bound(s, path):
    return "%.3g" % (sensing(s)["cap_l1_gain"] * sup_r(s, path) +
                     s["max_observer_error_after_prescribed_time"])


def peak(s, path):
    windows = [w for w in sensing(s)["windows"] if w["l"] == 3]
    tail = 2 * sensing(s)["delay_steps"] * s["dt"]
    start, stop = (windows[0]["start"], 3 + tail) if windows else (2.4, 3.2)
    largest = 0.0
    with open(path) as f:
        rows = csv.reader(f)
        names = next(rows)
        t, agent, error = (names.index(n) for n in ("t", "agent", "formation_error"))
        for r in rows:
            if r[agent] != "0" and start <= float(r[t]) < stop:
                largest = max(largest, float(r[error]))
    return "%.3g" % largest


def row(steps, cap="auto", noise=None):
    overrides = ["sensing.gain_cap=" + cap]
    if steps:
        overrides.append("sensing.localisation_delay=%r" % (steps * 1e-3))
    if noise:
        overrides.append("sensing.localisation_noise=%g" % noise)
    return Row([str(steps), "%g" % noise if noise else "-", cap], "paper-corrected", overrides, [
        Cell(lambda s: "%.4g" % sensing(s)["kappa_cap"]),
        Cell(lambda s: "%.4g" % sensing(s)["cap_l1_gain"]),
        Cell(lambda s: "%.3g" % (sensing(s)["cap_l1_gain"] * sensing(s)["kappa_cap"])),
        Cell(lambda s, path: "%.3g" % estimate_speed(s, path), trajectory=True),
        Cell(lambda s, path: "%.3g" % sup_r(s, path), trajectory=True),
        Cell(bound, trajectory=True), Cell(peak, trajectory=True)])


ROWS = [row(0, "0.5"), row(0, "0.5", noise=0.01)] + [row(d) for d in (1, 2, 10, 100, 200)] + [
    row(100, noise=0.01)]

if __name__ == "__main__":
    sys.exit(main("latency_cap", "docs/imperfect-information.md", HEADER, ROWS))
