# Sec. IV of the paper with one change: gamma = 6 instead of 3, so that gamma bounds every component
# of the leader input u_L = (5 sin(pi t/3), 5 cos(pi t/3)) as the observer (5) requires. Every gain
# is as printed; h = 2 and the chain graph L -> 1 -> 2 -> 3 -> 4 are our choices (docs/paper-reading.md),
# and so is the implicit discretization of sign(), which keeps the inputs free of the chattering an
# explicit sign() makes at every step (`--set sign_mode=sign` gives it back; docs/implementation.md).
# This is the default scene of `ptnsb run`.
name: paper-corrected
description: "Sec. IV of the paper with gamma = 6 (the default scene)"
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
