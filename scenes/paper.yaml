# Sec. IV of Yang, Xiao, Zeng, "Prescribed-Time Formation Tracking Control With Collision Avoidance
# Under Limited Information", exactly as printed (gamma = 3). The paper gives neither h nor the graph
# of Fig. 1: h = 2 and the chain L -> 1 -> 2 -> 3 -> 4 (see docs/paper-reading.md, section 2).
# gamma = 3 is below sup |u_L,k| = 5, so the observer's assumption fails: `ptnsb check` flags it and
# the observer error does not vanish. scenes/paper-corrected.yaml has gamma = 6.
name: paper
description: "Sec. IV of the paper exactly as printed (gamma = 3)"
time: {t0: 0, dt: 1.0e-3, duration: 6}
parameters:
  T: 1
  h: 2
  alpha: 13
  c: 1.3
  gamma: 3
  c_io: 1.8
  k_io: 2.5
  R: 0.5
  k_w: 2
  c_if: 4.2
  k_if: 3
  sign_mode: sign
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
