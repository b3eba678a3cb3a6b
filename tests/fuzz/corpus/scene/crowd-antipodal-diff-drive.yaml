# RVO2's Circle benchmark (scenes/crowd-antipodal.yaml) with differential-drive followers
# (docs/robots.md): 16 robots of radius 0.1 whose wheels, 0.1 m apart, turn at most 1 m/s at the
# rim (|v| + |omega| b / 2 <= 1), steered through a point 0.05 m ahead of the axle, swap to their
# antipodes through the centre. The safety layer keeps the discs of radius r_i + l about the
# controlled points apart, with the wheel limit as the program's speed limit; k_w = 0.2 since
# there is no disturbance (w_i = 0), which keeps the layer's band to the slower robots' scale.
name: crowd-antipodal-diff-drive
description: "RVO2's Circle benchmark with 16 differential-drive robots (wheel limit 1 m/s)"
time: {t0: 0, dt: 1.0e-2, duration: 10}
parameters:
  T: 1.5
  h: 2
  alpha: 13
  c: 1.3
  gamma: 3
  c_io: 1.8
  k_io: 2.5
  R: 0.5
  k_w: 0.2
  c_if: 4.2
  k_if: 3
  sign_mode: implicit           # no chattering (docs/implementation.md, "sign() modes")
  safety: true                  # the sampled-data safety layer (docs/safety.md)
  max_speed: 1                  # m/s; the layer and the deadlock rule need a bound
  robot: diff_drive
  lookahead: 0.05
  wheel_base: 0.1
  max_wheel_speed: 1
leader:
  start: [0, 0]
  input: ["0", "0"]
generate:
  seed: 1
  followers:
    count: 16
    radius: 0.1
    offsets: {shape: antipodal}
    starts: {shape: circle, radius: 2, center: [0, 0]}
  graph: {type: star}
