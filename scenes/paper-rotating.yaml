# The paper-corrected scene (Sec. IV with gamma = 6) with a formation that turns: the diamond of
# offsets (1, 0), (-1, 0), (0, -1), (0, 1) rotates about the leader at omega = 0.8 rad/s, so every
# delta_i(t) is a formula of t (docs/scenes.md, "Formations that change shape"). Its derivative
# delta_i'(t) is fed forward in (7) beside phat_i'; |delta_i'| = 0.8 m/s, and the diamond's
# neighbours stay sqrt(2) m apart, above R = 0.5, at every t.
name: paper-rotating
description: "paper-corrected with the diamond rotating about the leader at 0.8 rad/s"
time: {t0: 0, dt: 1.0e-3, duration: 8}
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
followers:
  - {name: "1", start: [0.5, 0.3], offset: ["cos(0.8*t)", "sin(0.8*t)"], radius: 0.1}
  - {name: "2", start: [0.0, 0.3], offset: ["-cos(0.8*t)", "-sin(0.8*t)"], radius: 0.1}
  - {name: "3", start: [0.4, -0.2], offset: ["sin(0.8*t)", "-cos(0.8*t)"], radius: 0.1}
  - {name: "4", start: [-0.3, -0.4], offset: ["-sin(0.8*t)", "cos(0.8*t)"], radius: 0.1}
graph:
  edges: [[L, "1"], ["1", "2"], ["2", "3"], ["3", "4"]]
