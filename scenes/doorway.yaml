# The paper's four followers (offsets (1, 0), (-1, 0), (0, -1), (0, 1), radius 0.1) behind a leader
# moving straight along +x at 0.8 m/s through a wall at x = 3 with a 0.8 m doorway: the
# formation is 2.2 m wide across the direction of travel, so followers 3 and 4 cannot keep their
# places. They are held at the wall, the deadlock rule follows the wall in its fixed sense, and the
# formation re-forms after (docs/obstacles.md). The sampled-data safety layer and a 2 m/s limit are
# on; gamma = 1 bounds u_L.
name: doorway
description: "the paper's four followers behind a leader through a 0.8 m doorway in a wall"
time: {t0: 0, dt: 1.0e-3, duration: 16}
parameters:
  sign_mode: implicit           # no chattering (docs/implementation.md, "sign() modes")
  gamma: 1
  safety: true
  max_speed: 2
leader:
  start: [-2, 0]
  input: ["0.8", "0"]
disturbance: ["0.2*sin(t)", "0.2*cos(t)"]
followers:
  - {name: "1", start: [-1.5, 0.3], offset: [1, 0], radius: 0.1}
  - {name: "2", start: [-2.0, 0.3], offset: [-1, 0], radius: 0.1}
  - {name: "3", start: [-1.6, -0.2], offset: [0, -1], radius: 0.1}
  - {name: "4", start: [-2.3, -0.4], offset: [0, 1], radius: 0.1}
graph:
  edges: [[L, "1"], ["1", "2"], ["2", "3"], ["3", "4"]]
obstacles:
  - {type: polygon, points: [[3, 0.4], [3.2, 0.4], [3.2, 2.5], [3, 2.5]]}
  - {type: polygon, points: [[3, -2.5], [3.2, -2.5], [3.2, -0.4], [3, -0.4]]}
