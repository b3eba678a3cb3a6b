# swarm-1k's 1000 followers and leader, but talking over radio links of limited range
# (docs/imperfect-information.md). Each follower receives every follower whose offset is within
# 1.3 m of its own and nearer the leader (generate.graph type neighbours: several paths into each,
# no cycle), and the followers within 1.3 m of the leader receive it. A message is delivered only
# while its two ends are within network.range = 1.3 m when it is sent, so the graph switches as
# the jittered starts close in on the grid: links 1.2 m apart in the formation are cut while the
# starts stretch them, and the other paths carry the estimates meanwhile. dt is 2.5e-3, half
# swarm-1k's: the graph is about 22 hops deep, and the sampled observer lags one step per hop.
# `ptnsb check` says which followers the leader cannot reach at t0, and summary.json how long
# some follower had no path from the leader (leader_unreachable_time).
name: swarm-1k-range
description: "1000 followers over range-limited radio links: a graph that switches as they move"
time: {t0: 0, dt: 2.5e-3, duration: 4}
parameters:
  T: 1
  h: 2
  alpha: 500
  c: 1.3
  gamma: 1
  c_io: 1.8
  k_io: 2.5
  R: 0.5
  k_w: 0.2
  c_if: 1
  k_if: 3
  sign_mode: implicit
  safety: true
  max_speed: 4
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
  graph: {type: neighbours, radius: 1.3}
network:
  range: 1.3

