# A dense permutation (docs/scenes.md, "Procedural scenes"): N = 100 followers of radius 0.1 start
# on a 10 x 10 grid at spacing 0.6 centred on the leader, and their targets are a seeded shuffle of
# those same starts (offset = shuffled start - leader start), so the block must reorder itself in
# place with paths crossing everywhere; the leader stands still at the origin (u_L = 0).
# Spacing 0.6 > R = 0.5: nobody is inside another's avoidance zone at t0, and R is below the
# smallest offset distance (0.6, the grid's). With 0.4 m of clearance between neighbours the block
# is as dense as the paper's R allows.
# The star graph gives every follower p_L directly. Parameters are the paper's Sec. IV values:
# u_L = 0 and w_i = 0 meet gamma = 3 and k_w = 2. Crowds need longer than t0 + 3T = 3 s: 15 s.
# N and the seed: --set generate.followers.count=N (the grid keeps ceil(sqrt(N)) columns),
# --set generate.seed=K (another shuffle).
name: crowd-permutation
description: "100 followers on a 10 x 10 grid reorder themselves into a shuffled grid"
time: {t0: 0, dt: 1.0e-2, duration: 15}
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
    count: 100
    radius: 0.1
    offsets: {shape: permutation}
    starts: {shape: jittered_grid, spacing: 0.6}
  graph: {type: star}
