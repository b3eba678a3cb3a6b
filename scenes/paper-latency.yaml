# The paper-corrected scene (Sec. IV of the paper with gamma = 6) with each follower's own position
# reaching its formation behaviour (7) 100 ms (100 steps) late, as from a localisation or
# motion-capture system with that latency; (6), the safety layer and the judge are unchanged
# (docs/imperfect-information.md).
#
# `ptnsb check paper-latency` warns twice (localisation_delay_unstable_window): before each
# prescribed time t0 + 2T and t0 + 3T of (7), its per-step gain kappa rises towards 1 and exceeds
# the bound 2 cos(d pi / (2d + 1)) = 0.0156 below which the delayed loop is stable, for the last
# 519 steps, and the error recurrence grows by up to 20 there. Every follower has had a conflict
# before t0 + 2T here, so the burst comes before t0 + 3T. `--set sensing.gain_cap=auto` keeps kappa
# at 0.9 times the bound, which removes both windows at the price of exact convergence at them.
name: paper-latency
description: "paper-corrected with each follower's own position 100 ms late (an unstable window before t0 + 3T)"
time: {t0: 0, dt: 1.0e-3, duration: 6}
parameters:
  T: 1
  h: 2
  alpha: 13
  c: 1.3
  gamma: 6
  c_io: 1.8
  k_io: 2.5
  R: 0.5
  k_w: 2
  c_if: 4.2
  k_if: 3
  sign_mode: implicit           # no chattering (docs/implementation.md, "sign() modes")
leader:
  start: [0, 0]
  input: ["5*sin(pi*t/3)", "5*cos(pi*t/3)"]   # the paper prints cos(t pi t/3)
disturbance: ["sin(t)", "cos(t)"]
followers:
  - {name: "1", start: [0.5, 0.3], offset: [1, 0], radius: 0.1}
  - {name: "2", start: [0.0, 0.3], offset: [-1, 0], radius: 0.1}
  - {name: "3", start: [0.4, -0.2], offset: [0, -1], radius: 0.1}
  - {name: "4", start: [-0.3, -0.4], offset: [0, 1], radius: 0.1}
graph:
  edges: [[L, "1"], ["1", "2"], ["2", "3"], ["3", "4"]]
sensing:
  localisation_delay: 0.1       # s: (7) reads p_i(t - 0.1), the start before t0 + 0.1
