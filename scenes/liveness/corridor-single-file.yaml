# The liveness benchmark's corridor (docs/liveness.md): the paper's four followers (radius 0.1)
# behind a leader moving along +x at 0.5 m/s through a corridor 0.3 m wide and 4 m long, one body
# plus the margin and a little: they pass in single file. Funnels of two segments lead in and
# out; the blocks reach 10 m to either side, so the corridor is the only way. At R = 0.5 both
# walls are inside (6)'s zone all the way through. 1 m/s limit.
name: corridor-single-file
description: "liveness: the paper's four followers in single file through a 0.3 m corridor at R = 0.5"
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
  - {type: polygon, points: [[3, 0.15], [7, 0.15], [7, 10], [3, 10]]}
  - {type: polygon, points: [[3, -10], [7, -10], [7, -0.15], [3, -0.15]]}
  - {type: segment, from: [1.5, 1.5], to: [3, 0.15]}
  - {type: segment, from: [1.5, -1.5], to: [3, -0.15]}
  - {type: segment, from: [7, 0.15], to: [8.5, 1.5]}
  - {type: segment, from: [7, -0.15], to: [8.5, -1.5]}
