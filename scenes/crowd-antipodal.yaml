# RVO2's "Circle" benchmark as a formation (docs/scenes.md, "Procedural scenes"): N = 16 followers
# of radius 0.1 evenly on a circle of radius 2 around a leader that stands still at the origin
# (u_L = 0), each follower's offset the antipode of its start, so that every path goes through
# the centre. The circle radius keeps the start uncrowded: neighbours start 2 * 2 sin(pi/16) = 0.78
# apart, more than R = 0.5, so no avoidance is active at t0 (this holds up to N = 25); the loader
# refuses N >= 63 (neighbours 2 r apart or less) and says which radius to use instead
# (--set generate.followers.starts.radius=...). The smallest offset distance is that same 0.78 > R.
# The star graph gives every follower p_L directly: the observer has nothing to relay.
# Parameters are the paper's Sec. IV values: u_L = 0 and w_i = 0 meet gamma = 3 and k_w = 2.
# Crowds need longer than t0 + 3T = 3 s, hence 10 s at dt = 1e-2.
# N and the seed: --set generate.followers.count=N, --set generate.seed=K.
name: crowd-antipodal
description: "RVO2's Circle benchmark: 16 followers on a circle swap to their antipodes through the centre"
time: {t0: 0, dt: 1.0e-2, duration: 10}
parameters:
  T: 1
  h: 2
  alpha: 13
  c: 1.3
  gamma: 3
  c_io: 1.8
  k_io: 2.5
  R: 0.5
  k_w: 2
  c_if: 4.2
  k_if: 3
  sign_mode: implicit           # no chattering (docs/implementation.md, "sign() modes")
  safety: true                  # the sampled-data safety layer (docs/safety.md)
  max_speed: 2                  # m/s; the layer and the deadlock rule need a bound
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
