# A swarm of 1000 followers, generated (docs/scenes.md, "Procedural scenes"): a grid formation of
# spacing 0.6 > R = 0.5 around a leader that drives a slow circle; each follower starts at its own
# offset moved by up to 0.12 per axis, so about half start within R of a neighbour (collision
# avoidance (6) is active from the first step) while none overlaps (0.6 - 2 sqrt(2) 0.12 > 2 r).
# Denser starts (0.55, 0.1) gave contacts at 10k: the avoidance behaviour (6) sees only the nearest
# neighbour, so a follower squeezed between two can be pushed into the second.
# gamma = 1 >= sup |u_L,k| = 0.5 and k_w = 0.2 >= sup |w_i| = 0.1, as the paper asks.
# alpha = 300 meets Lemma 1's bound lambda_max(P)/lambda_min(Q) for the 1k scene (282); the check
# computes it only for N <= 2000, and the bound grows with N for a 4-ary tree (831 at N = 2000),
# so for 10k and 100k alpha is below it: the observer's exact (exponential) step is stable for any alpha.
name: swarm-1k
description: "1000 followers in a grid formation around a leader driving a slow circle"
time: {t0: 0, dt: 5.0e-3, duration: 4}
parameters:
  T: 1
  h: 2
  alpha: 300
  c: 1.3
  gamma: 1
  c_io: 1.8
  k_io: 2.5
  R: 0.5
  k_w: 0.2
  c_if: 1
  k_if: 3
  sign_mode: implicit           # no chattering (docs/implementation.md, "sign() modes")
  safety: true                  # the sampled-data safety layer (docs/safety.md)
  max_speed: 4                  # m/s: a bound for the layer; 4 still forms 95% of 1k by t0 + 3T
leader:
  start: [0, 0]
  input: ["0.5*cos(0.5*t)", "0.5*sin(0.5*t)"]
disturbance: ["0.1*sin(t)", "0.1*cos(t)"]
generate:
  seed: 1
  followers:
    count: 1000
    radius: 0.1
    offsets: {shape: grid, spacing: 0.6, columns: 32}
    starts: {shape: jittered_offsets, jitter: 0.12}
  graph: {type: k_ary_tree, k: 4}
