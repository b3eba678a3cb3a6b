#!/usr/bin/env python3
"""README.md, "Results on the paper's scene": Sec. IV's scene and the corrected one, both sign()
modes, three sampling periods (errors in metres; run length 6 s)."""
import sys

from doctable import Row, field, main, sig

HEADER = ["scene", "sign_mode", "dt", "contacts", "min distance", "observer error at T",
          "max observer error after T", "formation error at 3T", "max formation error after 3T",
          "max |u|", "non-finite"]


def row(scene, mode, dt):
    return Row([scene, mode, dt], scene, ["sign_mode=" + mode], [
        field("contacts", str), field("min_distance", sig(3)),
        field("observer_error_at_prescribed_time", sig(3)),
        field("max_observer_error_after_prescribed_time", sig(3)),
        field("formation_error_at_prescribed_time", sig(3)),
        field("max_formation_error_after_prescribed_time", sig(3)),
        field("max_input_norm", sig(3)), field("nonfinite_values", str)], ["--dt", dt])


ROWS = [row("paper", "sign", dt) for dt in ("1e-3", "5e-4", "2.5e-4")] + [
    row("paper", "implicit", "1e-3")] + [
    row("paper-corrected", mode, dt) for mode in ("sign", "implicit")
    for dt in ("1e-3", "5e-4", "2.5e-4")]

if __name__ == "__main__":
    sys.exit(main("paper_results", "README.md", HEADER, ROWS))
