# The paper-corrected scene with a network that delays every message 50 ms
# (docs/imperfect-information.md): the leader's position reaches follower 1 50 ms late, and each
# follower's estimate its receiver 50 ms late, on each of the chain's four links. A delay on what
# followers hear is a lag, never instability: the observer still settles, 0.2 s (plus one step
# per hop) behind the leader, so with the leader at 5 m/s the formation trails by about 1 m,
# which `ptnsb check` predicts (network_lag) and the run shows.
name: paper-delay
description: "paper-corrected with 50 ms on every message"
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
network:
  delay: 0.05
