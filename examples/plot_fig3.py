#!/usr/bin/env python3
"""The paper's Fig. 3 from Python: runs paper-corrected and plots every follower's formation
tracking error |p_i - p_L - delta_i| over time, on a linear and a log scale, with the prescribed
times t0 + T, t0 + 2T and t0 + 3T marked (as `ptnsb run` draws figures/fig3_formation_error).

    PYTHONPATH=build/release/python python3 examples/plot_fig3.py [OUT.png] [SCENE]

Writes OUT.png (default fig3_formation_error.png) with matplotlib's Agg backend (no display).
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import ptnsb  # noqa: E402


def main(out="fig3_formation_error.png", scene_name="paper-corrected"):
    scene = ptnsb.load_scene(scene_name)
    result = ptnsb.run(scene)  # nothing written: the arrays are all we need
    p = scene.parameters
    marks = [(p["t0"] + k * p["T"], label) for k, label in ((1, "t0+T"), (2, "t0+2T"), (3, "t0+3T"))]

    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True, constrained_layout=True)
    for i, name in enumerate(scene.follower_names, start=1):
        error = result.formation_error[:, i]
        axes[0].plot(result.t, error, lw=1.2, label="follower " + name)
        axes[1].semilogy(result.t, error.clip(min=1e-9), lw=1.2, label="follower " + name)
    for ax in axes:
        for t, label in marks:
            ax.axvline(t, color="grey", ls=":", lw=1)
            ax.text(t, 1, " " + label, transform=ax.get_xaxis_transform(), va="top", fontsize=8)
        ax.grid(color="#dddddd")
    axes[0].set_ylabel("error (m)")
    axes[1].set_ylabel("error (m), log scale")
    axes[1].set_xlabel("t (s)")
    axes[0].legend(loc="upper right")
    s = result.summary
    fig.suptitle(
        "Fig. 3: formation tracking errors |p_i - p_L - delta_i| (%s, dt = %g)\n"
        "at t0+3T: %.3g m, max after: %.3g m, contacts: %d"
        % (scene.name, scene.dt, s["formation_error_at_prescribed_time"],
           s["max_formation_error_after_prescribed_time"], s["contacts"])
    )
    fig.savefig(out, dpi=120)
    print("%s: %s, formation error at t0+3T %.4g m, max after %.4g m" % (
        out, s["status"], s["formation_error_at_prescribed_time"],
        s["max_formation_error_after_prescribed_time"]))
    # A run that failed, or errors the theorem does not allow, fail the example (and its ctest).
    return 0 if s["status"] == "completed" and s["max_formation_error_after_prescribed_time"] < 0.1 else 1


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
