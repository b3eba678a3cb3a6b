# 1000 followers through 200 pillars (docs/obstacles.md): the swarm-1k formation (a 32-column grid
# of spacing 0.6, radius 0.1, starts jittered by up to 0.12 per axis) behind a leader moving
# straight along +x at 1.5 m/s, across a field of 200 pillars of radius 0.2 placed at random in a
# 16 m x 20 m box ahead of it, at least 0.6 m apart (surface to surface). Every target crosses
# the field, so followers are held at pillars and go round them; the formation re-forms beyond.
# The safety layer and a 3 m/s limit are on; gamma = 1.5 bounds u_L, k_w = 0.2 bounds w_i.
# R = 0.25: (6)'s zone beyond a pillar's surface leaves every gap of at least 0.6 m open, and a
# follower fits between two neighbours in formation (0.6 apart) without entering their zones.
# With the paper's R = 0.5 the swarm does not re-form (docs/obstacles.md: a known limit). The
# convergence tolerance stays 0.05 m, the paper's R / 10. The targets have left the field by
# t = 25 s; the swarm re-forms at about 79 s (measured), so the run lasts 90 s.
name: pillars-1k
description: "1000 followers behind a leader through a field of 200 pillars"
time: {t0: 0, dt: 5.0e-3, duration: 90}
parameters:
  sign_mode: implicit           # no chattering (docs/implementation.md, "sign() modes")
  alpha: 300
  gamma: 1.5
  k_w: 0.2
  c_if: 1
  R: 0.25
  convergence_tolerance: 0.05
  safety: true
  max_speed: 3
leader:
  start: [0, 0]
  input: ["1.5", "0"]
disturbance: ["0.1*sin(t)", "0.1*cos(t)"]
generate:
  seed: 1
  followers:
    count: 1000
    radius: 0.1
    offsets: {shape: grid, spacing: 0.6, columns: 32}
    starts: {shape: jittered_offsets, jitter: 0.12}
  graph: {type: k_ary_tree, k: 4}
  obstacles: {shape: pillars, count: 200, radius: 0.2, box: [16, 20], center: [20, 0], min_gap: 0.6, clearance: 0.2}
