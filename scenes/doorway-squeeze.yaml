# The doorway scene (docs/obstacles.md) with a formation that changes shape to pass: the paper's
# diamond of offsets (1, 0), (-1, 0), (0, -1), (0, 1) becomes a column along the direction of
# travel, 0.8 m between neighbours (above R = 0.5, so the shape itself keeps no pair in each
# other's zone), before its front reaches the wall, and the diamond again once its back is
# through (docs/scenes.md, "Formations that change shape"). The leader moves along +x at 0.8 m/s
# from x = -2, so the column's front (1.2 m ahead) reaches the wall at x = 3 at t = 4.75 s and its
# back (1.2 m behind) leaves it at x = 3.2 at t = 8: the column is formed over [3, 4.5] s and the
# diamond over [8.5, 10] s, blends of the quintic smoothstep whose largest rate is 15/8 of a
# follower's move over the blend: followers 3 and 4 move sqrt(0.4^2 + 1^2) = 1.08 m in 1.5 s, so
# |delta_i'| <= 1.35 m/s and their targets' speed |u_L + delta_i'| <= 1.80 m/s, within the 2 m/s
# limit (`ptnsb check doorway-squeeze` finds no target faster). Otherwise doorway's: the safety
# layer, max_speed 2, gamma 1.
name: doorway-squeeze
description: "doorway, with the diamond becoming a column to pass the 0.8 m doorway and a diamond again"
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
offsets:                        # followers 1, 2, 3, 4 in each shape
  - {t: 0, shape: [[1, 0], [-1, 0], [0, -1], [0, 1]]}                      # the diamond
  - {t: 3, over: 1.5, shape: [[1.2, 0], [-1.2, 0], [0.4, 0], [-0.4, 0]]}   # a column along x
  - {t: 8.5, over: 1.5, shape: [[1, 0], [-1, 0], [0, -1], [0, 1]]}         # the diamond again
followers:
  - {name: "1", start: [-1.5, 0.3], radius: 0.1}
  - {name: "2", start: [-2.0, 0.3], radius: 0.1}
  - {name: "3", start: [-1.6, -0.2], radius: 0.1}
  - {name: "4", start: [-2.3, -0.4], radius: 0.1}
graph:
  edges: [[L, "1"], ["1", "2"], ["2", "3"], ["3", "4"]]
obstacles:
  - {type: polygon, points: [[3, 0.4], [3.2, 0.4], [3.2, 2.5], [3, 2.5]]}
  - {type: polygon, points: [[3, -2.5], [3.2, -2.5], [3.2, -0.4], [3, -0.4]]}
