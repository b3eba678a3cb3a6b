# The paper's four followers behind a leader moving along +x at 0.8 m/s through a corridor 1.6 m
# wide and 5 m long between two blocks, entered and left through funnels of two segments. The
# exit funnel matters: with square exit corners follower 4 is held at the upper corner, the
# deadlock rule's fixed (clockwise) sense sends it back along the block, and it does not re-form
# (docs/obstacles.md, measured). The formation
# is 2.2 m wide: while it is in the corridor, the targets of followers 3 and 4 lie inside the
# blocks (`ptnsb check scenes/corridor.yaml` reports where and for how long), so the two are held
# at the blocks and follow them round; the formation re-forms after the corridor. Safety layer on,
# 2 m/s limit.
name: corridor
description: "the paper's four followers behind a leader through a corridor 1.6 m wide between two blocks"
time: {t0: 0, dt: 1.0e-3, duration: 20}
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
  - {type: segment, from: [2, 2.0], to: [3, 0.8]}
  - {type: segment, from: [2, -2.0], to: [3, -0.8]}
  - {type: segment, from: [8, 0.8], to: [9, 2.0]}
  - {type: segment, from: [8, -0.8], to: [9, -2.0]}
  - {type: polygon, points: [[3, 0.8], [8, 0.8], [8, 2.5], [3, 2.5]]}
  - {type: polygon, points: [[3, -2.5], [8, -2.5], [8, -0.8], [3, -0.8]]}
