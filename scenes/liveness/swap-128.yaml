# The liveness benchmark's antipodal swap (docs/liveness.md): 128 followers of radius 0.1 on a
# circle of radius 12.2 m (neighbours 0.6 m apart) swap to their antipodes through the centre, at
# the paper's R = 0.5 and 1 m/s. The straight-line bound is 2 x 12.2 / 1 = 24.4 s; RVO2 v2.0.3 at
# the same speed reaches in 36.2 s but overlaps. Other sizes: --set generate.followers.count=N
# --set generate.followers.starts.radius=max(2, 0.3 / sin(pi / N)); chain graph:
# --set generate.graph.type=chain; mixed radii: --set 'generate.followers.radius=[0.05, 0.15]'.
name: swap-128
description: "liveness: 128 followers swap to their antipodes at R = 0.5 and 1 m/s"
time: {t0: 0, dt: 1.0e-2, duration: 60}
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
generate:
  seed: 1
  followers:
    count: 128
    radius: 0.1
    offsets: {shape: antipodal}
    starts: {shape: circle, radius: 12.2, center: [0, 0]}
  graph: {type: star}
