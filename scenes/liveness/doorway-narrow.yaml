# The liveness benchmark's doorway (docs/liveness.md): the paper's four followers (radius 0.1, so
# 0.2 m wide) behind a leader moving along +x at 0.5 m/s through a 0.6 m doorway in a wall 20 m
# long, so that the doorway is the only way. At the paper's R = 0.5 the doorway is narrower than
# 2R: (6) closes it until the zone yields. 1 m/s limit.
name: doorway-narrow
description: "liveness: the paper's four followers through a 0.6 m doorway at R = 0.5 and 1 m/s"
time: {t0: 0, dt: 1.0e-3, duration: 40}
parameters:
  sign_mode: implicit           # no chattering (docs/implementation.md, "sign() modes")
  gamma: 1
  R: 0.5
  neighbours: all
  safety: true
  max_speed: 1
leader:
  start: [-2, 0]
  input: ["0.5", "0"]
disturbance: ["0.2*sin(t)", "0.2*cos(t)"]
followers:
  - {name: "1", start: [-1.5, 0.3], offset: [1, 0], radius: 0.1}
  - {name: "2", start: [-2.0, 0.3], offset: [-1, 0], radius: 0.1}
  - {name: "3", start: [-1.6, -0.2], offset: [0, -1], radius: 0.1}
  - {name: "4", start: [-2.3, -0.4], offset: [0, 1], radius: 0.1}
graph:
  edges: [[L, "1"], ["1", "2"], ["2", "3"], ["3", "4"]]
obstacles:
  - {type: polygon, points: [[3, 0.3], [3.2, 0.3], [3.2, 10], [3, 10]]}
  - {type: polygon, points: [[3, -10], [3.2, -10], [3.2, -0.3], [3, -0.3]]}
