# The liveness benchmark's U trap (docs/liveness.md): one follower of radius 0.1 whose straight
# path to its target (6 m to the right) runs into the bottom of a U open towards it, 2 m deep and
# 2 m wide, at the paper's R = 0.5 and 1 m/s. It must back out and go round.
name: u-trap
description: "liveness: one follower goes round a U open towards it at R = 0.5 and 1 m/s"
time: {t0: 0, dt: 5.0e-3, duration: 30}
parameters: {gamma: 1, R: 0.5, sign_mode: implicit, neighbours: all, safety: true, max_speed: 1}
leader: {start: [0, 0], input: ["0", "0"]}
followers:
  - {name: a, start: [-3, 0], offset: [3, 0], radius: 0.1}
graph:
  edges: [[L, a]]
obstacles:
  - {type: polygon, points: [[-1, -1], [-0.8, -1], [-0.8, 1], [-1, 1]]}
  - {type: polygon, points: [[-2.5, 1], [-0.8, 1], [-0.8, 1.2], [-2.5, 1.2]]}
  - {type: polygon, points: [[-2.5, -1.2], [-0.8, -1.2], [-0.8, -1], [-2.5, -1]]}
