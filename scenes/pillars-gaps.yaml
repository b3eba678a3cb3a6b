# Way-finding (docs/obstacles.md, "Way-finding"): sixteen followers (radius 0.1, a 4 x 4 grid
# 0.6 m apart) behind a leader along y = 0 at 0.5 m/s through a field of 40 pillars (radius 0.25).
# Nine of them are a fence across the leader's line at x = 9, 0.65 m apart from y = -2.925 to
# 2.275: its gaps of 0.15 m between surfaces are narrower than a body (0.2 m), the one on the
# leader's line too, so every follower must go round the fence's ends. The other 31 are placed
# uniformly at random in [4, 18] x [-5, 5], at least 1.5 m from every other, centre to centre
# (seed 7; the script is in docs/scenes.md). Paper's R = 0.5, the safety layer and a 1 m/s limit
# on; gamma = 1 bounds u_L.
name: pillars-gaps
description: "way-finding: 16 followers round a fence of pillars with gaps narrower than a body"
time: {t0: 0, dt: 1.0e-3, duration: 60}
parameters:
  sign_mode: implicit           # no chattering (docs/implementation.md, "sign() modes")
  gamma: 1
  R: 0.5
  neighbours: all
  safety: true
  max_speed: 1
leader:
  start: [0, 0]
  input: ["0.5", "0"]
disturbance: ["0.2*sin(t)", "0.2*cos(t)"]
followers:
  - {name: "1", start: [-2.10, -0.90], offset: [-0.6, -0.9], radius: 0.1}
  - {name: "2", start: [-2.05, -0.30], offset: [-0.6, -0.3], radius: 0.1}
  - {name: "3", start: [-2.00, 0.30], offset: [-0.6, 0.3], radius: 0.1}
  - {name: "4", start: [-1.95, 0.90], offset: [-0.6, 0.9], radius: 0.1}
  - {name: "5", start: [-2.70, -0.86], offset: [-1.2, -0.9], radius: 0.1}
  - {name: "6", start: [-2.65, -0.26], offset: [-1.2, -0.3], radius: 0.1}
  - {name: "7", start: [-2.60, 0.34], offset: [-1.2, 0.3], radius: 0.1}
  - {name: "8", start: [-2.55, 0.94], offset: [-1.2, 0.9], radius: 0.1}
  - {name: "9", start: [-3.30, -0.82], offset: [-1.8, -0.9], radius: 0.1}
  - {name: "10", start: [-3.25, -0.22], offset: [-1.8, -0.3], radius: 0.1}
  - {name: "11", start: [-3.20, 0.38], offset: [-1.8, 0.3], radius: 0.1}
  - {name: "12", start: [-3.15, 0.98], offset: [-1.8, 0.9], radius: 0.1}
  - {name: "13", start: [-3.90, -0.78], offset: [-2.4, -0.9], radius: 0.1}
  - {name: "14", start: [-3.85, -0.18], offset: [-2.4, -0.3], radius: 0.1}
  - {name: "15", start: [-3.80, 0.42], offset: [-2.4, 0.3], radius: 0.1}
  - {name: "16", start: [-3.75, 1.02], offset: [-2.4, 0.9], radius: 0.1}
graph:
  edges: [[L, "1"], ["1", "2"], ["2", "3"], ["3", "4"], ["4", "5"], ["5", "6"], ["6", "7"], ["7", "8"], ["8", "9"], ["9", "10"], ["10", "11"], ["11", "12"], ["12", "13"], ["13", "14"], ["14", "15"], ["15", "16"]]
obstacles:
  - {type: circle, center: [9.0, -2.925], radius: 0.25}
  - {type: circle, center: [9.0, -2.275], radius: 0.25}
  - {type: circle, center: [9.0, -1.625], radius: 0.25}
  - {type: circle, center: [9.0, -0.975], radius: 0.25}
  - {type: circle, center: [9.0, -0.325], radius: 0.25}
  - {type: circle, center: [9.0, 0.325], radius: 0.25}
  - {type: circle, center: [9.0, 0.975], radius: 0.25}
  - {type: circle, center: [9.0, 1.625], radius: 0.25}
  - {type: circle, center: [9.0, 2.275], radius: 0.25}
  - {type: circle, center: [13.11, -4.28], radius: 0.25}
  - {type: circle, center: [11.5, -1.34], radius: 0.25}
  - {type: circle, center: [4.81, 0.07], radius: 0.25}
  - {type: circle, center: [4.98, -4.09], radius: 0.25}
  - {type: circle, center: [5.73, -2.77], radius: 0.25}
  - {type: circle, center: [12.78, 4.48], radius: 0.25}
  - {type: circle, center: [17.67, -4.53], radius: 0.25}
  - {type: circle, center: [16.02, -2.1], radius: 0.25}
  - {type: circle, center: [6.53, 0.82], radius: 0.25}
  - {type: circle, center: [13.53, -0.72], radius: 0.25}
  - {type: circle, center: [15.12, 1.99], radius: 0.25}
  - {type: circle, center: [11.35, 3.75], radius: 0.25}
  - {type: circle, center: [14.21, -2.12], radius: 0.25}
  - {type: circle, center: [4.55, 1.68], radius: 0.25}
  - {type: circle, center: [13.73, 0.94], radius: 0.25}
  - {type: circle, center: [15.76, 4.45], radius: 0.25}
  - {type: circle, center: [10.64, 1.64], radius: 0.25}
  - {type: circle, center: [9.47, 3.71], radius: 0.25}
  - {type: circle, center: [17.34, 1.9], radius: 0.25}
  - {type: circle, center: [8.76, -4.47], radius: 0.25}
  - {type: circle, center: [4.36, 3.74], radius: 0.25}
  - {type: circle, center: [10.52, -0.16], radius: 0.25}
  - {type: circle, center: [11.4, -3.53], radius: 0.25}
  - {type: circle, center: [6.34, 2.72], radius: 0.25}
  - {type: circle, center: [17.39, -0.53], radius: 0.25}
  - {type: circle, center: [15.77, -0.21], radius: 0.25}
  - {type: circle, center: [13.14, 3.0], radius: 0.25}
  - {type: circle, center: [7.48, -2.23], radius: 0.25}
  - {type: circle, center: [15.76, -3.63], radius: 0.25}
  - {type: circle, center: [7.07, 4.53], radius: 0.25}
  - {type: circle, center: [17.86, 3.32], radius: 0.25}
