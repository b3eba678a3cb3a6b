# The paper-corrected scene (Sec. IV with gamma = 6; scenes/paper-corrected.yaml) with random
# initial conditions, for Monte-Carlo runs: the four followers keep their offsets, radii and the
# chain graph L -> 1 -> 2 -> 3 -> 4, but their starts are drawn uniformly in [-1, 1]^2 (a 2 x 2 box
# around the origin, where the leader starts) by generate.starts, rejecting any start closer than
# min_spacing = 0.25 to an earlier one: 0.25 > 2 r = 0.2, so no two bodies start overlapping, nor
# within 0.05 of touching. The followers list no `start`: a listed start would be an error.
# One run per seed: --set generate.seed=K changes the starts (seed 1 is this file's).
name: paper-random-starts
description: "paper-corrected with random starts in [-1, 1]^2, for Monte-Carlo runs"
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
  input: ["5*sin(pi*t/3)", "5*cos(pi*t/3)"]
disturbance: ["sin(t)", "cos(t)"]
generate:
  seed: 1
  starts: {shape: random_box, size: [2, 2], center: [0, 0], min_spacing: 0.25}
followers:
  - {name: "1", offset: [1, 0], radius: 0.1}
  - {name: "2", offset: [-1, 0], radius: 0.1}
  - {name: "3", offset: [0, -1], radius: 0.1}
  - {name: "4", offset: [0, 1], radius: 0.1}
graph:
  edges: [[L, "1"], ["1", "2"], ["2", "3"], ["3", "4"]]
