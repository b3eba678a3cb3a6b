# A scene shaped like a Robotarium experiment (docs/robots.md): 20 differential-drive robots of
# radius 0.055 m, wheels 0.105 m apart that turn at most 0.2 m/s at the rim (so the forward speed
# is at most 0.2 m/s and the turn rate at most 3.8 rad/s), steered through a point 0.05 m ahead of
# the axle, inside a 3.2 m x 2 m arena of four walls. Ten start on each side, facing their
# targets, and form two rings about a leader that stands at the centre (12 at 0.7 m, 8 at 0.35 m);
# each takes a slot on the far side, so their paths cross in the middle. T = 5 s: the farthest
# target is 2.4 m away, 12 s at 0.2 m/s, within t0 + 3T = 15 s.
name: robotarium-arena
description: "20 differential-drive robots (Robotarium-like) form two rings in a 3.2 m x 2 m arena"
time: {t0: 0, dt: 1.0e-2, duration: 40}
parameters:
  T: 5
  gamma: 3
  R: 0.25
  k_w: 0.05
  sign_mode: implicit
  safety: true
  max_speed: 0.2
  robot: diff_drive
  lookahead: 0.05
  wheel_base: 0.105
  max_wheel_speed: 0.2
leader:
  start: [0, 0]
  input: ["0", "0"]
disturbance: ["0", "0"]
followers:
  - {name: "1", start: [-1.35, 0.6], offset: [0, 0.7], radius: 0.055}
  - {name: "2", start: [-1.1, 0.6], offset: [0.35, 0.6062], radius: 0.055}
  - {name: "3", start: [-1.35, 0.3], offset: [0.6062, 0.35], radius: 0.055}
  - {name: "4", start: [-1.1, 0.3], offset: [0.1339, 0.3234], radius: 0.055}
  - {name: "5", start: [-1.35, 0], offset: [0.3234, 0.1339], radius: 0.055}
  - {name: "6", start: [-1.1, 0], offset: [0.7, 0], radius: 0.055}
  - {name: "7", start: [-1.35, -0.3], offset: [0.3234, -0.1339], radius: 0.055}
  - {name: "8", start: [-1.1, -0.3], offset: [0.1339, -0.3234], radius: 0.055}
  - {name: "9", start: [-1.35, -0.6], offset: [0.6062, -0.35], radius: 0.055}
  - {name: "10", start: [-1.1, -0.6], offset: [0.35, -0.6062], radius: 0.055}
  - {name: "11", start: [1.35, 0.6], offset: [-0.35, 0.6062], radius: 0.055}
  - {name: "12", start: [1.1, 0.6], offset: [-0.6062, 0.35], radius: 0.055}
  - {name: "13", start: [1.35, 0.3], offset: [-0.1339, 0.3234], radius: 0.055}
  - {name: "14", start: [1.1, 0.3], offset: [-0.3234, 0.1339], radius: 0.055}
  - {name: "15", start: [1.35, 0], offset: [-0.7, 0], radius: 0.055}
  - {name: "16", start: [1.1, 0], offset: [-0.3234, -0.1339], radius: 0.055}
  - {name: "17", start: [1.35, -0.3], offset: [-0.1339, -0.3234], radius: 0.055}
  - {name: "18", start: [1.1, -0.3], offset: [-0.6062, -0.35], radius: 0.055}
  - {name: "19", start: [1.35, -0.6], offset: [-0.35, -0.6062], radius: 0.055}
  - {name: "20", start: [1.1, -0.6], offset: [0, -0.7], radius: 0.055}
graph:
  edges: [[L, "1"], [L, "2"], [L, "3"], [L, "4"], [L, "5"], [L, "6"], [L, "7"], [L, "8"], [L, "9"], [L, "10"], [L, "11"], [L, "12"], [L, "13"], [L, "14"], [L, "15"], [L, "16"], [L, "17"], [L, "18"], [L, "19"], [L, "20"]]
obstacles:
  - {type: segment, from: [-1.6, -1], to: [1.6, -1]}
  - {type: segment, from: [1.6, -1], to: [1.6, 1]}
  - {type: segment, from: [1.6, 1], to: [-1.6, 1]}
  - {type: segment, from: [-1.6, 1], to: [-1.6, -1]}
