# The liveness benchmark's crossing from four sides (docs/liveness.md): four squads of nine
# followers (3 x 3 at 0.6 m, radius 0.1), 3 m left, right, below and above the leader, each
# crossing to the opposite side (6 m), all through the centre at once, at the paper's R = 0.5 and
# 1 m/s. The straight-line bound is 6 m / 1 m/s = 6 s.
name: crossing-4
description: "liveness: four squads of nine cross through the centre at R = 0.5 and 1 m/s"
time: {t0: 0, dt: 1.0e-2, duration: 30}
parameters:
  T: 1
  h: 2
  alpha: 13
  c: 1.3
  gamma: 3
  c_io: 1.8
  k_io: 2.5
  R: 0.5                        # the paper's R
  k_w: 2
  c_if: 4.2
  k_if: 3
  sign_mode: implicit           # no chattering (docs/implementation.md, "sign() modes")
  neighbours: all
  safety: true                  # the sampled-data safety layer (docs/safety.md)
  max_speed: 1                  # m/s
leader:
  start: [0, 0]
  input: ["0", "0"]
followers:
  - {name: "1", start: [-3.6, -0.6], offset: [2.4, -0.6], radius: 0.1}
  - {name: "2", start: [-3.6, 0.0], offset: [2.4, 0.0], radius: 0.1}
  - {name: "3", start: [-3.6, 0.6], offset: [2.4, 0.6], radius: 0.1}
  - {name: "4", start: [-3.0, -0.6], offset: [3.0, -0.6], radius: 0.1}
  - {name: "5", start: [-3.0, 0.0], offset: [3.0, 0.0], radius: 0.1}
  - {name: "6", start: [-3.0, 0.6], offset: [3.0, 0.6], radius: 0.1}
  - {name: "7", start: [-2.4, -0.6], offset: [3.6, -0.6], radius: 0.1}
  - {name: "8", start: [-2.4, 0.0], offset: [3.6, 0.0], radius: 0.1}
  - {name: "9", start: [-2.4, 0.6], offset: [3.6, 0.6], radius: 0.1}
  - {name: "10", start: [2.4, -0.6], offset: [-3.6, -0.6], radius: 0.1}
  - {name: "11", start: [2.4, 0.0], offset: [-3.6, 0.0], radius: 0.1}
  - {name: "12", start: [2.4, 0.6], offset: [-3.6, 0.6], radius: 0.1}
  - {name: "13", start: [3.0, -0.6], offset: [-3.0, -0.6], radius: 0.1}
  - {name: "14", start: [3.0, 0.0], offset: [-3.0, 0.0], radius: 0.1}
  - {name: "15", start: [3.0, 0.6], offset: [-3.0, 0.6], radius: 0.1}
  - {name: "16", start: [3.6, -0.6], offset: [-2.4, -0.6], radius: 0.1}
  - {name: "17", start: [3.6, 0.0], offset: [-2.4, 0.0], radius: 0.1}
  - {name: "18", start: [3.6, 0.6], offset: [-2.4, 0.6], radius: 0.1}
  - {name: "19", start: [-0.6, -3.6], offset: [-0.6, 2.4], radius: 0.1}
  - {name: "20", start: [-0.6, -3.0], offset: [-0.6, 3.0], radius: 0.1}
  - {name: "21", start: [-0.6, -2.4], offset: [-0.6, 3.6], radius: 0.1}
  - {name: "22", start: [0.0, -3.6], offset: [0.0, 2.4], radius: 0.1}
  - {name: "23", start: [0.0, -3.0], offset: [0.0, 3.0], radius: 0.1}
  - {name: "24", start: [0.0, -2.4], offset: [0.0, 3.6], radius: 0.1}
  - {name: "25", start: [0.6, -3.6], offset: [0.6, 2.4], radius: 0.1}
  - {name: "26", start: [0.6, -3.0], offset: [0.6, 3.0], radius: 0.1}
  - {name: "27", start: [0.6, -2.4], offset: [0.6, 3.6], radius: 0.1}
  - {name: "28", start: [-0.6, 2.4], offset: [-0.6, -3.6], radius: 0.1}
  - {name: "29", start: [-0.6, 3.0], offset: [-0.6, -3.0], radius: 0.1}
  - {name: "30", start: [-0.6, 3.6], offset: [-0.6, -2.4], radius: 0.1}
  - {name: "31", start: [0.0, 2.4], offset: [0.0, -3.6], radius: 0.1}
  - {name: "32", start: [0.0, 3.0], offset: [0.0, -3.0], radius: 0.1}
  - {name: "33", start: [0.0, 3.6], offset: [0.0, -2.4], radius: 0.1}
  - {name: "34", start: [0.6, 2.4], offset: [0.6, -3.6], radius: 0.1}
  - {name: "35", start: [0.6, 3.0], offset: [0.6, -3.0], radius: 0.1}
  - {name: "36", start: [0.6, 3.6], offset: [0.6, -2.4], radius: 0.1}
generate:
  graph: {type: star}
