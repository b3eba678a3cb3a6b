# Way-finding (docs/obstacles.md, "Way-finding"): the paper's four followers (radius 0.1) start
# in a closed room 6 m x 8 m whose one 1.2 m door is in the wall facing the leader, 4 m above
# the leader's line, so that every follower's straight segment to its target ends at the wall
# below the door. The leader waits at (7, 0) and then moves on along +x at 0.1 m/s. Paper's
# R = 0.5, the safety layer and a 1 m/s limit on; gamma = 1 bounds u_L.
name: room-door
description: "way-finding: four followers leave a closed room by its one off-axis 1.2 m door"
time: {t0: 0, dt: 1.0e-3, duration: 60}
parameters:
  sign_mode: implicit           # no chattering (docs/implementation.md, "sign() modes")
  gamma: 1
  R: 0.5
  neighbours: all
  safety: true
  max_speed: 1
leader:
  start: [7, 0]
  input: ["t > 10 ? 0.1 : 0", "0"]
disturbance: ["0.2*sin(t)", "0.2*cos(t)"]
followers:
  - {name: "1", start: [-1.5, 0.3], offset: [1, 0], radius: 0.1}
  - {name: "2", start: [-2.0, -1.0], offset: [-1, 0], radius: 0.1}
  - {name: "3", start: [-1.6, -0.2], offset: [0, -1], radius: 0.1}
  - {name: "4", start: [-2.3, 1.4], offset: [0, 1], radius: 0.1}
graph:
  edges: [[L, "1"], ["1", "2"], ["2", "3"], ["3", "4"]]
obstacles:
  # The room: x in [-3, 3], y in [-3, 5], walls 0.2 m thick; the door at y in [3.4, 4.6] in the
  # wall x = 3.
  - {type: polygon, points: [[-3.2, -3.2], [3.2, -3.2], [3.2, -3], [-3.2, -3]]}
  - {type: polygon, points: [[-3.2, 5], [3.2, 5], [3.2, 5.2], [-3.2, 5.2]]}
  - {type: polygon, points: [[-3.2, -3], [-3, -3], [-3, 5], [-3.2, 5]]}
  - {type: polygon, points: [[3, -3], [3.2, -3], [3.2, 3.4], [3, 3.4]]}
  - {type: polygon, points: [[3, 4.6], [3.2, 4.6], [3.2, 5], [3, 5]]}
