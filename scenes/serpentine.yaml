# Way-finding (docs/obstacles.md, "Way-finding"): two followers (radius 0.1) start at the bottom
# of a column 6 m wide closed on both sides, crossed by three walls with 1 m gaps at alternating
# ends (right, left, right), so that the way up is a serpentine and every straight segment to
# the target ends at a wall. The leader waits above the third wall, at (0, 8), then moves up at
# 0.05 m/s. Paper's R = 0.5, the safety layer and a 1 m/s limit on; gamma = 1 bounds u_L.
name: serpentine
description: "way-finding: two followers up a serpentine of three walls with 1 m gaps"
time: {t0: 0, dt: 1.0e-3, duration: 90}
parameters:
  sign_mode: implicit           # no chattering (docs/implementation.md, "sign() modes")
  gamma: 1
  R: 0.5
  neighbours: all
  safety: true
  max_speed: 1
leader:
  start: [0, 8]
  input: ["0", "t > 20 ? 0.05 : 0"]
disturbance: ["0.2*sin(t)", "0.2*cos(t)"]
followers:
  - {name: "1", start: [-0.5, -1], offset: [0.5, 0], radius: 0.1}
  - {name: "2", start: [0.5, -1.2], offset: [-0.5, 0], radius: 0.1}
graph:
  edges: [[L, "1"], ["1", "2"]]
obstacles:
  # The column's sides, x = -3 and x = 3, from y = -2 to y = 12, and its floor.
  - {type: polygon, points: [[-3.2, -2], [-3, -2], [-3, 12], [-3.2, 12]]}
  - {type: polygon, points: [[3, -2], [3.2, -2], [3.2, 12], [3, 12]]}
  - {type: polygon, points: [[-3.2, -2.2], [3.2, -2.2], [3.2, -2], [-3.2, -2]]}
  # The walls at y = 1, 3.5 and 6 (0.2 m thick); gaps x in [2, 3], [-3, -2], [2, 3].
  - {type: polygon, points: [[-3, 1], [2, 1], [2, 1.2], [-3, 1.2]]}
  - {type: polygon, points: [[-2, 3.5], [3, 3.5], [3, 3.7], [-2, 3.7]]}
  - {type: polygon, points: [[-3, 6], [2, 6], [2, 6.2], [-3, 6.2]]}
