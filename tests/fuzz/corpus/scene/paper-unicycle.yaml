# The paper's Sec. IV scene (as scenes/paper-corrected.yaml: gamma = 6, implicit sign) with every
# follower a unicycle (docs/robots.md): it drives forward along its heading and turns, and the law
# steers the point q_i = p_i + l (cos theta_i, sin theta_i) a lookahead l = 0.1 m ahead of its axle.
# Theorem 1 then holds for q_i, and the body stays within l of it. Each follower starts facing its
# first target (the default heading).
name: paper-unicycle
description: "Sec. IV of the paper (gamma = 6) with unicycle followers, lookahead 0.1 m"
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
  robot: unicycle
  lookahead: 0.1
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
