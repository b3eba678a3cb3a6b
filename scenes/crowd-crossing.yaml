# Two squads crossing at right angles (docs/scenes.md, "Procedural scenes"): N = 32 followers of
# radius 0.1 in two 4 x 4 blocks at spacing 0.6, squad A (followers 1-16) centred 3 m left of the
# leader and squad B (17-32) 3 m below it; each squad's offsets are its own block moved 6 m across
# the centre (A to the right, B to the top), so the two squads meet head-on at right angles around
# the leader, which stands still at the origin (u_L = 0). Spacing 0.6 > R = 0.5: within a squad no
# avoidance is active at t0, and R is below the smallest offset distance (0.6). Distance 3 leaves
# the squads 1.2 m apart at the start; it holds up to N = 50 (25 per squad, 5 x 5), and beyond that
# the loader names the distance needed (--set generate.followers.starts.distance=...).
# The star graph gives every follower p_L directly. Parameters are the paper's Sec. IV values:
# u_L = 0 and w_i = 0 meet gamma = 3 and k_w = 2. Crowds need longer than t0 + 3T = 3 s: 15 s.
# N and the seed: --set generate.followers.count=N, --set generate.seed=K (the layout has no
# randomness, so the seed changes nothing here).
name: crowd-crossing
description: "two squads of 16 followers crossing at right angles"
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
    count: 32
    radius: 0.1
    offsets: {shape: crossing}
    starts: {shape: squads, spacing: 0.6, distance: 3, center: [0, 0]}
  graph: {type: star}
